#include "tools/study_runner.hpp"

#include "core/config_error.hpp"
#include "core/csv_fields.hpp"
#include "core/number_format.hpp"
#include "core/output.hpp"
#include "core/thread_count.hpp"
#include "solvers/memory_limit.hpp"
#include "tools/command.hpp"
#include "tools/convergence_check.hpp"
#include "tools/progress_line.hpp"
#include "tools/results_folder.hpp"
#include "tools/stop_signals.hpp"
#include "tools/study_cluster.hpp"
#include "tools/summary_keys.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <thread>

extern char** environ;

namespace opshock::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr char kRecordFile[] = "study.json";

// The opshock executable the points run: OPSHOCK_EXECUTABLE when set (a process that is not
// `opshock` itself, such as python3 with the opshock module, names it there), else this one.
fs::path this_executable() {
  if (const char* named = std::getenv(kExecutableVariable)) return fs::path(named);
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (error)
    throw std::runtime_error("cannot find the running opshock executable: " + error.message());
  return exe;
}

// Where a point's run writes (its own --out) and its output while it runs (beside it; moved
// into it as run.log when it ends).
fs::path point_dir(const fs::path& study_dir, const StudyPoint& p) { return study_dir / p.name; }
fs::path running_log(const fs::path& study_dir, const StudyPoint& p) {
  return study_dir / (p.name + ".log");
}

// Starts `exe run CONFIG --out DIR --quiet ARGS... SHARED_ARGS...` with stdout and stderr to
// DIR.log and stdin from /dev/null, in a process group of its own (a terminal's Ctrl-C reaches
// the study alone, which forwards it once to every running point). Returns the pid, or -1 with
// `error` set.
pid_t spawn_point(const fs::path& exe, const fs::path& study_dir, const StudyPoint& p,
                  const std::vector<std::string>& shared_args, std::string& error) {
  std::vector<std::string> args{exe.string(), "run", (study_dir / "config.toml").string(),
                                "--out", point_dir(study_dir, p).string(), "--quiet"};
  args.insert(args.end(), p.run_args.begin(), p.run_args.end());
  args.insert(args.end(), shared_args.begin(), shared_args.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const fs::path log = running_log(study_dir, p);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  // The environment, with the study's pid for stop_with_study (an earlier value replaced).
  std::vector<std::string> variables;
  const std::string prefix = std::string(kStudyPidVariable) + "=";
  for (char** v = environ; *v != nullptr; ++v)
    if (std::string_view(*v).rfind(prefix, 0) != 0) variables.emplace_back(*v);
  variables.push_back(prefix + std::to_string(getpid()));
  const std::string folder_prefix = std::string(kStudyFolderVariable) + "=";
  variables.erase(std::remove_if(variables.begin(), variables.end(),
                                 [&](const std::string& v) { return v.rfind(folder_prefix, 0) == 0; }),
                  variables.end());
  variables.push_back(folder_prefix + study_dir.string());
  std::vector<char*> envp;
  for (std::string& v : variables) envp.push_back(v.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int failure =
      posix_spawn(&pid, exe.c_str(), &actions, &attributes, argv.data(), envp.data());
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (failure != 0) {
    error = "cannot start " + exe.string() + ": " + std::strerror(failure);
    return -1;
  }
  return pid;
}

// The ended point's log joins its results folder (if its run made one).
void file_log(const fs::path& study_dir, const StudyPoint& p) {
  std::error_code error;
  if (fs::is_directory(point_dir(study_dir, p), error))
    fs::rename(running_log(study_dir, p), point_dir(study_dir, p) / "run.log", error);
}

// A CSV field of free text: no commas, quotes or line breaks (so every reader splits it right).
std::string plain_field(std::string text) {
  for (char& c : text) {
    if (c == ',') c = ';';
    if (c == '"') c = '\'';
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

// The last non-empty line of a point's log, for the status of a failed point.
std::string last_log_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  const auto start = last.find_last_of('\r');  // a progress line's final state
  return start == std::string::npos ? last : last.substr(start + 1);
}

std::optional<nlohmann::json> read_summary(const fs::path& file, std::string& error) {
  if (!fs::exists(file)) return std::nullopt;
  try {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    error = e.what();
    return nlohmann::json();
  }
}

// How point `index` ended, from its wait status (or the reason it did not start) and its
// summary.json.
PointResult collect(const fs::path& study_dir, const StudyPlan& plan, std::size_t index,
                    int wait_status, const std::string& spawn_error) {
  const StudyPoint& p = plan.points[index];
  PointResult r;
  r.index = index;
  const bool filed = fs::exists(point_dir(study_dir, p) / "run.log");
  const fs::path log = filed ? point_dir(study_dir, p) / "run.log" : running_log(study_dir, p);
  r.log = filed ? fs::path(p.name) / "run.log" : fs::path(p.name + ".log");
  if (!spawn_error.empty()) {
    r.status = plain_field("failed: " + spawn_error);
    return r;
  }
  const int ws = wait_status;
  std::string exit_text;
  if (WIFEXITED(ws)) exit_text = "exit status " + std::to_string(WEXITSTATUS(ws));
  else if (WIFSIGNALED(ws)) exit_text = "killed by signal " + std::to_string(WTERMSIG(ws));
  else exit_text = "wait status " + std::to_string(ws);

  std::string unreadable;
  r.summary = read_summary(point_dir(study_dir, p) / "summary.json", unreadable)
                  .value_or(nlohmann::json());
  if (!unreadable.empty()) {
    r.summary = nullptr;
    r.status = plain_field("failed: unreadable summary.json (" + unreadable + ")");
    return r;
  }
  const bool exited_ok = WIFEXITED(ws) && WEXITSTATUS(ws) == kExitSuccess;
  const bool completed = r.summary.is_object() && r.summary.value(summary_key::kCompleted, false);
  const bool interrupted = r.summary.is_object() &&
                           r.summary.value(summary_key::kInterrupted, false);
  if (exited_ok && completed) {
    r.ok = true;
    r.status = "ok";
  } else if (r.summary.is_object() && !completed &&
             ((WIFEXITED(ws) && WEXITSTATUS(ws) == kExitFailure) || interrupted)) {
    // The message's first line says why; later lines carry timings, which would make the
    // CSV differ between identical studies.
    const std::string message =
        r.summary.value(summary_key::kMessage, std::string("(no message)"));
    r.status = "stopped: " + message.substr(0, message.find('\n'));
    // Extrema up to the stop are results; with no step taken (no steady state) there are none.
    if (r.summary.value(summary_key::kSteps, 0) == 0) r.summary = nullptr;
  } else {
    r.summary = nullptr;  // whatever it holds is not this run's result
    const std::string why = last_log_line(log);
    r.status = "failed: " + exit_text + (why.empty() ? "" : " (" + why + ")");
  }
  r.status = plain_field(r.status);
  return r;
}

// Whether a point's result is final: a resumed study does not run it again. A run stopped by a
// signal is not (it did not end by itself), nor one that failed (a crash, a full disk).
bool is_final(const PointResult& r) {
  return r.ok || (r.status.rfind("stopped: ", 0) == 0 &&
                  !(r.summary.is_object() && r.summary.value(summary_key::kInterrupted, false)) &&
                  r.status.find("interrupted by") == std::string::npos);
}

void write_csv(const fs::path& file, const StudyPlan& plan, std::vector<PointResult> results) {
  std::sort(results.begin(), results.end(),
            [](const PointResult& a, const PointResult& b) { return a.index < b.index; });
  std::string text;
  for (const std::string& c : plan.leading_columns) text += c + ",";
  text += "status";
  if (plan.outcome_column) text += ",outcome";
  for (const std::string& c : study_result_columns()) text += "," + c;
  text += "\n";
  for (const PointResult& r : results) {
    std::string line;
    for (const std::string& f : plan.points[r.index].fields) line += f + ",";
    line += r.status;
    if (plan.outcome_column) line += "," + point_outcome(r);
    for (const std::string& c : study_result_columns()) line += "," + study_csv_value(r.summary, c);
    text += line + "\n";
  }
  write_text_file_atomically(file, text);
}

// --- The record of the points, and resuming ---------------------------------------------------

nlohmann::json record_of(const StudyPlan& plan) {
  nlohmann::json points = nlohmann::json::array();
  for (const StudyPoint& p : plan.points)
    points.push_back({{"name", p.name}, {"run_args", p.run_args}, {"fields", p.fields}});
  return {{"command", plan.command},
          {"csv", plan.csv_name},
          {"leading_columns", plan.leading_columns},
          {"points", points}};
}

std::string file_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The status column of each row of an earlier CSV, by the row's leading fields.
std::map<std::vector<std::string>, std::string> earlier_statuses(const fs::path& csv,
                                                                 std::size_t leading) {
  std::map<std::vector<std::string>, std::string> statuses;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = split_csv_fields(line);
    if (fields.size() <= leading) continue;
    statuses[std::vector<std::string>(fields.begin(), fields.begin() + leading)] = fields[leading];
  }
  return statuses;
}

// Resuming: the earlier folder must hold an earlier run of this same study (else ConfigError).
void check_resumable(const fs::path& earlier, const StudyPlan& plan,
                     const std::string& new_config_toml) {
  const std::string name = "--resume --out " + plan.run.out_dir;
  const fs::path record_file = earlier / kRecordFile;
  if (!fs::exists(record_file))
    throw ConfigError({name + ": " + earlier.string() + " holds no " + std::string(kRecordFile) +
                       ", so it is not the folder of an opshock study or sweep that could be "
                       "resumed; run without --resume to replace it"});
  nlohmann::json record;
  try {
    std::ifstream in(record_file);
    record = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw ConfigError({name + ": " + record_file.string() + " cannot be read: " + e.what()});
  }
  if (record != record_of(plan))
    throw ConfigError({name + ": " + earlier.string() + " holds a study of other points (" +
                       kRecordFile + "); resume it with the same --vary/--g, --samples and "
                       "--seed, or run without --resume to start anew"});
  if (file_text(earlier / "config.toml") != new_config_toml)
    throw ConfigError({name + ": " + earlier.string() + "'s config.toml is another case than "
                       "this command's; resume with the same CONFIG and --set, or run without "
                       "--resume to start anew"});
  for (const StudyPoint& p : plan.points) {
    std::string holder;
    if (ResultsFolder::in_use(point_dir(earlier, p), holder))
      throw ConfigError({name + ": the point " + p.name + " is still being written by " +
                         (holder.empty() ? std::string("another process") : "pid " + holder) +
                         " (a run of the study that was stopped, which ends after its current "
                         "step); resume once it has ended"});
  }
}

// Resuming in the work folder `dir`: the results of the earlier study's final points; whatever
// the others left is removed, so they run anew.
std::vector<PointResult> keep_final_points(const fs::path& dir, const StudyPlan& plan) {
  const auto statuses = earlier_statuses(dir / plan.csv_name, plan.leading_columns.size());
  std::vector<PointResult> kept;
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    const StudyPoint& p = plan.points[k];
    const auto row = statuses.find(p.fields);
    std::string unreadable;
    std::optional<nlohmann::json> summary;
    if (row != statuses.end())
      summary = read_summary(point_dir(dir, p) / "summary.json", unreadable);
    if (summary && unreadable.empty() && fs::exists(point_dir(dir, p) / "run.log")) {
      PointResult r;
      r.index = k;
      r.status = row->second;
      r.ok = r.status == "ok";
      r.summary = *summary;
      if (r.status.rfind("stopped: ", 0) == 0 && r.summary.value(summary_key::kSteps, 0) == 0)
        r.summary = nullptr;
      r.log = fs::path(p.name) / "run.log";
      if (is_final(r)) {
        kept.push_back(std::move(r));
        continue;
      }
    }
    std::error_code error;  // what an unfinished point left: it runs anew
    for (const char* suffix : {"", ".partial", ".lock", ".log", ".failed"}) {
      fs::remove_all(dir / (p.name + suffix), error);
      if (error)
        throw std::runtime_error("cannot remove " + (dir / (p.name + suffix)).string() +
                                 " to run that point again: " + error.message());
    }
  }
  return kept;
}

std::string duration_text(double s) {
  char text[32];
  if (s < 60.0) std::snprintf(text, sizeof text, "%.0f s", s);
  else if (s < 3600.0) std::snprintf(text, sizeof text, "%dm%02ds", int(s) / 60, int(s) % 60);
  else std::snprintf(text, sizeof text, "%dh%02dm", int(s) / 3600, int(s) % 3600 / 60);
  return text;
}

// The points running in this process: child pid -> point index.
class LocalPoints {
 public:
  // shared_args: after every point's own run arguments (point_thread_arguments).
  LocalPoints(fs::path exe, fs::path dir, const StudyPlan& plan,
              std::vector<std::string> shared_args)
      : exe_(std::move(exe)), dir_(std::move(dir)), plan_(plan),
        shared_args_(std::move(shared_args)) {}
  ~LocalPoints() { stop_and_wait(); }
  LocalPoints(const LocalPoints&) = delete;
  LocalPoints& operator=(const LocalPoints&) = delete;

  std::size_t running() const { return running_.size(); }

  // Starts point k; false (with `error`) when it could not start.
  bool start(std::size_t k, std::string& error) {
    const pid_t pid = spawn_point(exe_, dir_, plan_.points[k], shared_args_, error);
    if (pid < 0) return false;
    running_[pid] = k;
    return true;
  }

  // A point that ended (its log filed), if one did; does not wait.
  bool reap(std::size_t& k, int& wait_status) {
    if (running_.empty()) return false;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid < 0 && errno != EINTR && errno != ECHILD)
      throw std::runtime_error(std::string("waiting for the point runs: ") +
                               std::strerror(errno));
    const auto child = pid > 0 ? running_.find(pid) : running_.end();
    if (child == running_.end()) return false;
    k = child->second;
    running_.erase(child);
    wait_status = status;
    file_log(dir_, plan_.points[k]);
    return true;
  }

  void forward(int signal_number) {
    for (const auto& [pid, k] : running_) kill(pid, signal_number);
  }

  // No point run may outlive the study and write into the folder it leaves (after an error).
  void stop_and_wait() noexcept {
    for (const auto& [pid, k] : running_) kill(pid, SIGTERM);
    for (const auto& [pid, k] : running_) {
      int status = 0;
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
    running_.clear();
  }

 private:
  fs::path exe_;
  fs::path dir_;
  const StudyPlan& plan_;
  std::vector<std::string> shared_args_;
  std::map<pid_t, std::size_t> running_;
};

// The run arguments every point of this process gets after its own, sharing the cores among
// the points at a time: with solver.threads = 0 (the cores) each of `jobs` points gets
// usable_cores() / jobs threads (at least 1), and under MPI (`cluster`, whose ranks share a
// node's cores) 1. An explicit solver.threads stays; jobs_that_fit checks that it fits.
std::vector<std::string> point_thread_arguments(const StudyPlan& plan, std::size_t jobs,
                                                bool cluster) {
  if (plan.config.solver.threads > 0) return {};
  const std::size_t cores = static_cast<std::size_t>(usable_cores());
  const std::size_t threads =
      cluster ? 1 : std::max<std::size_t>(1, cores / std::max<std::size_t>(1, jobs));
  return {"--set", "solver.threads=" + std::to_string(threads)};
}

void pause_briefly() { std::this_thread::sleep_for(std::chrono::milliseconds(50)); }

// A rank other than 0: asks rank 0 for a point whenever a slot is free, runs it, reports its
// end; ends when rank 0 has no more points (or a stop signal came) and its points ended.
int run_worker(StudyCluster& cluster, const StudyPlan& plan, std::size_t jobs) {
  const ClusterMessage folder = cluster.receive();
  if (folder.kind != ClusterMessage::kFolder)
    throw std::runtime_error("MPI: rank " + std::to_string(cluster.rank()) +
                             " expected the study's folder first");
  if (folder.text.empty()) return kExitSuccess;  // rank 0 did not start the study; it reports
  LocalPoints local(this_executable(), folder.text, plan,
                    point_thread_arguments(plan, jobs, true));
  const StopSignals signals;
  bool asked = false, exhausted = false, forwarded = false;
  for (;;) {
    if (StopSignals::received() != 0 && !forwarded) {
      local.forward(StopSignals::received());
      forwarded = true;
    }
    const bool stopping = StopSignals::received() != 0 || forwarded;
    if (!asked && !exhausted && !stopping && local.running() < jobs) {
      cluster.send(0, cluster_message(cluster.rank(), ClusterMessage::kRequest));
      asked = true;
    }
    bool busy = false;
    ClusterMessage m;
    if (cluster.poll(m)) {
      busy = true;
      if (m.kind == ClusterMessage::kAssign) {
        asked = false;
        if (m.point < 0) {
          exhausted = true;
        } else if (stopping) {
          cluster.send(0, cluster_message(cluster.rank(), ClusterMessage::kDeclined, m.point));
        } else {
          std::string error;
          const auto k = static_cast<std::size_t>(m.point);
          if (!local.start(k, error))
            cluster.send(0, cluster_message(cluster.rank(), ClusterMessage::kDone, m.point, 0,
                                            error));
        }
      } else if (m.kind == ClusterMessage::kStop && !forwarded) {
        local.forward(m.wait_status);
        forwarded = true;
      }
    }
    std::size_t k = 0;
    int status = 0;
    if (local.reap(k, status)) {
      busy = true;
      cluster.send(0, cluster_message(cluster.rank(), ClusterMessage::kDone,
                                      static_cast<long>(k), status));
    }
    if (local.running() == 0 && !asked && (exhausted || stopping)) break;
    if (!busy) pause_briefly();
  }
  cluster.send(0, cluster_message(cluster.rank(), ClusterMessage::kBye));
  return kExitSuccess;
}


// --- Rank 0's parts: the jobs, the folder, the dispatcher and the end report -----------------

// The points at a time in this process: --jobs, else the cores (1 per rank under MPI), no more
// than there are points locally, and no more than fit together in opshock's memory (said on
// standard error by rank 0 when that is fewer).
std::size_t jobs_that_fit(const StudyPlan& plan, const StudyCluster* cluster) {
  const auto cores = static_cast<std::size_t>(usable_cores());
  // An explicit solver.threads: as many points at a time as their threads fit in the cores,
  // and --jobs refused when the points' threads (more than one each) do not.
  const auto threads = static_cast<std::size_t>(plan.config.solver.threads);
  if (threads > 1 && plan.jobs > 0 && !cluster && plan.jobs * threads > cores)
    throw ConfigError({"--jobs " + std::to_string(plan.jobs) + " with solver.threads = " +
                       std::to_string(threads) + " needs " + std::to_string(plan.jobs * threads) +
                       " cores, and this process may use " + std::to_string(cores) +
                       ": lower either, or set solver.threads = 0 to share the cores among the " +
                       plan.noun});
  const std::size_t default_jobs = threads > 0 ? std::max<std::size_t>(1, cores / threads) : cores;
  std::size_t jobs = plan.jobs > 0 ? plan.jobs : cluster ? 1 : default_jobs;
  if (!cluster) jobs = std::min(jobs, plan.points.size());
  if (plan.point_bytes <= 0.0) return jobs;
  const auto fitting =
      static_cast<std::size_t>(std::max(1.0, memory_limit().bytes / plan.point_bytes));
  if (jobs <= fitting) return jobs;
  if (!cluster || cluster->rank() == 0)
    std::cerr << "opshock " << plan.command << ": " << fitting << " " << plan.noun
              << " at a time, not " << jobs << ": each needs about "
              << describe_bytes_approximately(plan.point_bytes) << " of the "
              << describe_bytes_approximately(memory_limit().bytes) << " opshock may use ("
              << memory_limit().source << ")\n";
  return fitting;
}

// The study's results folder, prepared: its work folder (absolute) and the points that ended
// before (resuming).
struct StudyFolder {
  std::unique_ptr<ResultsFolder> folder;
  fs::path dir;
  std::vector<PointResult> results;
};

// Opens the results folder (refused when it holds one of the case's inputs), takes over an
// earlier study when resuming (after checking it is this study), and writes config.toml,
// study.json and the CSV of the points that ended before. Under MPI every other rank then gets
// the folder's path, or an empty one when this failed (it then ends, and the error is thrown).
StudyFolder prepare_study_folder(const StudyPlan& plan, StudyCluster* cluster) {
  const int ranks = cluster ? cluster->size() : 1;
  StudyFolder study;
  try {
    ResultsFolder::check_inputs_outside(fs::path(plan.run.out_dir),
                                        case_inputs(plan.run.config, plan.config));
    study.folder = std::make_unique<ResultsFolder>(
        fs::path(plan.run.out_dir), plan.command,
        plan.resume ? ResultsFolder::Mode::kResume : ResultsFolder::Mode::kStartAnew);
    study.dir = fs::absolute(study.folder->work());
    const std::string config_toml = config_to_toml(plan.config);
    if (!study.folder->earlier().empty()) {
      check_resumable(study.folder->earlier(), plan, config_toml);
      study.folder->take_over_earlier();
      study.results = keep_final_points(study.dir, plan);
    }
    write_text_file_atomically(study.dir / "config.toml", config_toml);
    write_text_file_atomically(study.dir / kRecordFile, record_of(plan).dump(2) + "\n");
    write_csv(study.dir / plan.csv_name, plan, study.results);
  } catch (...) {
    if (cluster)
      for (int r = 1; r < ranks; ++r)
        cluster->send(r, cluster_message(0, ClusterMessage::kFolder, -1, 0, ""));
    throw;
  }
  if (cluster)
    for (int r = 1; r < ranks; ++r)
      cluster->send(r, cluster_message(0, ClusterMessage::kFolder, -1, 0, study.dir.string()));
  return study;
}

// Rank 0's loop: starts the points that have not ended in this process (up to `jobs` at a
// time), hands them out to the other ranks on request, reaps the ended ones (their rows
// rewritten in the CSV as they end) and shows the progress; on a stop signal it forwards it
// once to the running points (and ranks) and starts no more.
class PointDispatcher {
 public:
  PointDispatcher(const StudyPlan& plan, StudyCluster* cluster, std::size_t jobs,
                  StudyFolder& study)
      : plan_(plan),
        cluster_(cluster),
        jobs_(jobs),
        ranks_(cluster ? cluster->size() : 1),
        study_(study),
        local_(this_executable(), study.dir, plan,
               point_thread_arguments(plan, jobs, cluster != nullptr)),
        workers_left_(ranks_ - 1) {
    std::vector<bool> ended(plan.points.size(), false);
    for (const PointResult& r : study.results) ended[r.index] = true;
    for (std::size_t k = 0; k < plan.points.size(); ++k)
      if (!ended[k]) queue_.push_back(k);
    already_ = study.results.size();
  }

  // The line on standard error that says what runs where (not with --quiet).
  void announce() const {
    if (plan_.run.quiet) return;
    const std::string who = "opshock " + plan_.command;
    std::fprintf(stderr, "%s: %zu %s", who.c_str(), plan_.points.size(), plan_.noun.c_str());
    if (plan_.resume)
      std::fprintf(stderr, " (%zu ended before, %zu to run)", already_, queue_.size());
    if (cluster_) std::fprintf(stderr, ", %d MPI ranks with %zu at a time each", ranks_, jobs_);
    else std::fprintf(stderr, ", %zu at a time", jobs_);
    std::fprintf(stderr, ", in %s (moved to %s at the end)\n",
                 study_.folder->work().string().c_str(),
                 study_.folder->final().string().c_str());
  }

  // Until every point ended, or a stop signal's points ended; returns the signal (0: none).
  // An error stops the local points (and, under MPI, aborts the ranks) and is thrown on.
  int run() {
    start_ = Clock::now();
    const StopSignals signals;
    try {
      for (;;) {
        forward_stop_signal();
        bool busy = start_local();
        busy = serve_ranks() || busy;
        busy = reap_local() || busy;
        if (local_.running() == 0 && remote_running_ == 0 && workers_left_ == 0 &&
            (next_ == queue_.size() || stop_signal_ != 0))
          break;
        if (!busy) {
          show_progress();
          pause_briefly();
        }
      }
    } catch (const std::exception& e) {
      local_.stop_and_wait();
      if (cluster_) {
        std::cerr << "opshock " << plan_.command << ": " << e.what() << "\n";
        cluster_->abort(kExitFailure);  // the other ranks stop their points as they end
      }
      throw;
    }
    progress_.finish();
    return stop_signal_;
  }

 private:
  void forward_stop_signal() {
    if (stop_signal_ != 0 || StopSignals::received() == 0) return;
    stop_signal_ = StopSignals::received();
    local_.forward(stop_signal_);
    if (cluster_)
      for (int r = 1; r < ranks_; ++r)
        cluster_->send(r, cluster_message(0, ClusterMessage::kStop, -1, stop_signal_));
  }

  bool start_local() {
    bool busy = false;
    while (stop_signal_ == 0 && local_.running() < jobs_ && next_ < queue_.size()) {
      const std::size_t k = queue_[next_++];
      std::string error;
      if (!local_.start(k, error)) finish(k, 0, error);
      busy = true;
    }
    return busy;
  }

  bool serve_ranks() {
    bool busy = false;
    ClusterMessage m;
    while (cluster_ && cluster_->poll(m)) {
      busy = true;
      switch (m.kind) {
        case ClusterMessage::kRequest:
          if (stop_signal_ == 0 && next_ < queue_.size()) {
            cluster_->send(m.source,
                           cluster_message(0, ClusterMessage::kAssign, long(queue_[next_++])));
            ++remote_running_;
          } else {
            cluster_->send(m.source, cluster_message(0, ClusterMessage::kAssign, -1));
          }
          break;
        case ClusterMessage::kDone:
          --remote_running_;
          finish(static_cast<std::size_t>(m.point), m.wait_status, m.text);
          break;
        case ClusterMessage::kDeclined:
          --remote_running_;
          break;
        case ClusterMessage::kBye:
          --workers_left_;
          break;
        default:
          throw std::runtime_error("MPI: an unexpected study message from rank " +
                                   std::to_string(m.source));
      }
    }
    return busy;
  }

  bool reap_local() {
    std::size_t k = 0;
    int status = 0;
    if (!local_.reap(k, status)) return false;
    finish(k, status, "");
    return true;
  }

  void finish(std::size_t k, int wait_status, const std::string& spawn_error) {
    study_.results.push_back(collect(study_.dir, plan_, k, wait_status, spawn_error));
    ++done_;
    if (!study_.results.back().ok) ++failed_;
    write_csv(study_.dir / plan_.csv_name, plan_, study_.results);
    show_progress();
  }

  void show_progress() {
    if (plan_.run.quiet) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const std::size_t to_run = queue_.size();
    std::string eta = "-";
    if (done_ > 0 && done_ < to_run)
      eta = duration_text(elapsed / double(done_) * double(to_run - done_));
    char text[256];
    std::snprintf(text, sizeof text,
                  "  %s: %zu/%zu %s done, %zu running, %zu failed, %s elapsed, ETA %s   ",
                  plan_.command.c_str(), already_ + done_, plan_.points.size(),
                  plan_.noun.c_str(), local_.running() + remote_running_, failed_,
                  duration_text(elapsed).c_str(), eta.c_str());
    const std::size_t ended = already_ + done_;
    progress_.update(double(ended) / double(plan_.points.size()), elapsed, text,
                     ended == plan_.points.size());
  }

  const StudyPlan& plan_;
  StudyCluster* cluster_;
  std::size_t jobs_;
  int ranks_;
  StudyFolder& study_;
  LocalPoints local_;
  std::vector<std::size_t> queue_;  // the points to run, in the plan's order
  std::size_t already_ = 0;         // points that ended before (resuming)
  std::size_t next_ = 0, done_ = 0, failed_ = 0, remote_running_ = 0;
  int workers_left_;
  int stop_signal_ = 0;
  Clock::time_point start_;
  // A terminal's line once a second; a log's at every tenth of the points or 30 s.
  ProgressLine progress_{ProgressLine::mode_of_standard_error(), 1.0};
};

// After the dispatcher: publishes the folder (after the plots and the table, when every point
// ran), reports the points that did not complete, and returns the exit status.
int report_study_end(const StudyPlan& plan, ResultsFolder& folder,
                     std::vector<PointResult>& results, int stop_signal) {
  const std::string who = "opshock " + plan.command;
  if (stop_signal != 0) {
    publish_after_report(folder);
    std::cerr << who << ": interrupted by " << signal_name(stop_signal) << ": "
              << results.size() << " of " << plan.points.size() << " " << plan.noun
              << " ended or were stopped (those keep their results up to there), "
              << plan.points.size() - results.size() << " not started; the CSV lists the "
              << "ended ones, and --resume runs the stopped and the missing ones\n";
    return 128 + stop_signal;
  }
  std::sort(results.begin(), results.end(),
            [](const PointResult& a, const PointResult& b) { return a.index < b.index; });
  if (plan.plot) plan.plot(fs::absolute(folder.work()), results);
  if (plan.print_table) plan.print_table(results);
  publish_after_report(folder);
  const auto not_ok = std::count_if(results.begin(), results.end(),
                                    [](const PointResult& r) { return !r.ok; });
  if (not_ok > 0) {
    std::cerr << who << ": " << not_ok << " of " << results.size() << " " << plan.noun
              << " did not complete:\n";
    for (const PointResult& r : results)
      if (!r.ok)
        std::cerr << "  " << plan.points[r.index].name << ": " << r.status << " (see "
                  << (folder.final() / r.log).string() << ")\n";
    return kExitFailure;
  }
  return kExitSuccess;
}

}  // namespace

const std::vector<std::string>& study_result_columns() {
  static const std::vector<std::string> columns{
      summary_key::kMaxNominalFlyHeight_nm, summary_key::kMinNominalFlyHeight_nm,
      summary_key::kMinFlyHeight_nm,        summary_key::kMaxAirBearingForce_N,
      summary_key::kMinAirBearingForce_N,   summary_key::kMaxContactForce_N,
      summary_key::kMaxImpactForce_N,       summary_key::kAirBearingBroke,
      summary_key::kBreakTime_s,            summary_key::kFirstContactTime_s,
      summary_key::kFirstImpactTime_s,      summary_key::kSteps,
      summary_key::kRejectedSteps,          summary_key::kWallTime_s};
  return columns;
}

std::string study_csv_value(const nlohmann::json& summary, const std::string& column) {
  if (!summary.is_object() || !summary.contains(column)) return "";
  const nlohmann::json& v = summary.at(column);
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number()) return format_shortest(v.get<double>());
  return "";  // null: no such event
}

void add_point_run_options(CLI::App& app, PointRunOptions& options, const std::string& command,
                           const std::string& noun) {
  app.add_option("--jobs", options.jobs,
                 noun + " run at a time (processes); default: the number of cores (divided by "
                 "solver.threads when that is set), or 1 per rank under MPI (mpirun -n N "
                 "opshock " + command + " ...); with solver.threads = 0 the " + noun +
                 " share the cores")
      ->check(CLI::PositiveNumber);
  app.add_flag("--resume", options.resume,
               "continue the " + command + " in --out (interrupted or killed): run only the " +
                   noun + " without a final result, after checking that the case and the " +
                   noun + " are the same");
  app.add_flag(kCheckConvergenceFlag, options.check_convergence,
               "each of the " + noun + " runs as `opshock run " + kCheckConvergenceFlag +
                   "`: a second time at a tenth of the time tolerances and a finer contact "
                   "patch, its summary.json holding `convergence`");
}

std::vector<std::string> with_point_run_arguments(std::vector<std::string> run_args,
                                                  const PointRunOptions& options) {
  if (options.check_convergence) run_args.emplace_back(kCheckConvergenceFlag);
  return run_args;
}

std::string point_outcome(const PointResult& r) {
  if (!r.ok || !r.summary.is_object()) return "";
  const auto positive = [&](const char* key) {
    return r.summary.contains(key) && r.summary.at(key).is_number() &&
           r.summary.at(key).get<double>() > 0.0;
  };
  const bool broke = r.summary.value(summary_key::kAirBearingBroke, false);
  const bool impact = positive(summary_key::kMaxImpactForce_N);
  const auto& names = point_outcomes();
  if (broke) return impact ? names[4] : names[3];
  if (impact) return names[2];
  return positive(summary_key::kMaxContactForce_N) ? names[1] : names[0];
}

int run_study_plan(const StudyPlan& plan) {
  const std::unique_ptr<StudyCluster> cluster = StudyCluster::join_if_launched();
  const std::size_t jobs = jobs_that_fit(plan, cluster.get());
  if (cluster && cluster->rank() != 0) return run_worker(*cluster, plan, jobs);

  // Rank 0, or the one process of a local study.
  StudyFolder study = prepare_study_folder(plan, cluster.get());
  PointDispatcher dispatcher(plan, cluster.get(), jobs, study);
  dispatcher.announce();
  const int stop_signal = dispatcher.run();
  return report_study_end(plan, *study.folder, study.results, stop_signal);
}

}  // namespace opshock::cli
