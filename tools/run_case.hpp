#pragma once
// The operational-shock run of one case as `opshock run` makes it (tools/run_command.cpp),
// callable without the command line: the Python module (tools/python/) runs cases through it.

#include "core/config.hpp"
#include "solvers/analysis/shock_run.hpp"
#include "tools/cli_options.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace opshock::cli {

// `config` with shock.amplitude_G = shock_g, validated (ConfigError); a tabulated pulse, which
// does not use the amplitude, is refused (ConfigError). `--shock-g` of `opshock run`.
Config with_shock_level(Config config, double shock_g);

// The columns of history.csv and one row's values, in the same order.
std::vector<std::string> history_columns(std::size_t points_of_interest,
                                         const std::vector<LimiterConfig>& limiters);
std::vector<double> history_values(const ShockHistoryRow& row);

// summary.json of a run, with the plots' warnings.
nlohmann::json summary_json(const ShockRunResult& result, const std::vector<std::string>& warnings);

struct RunCaseControls {
  std::function<void(const ShockRunProgress&)> progress;  // after each accepted step; may be empty
  std::function<bool()> stop;  // asked after each accepted step: true stops the run; may be empty
  // What stopped an interrupted run ("SIGINT"): its message becomes "interrupted by WHAT: ...".
  std::function<std::string()> stop_cause;
  // With `files`: prints the run's report (with RunCaseResult::convergence, null when not
  // checked) once its files are written, before they are moved into place; a report that cannot
  // be written then fails the command (publish_after_report) and the files go to DIR.failed.
  // May be empty.
  std::function<void(const ShockRunResult&, const nlohmann::json& convergence)> report;
  // --check-convergence: after a completed run, the case runs again as
  // convergence_reference_config makes it (tools/convergence_check.hpp), with the same
  // progress and stop callbacks, and the two summaries are compared.
  bool check_convergence = false;
};

struct RunCaseResult {
  ShockRunResult run;
  // With check_convergence: the reference run (none when the run did not complete) and
  // summary.json's `convergence` (convergence_json, or convergence_not_run); null without.
  std::optional<ShockRunResult> reference;
  nlohmann::json convergence;
  std::filesystem::path folder;  // where the files are (the results folder's DIR); empty without
};

// Runs `config` (validated, check_grid_memory passed). With `files` (--out, --quiet), into its
// results folder as `opshock run --out` does: config.toml, history.csv written row by row,
// summary.json and the plots (none after an interruption), published when the run ends; without,
// nothing is written. The result holds every history row. A grid refused for memory throws
// ConfigError (throw_grid_too_large). With controls.check_convergence the reference run writes
// config.toml, history.csv and summary.json (no plots) into DIR/convergence_reference/, and
// DIR/summary.json holds `convergence`; a case without a finer contact patch is refused
// (ConfigError) before anything runs.
RunCaseResult run_case(const Config& config, const std::optional<RunOptions>& files,
                       const RunCaseControls& controls);

}  // namespace opshock::cli
