#pragma once
// Running a set of points, each one `opshock run` child process of one case with its own
// arguments, into one results folder: what `opshock study` and `opshock sweep` share.
//
// - Each point runs in its own folder DIR/<name>/ (history.csv, summary.json, plots, run.log
//   with the child's output); at most `jobs` at a time per process.
// - DIR/<csv_name> (one row per ended point, in the plan's order: the point's leading fields,
//   its status, the summary's extrema and events, wall_time_s last) is rewritten atomically as
//   points end, so an interrupted study keeps what ended.
// - DIR/study.json records the points (names and arguments); `resume` reruns only the points
//   without an ended row, after checking that the case (config.toml) and the points are this
//   study's.
// - SIGINT/SIGTERM: forwarded once to the running points (each stops after its current step and
//   keeps its results), no point starts after it; exit 128 + the signal.
// - Under MPI (`mpirun -n N opshock study ...`, tools/study_cluster.hpp) rank 0 owns the folder
//   and the CSV and hands the points out one at a time to every rank (itself included), so a
//   point never runs twice; the folder must be on a file system all ranks share.

#include "core/config.hpp"
#include "tools/cli_options.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace opshock::cli {

// The environment variable naming the opshock executable a study's points run, when the
// process running the study is not that executable (the Python module).
inline constexpr char kExecutableVariable[] = "OPSHOCK_EXECUTABLE";

struct StudyPoint {
  std::string name;                   // its folder in the study's folder
  std::vector<std::string> run_args;  // after `opshock run CONFIG`, e.g. {"--set", "k=v"}
  std::vector<std::string> fields;    // its leading CSV fields (the varied values)
};

// How one point ended.
struct PointResult {
  std::size_t index = 0;    // in StudyPlan::points
  bool ok = false;          // completed
  std::string status;       // "ok", "stopped: <why>", "failed: <why>" (no commas)
  nlohmann::json summary;   // the point's summary.json, or null when it holds no result
  std::filesystem::path log;  // the point run's output, relative to the study's folder
};

struct StudyPlan {
  std::string command;  // "study" or "sweep": messages and the results folder's marker
  std::string noun;     // "points" or "levels", in messages
  RunOptions run;       // the case, --out and --quiet
  Config config;        // the validated case every point starts from (DIR/config.toml)
  std::vector<std::string> leading_columns;  // the CSV names of StudyPoint::fields
  std::vector<StudyPoint> points;
  std::string csv_name;  // "study.csv" or "sweep.csv"
  // Points at a time in this process; 0: the number of cores (divided by an explicit
  // solver.threads), or 1 per rank under MPI. Fewer
  // when `point_bytes` (the largest point's predicted need) times them exceeds memory_limit().
  std::size_t jobs = 0;
  double point_bytes = 0.0;
  bool resume = false;
  bool outcome_column = false;  // an "outcome" column after status (point_outcome)
  // After every point ended (not after an interruption): draws the plots into the study's work
  // folder (beside the CSV) and prints a table of the results (by point). Either may be empty.
  std::function<void(const std::filesystem::path& dir, const std::vector<PointResult>&)> plot;
  std::function<void(const std::vector<PointResult>&)> print_table;
};

// The CSV columns after status: summary.json keys, wall_time_s last.
const std::vector<std::string>& study_result_columns();

// One CSV field of a summary's key: booleans 0/1, numbers in their shortest exact form, empty
// for a missing key or null (no such event).
std::string study_csv_value(const nlohmann::json& summary, const std::string& column);

// What happened at a completed point, from harmless to severe (the failure map's colours):
// "flies clear" (no contact force at any step), "asperity contact" (asperity forces only),
// "impact" (elastic-plastic impact, the bearing held), "bearing broke" (the air-bearing force
// turned to tension beyond the break criterion, no impact), "slap" (it broke and the slider
// hit the disk). Empty for a point that did not complete.
inline const std::vector<std::string>& point_outcomes() {
  static const std::vector<std::string> outcomes{"flies clear", "asperity contact", "impact",
                                                 "bearing broke", "slap"};
  return outcomes;
}
std::string point_outcome(const PointResult& result);

// The options of a study-like command about running its points.
struct PointRunOptions {
  std::size_t jobs = 0;  // StudyPlan::jobs
  bool resume = false;   // StudyPlan::resume
  // Each point's run checks its convergence (`opshock run --check-convergence`): the flag is
  // one of the point's run arguments (with_point_run_arguments).
  bool check_convergence = false;
};

// Adds --jobs, --resume and --check-convergence to a study-like command; `command` names it
// ("study"), `noun` its points ("points").
void add_point_run_options(CLI::App& app, PointRunOptions& options, const std::string& command,
                           const std::string& noun);

// `run_args` of a point with what `options` passes to every point's run appended.
std::vector<std::string> with_point_run_arguments(std::vector<std::string> run_args,
                                                  const PointRunOptions& options);

// Runs the plan (locally, or under MPI when launched by mpirun/srun) and returns the exit
// status: 0 when every point completed, 1 when one did not, 128 + signal when interrupted.
// Throws ConfigError for bad input (a folder that cannot be used, a resume of another study).
int run_study_plan(const StudyPlan& plan);

}  // namespace opshock::cli
