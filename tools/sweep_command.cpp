// opshock sweep [CONFIG] --g LEVELS [--jobs N] [--set ...] [--out DIR]: the shock run at each
// of several shock levels (DESIGN.md 5), each level its own `opshock run` child process
// (DIR/g+200/: history.csv, summary.json, plots, run.log with the child's output), at most N
// at a time. Writes DIR/config.toml (the effective case every child reads), DIR/sweep.csv
// (one row per level, sorted by level: the summaries' extrema and events) and PNG plots over
// the shock level like the reference study's figures 18-20, 27 and 28; a progress line for
// the whole sweep on stderr. Each level is deterministic and runs alone, so the results do
// not depend on N. A failed level is a row with its status; exit 1 if any level failed.

#include "core/config_error.hpp"
#include "core/number_format.hpp"
#include "core/output.hpp"
#include "solvers/memory_limit.hpp"
#include "tools/cli_options.hpp"
#include "tools/command.hpp"
#include "tools/plot.hpp"
#include "tools/stop_signals.hpp"
#include "tools/summary_keys.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace opshock::cli {

namespace {

namespace fs = std::filesystem;

// More levels than this is almost surely a mistyped step (e.g. 0:600:0.1).
constexpr std::size_t kMaxLevels = 1000;

struct SweepOptions {
  RunOptions run;
  std::string levels;  // START:STOP:STEP or a comma list, in G
  unsigned jobs = 0;   // 0: the number of cores
};

// --- Shock levels -------------------------------------------------------------------------

struct LevelsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double parse_level(const std::string& text, const std::string& what) {
  double value = 0.0;
  if (!parse_number(text, value) || !std::isfinite(value))
    throw LevelsError(what + " \"" + text + "\" is not a finite number");
  return value == 0.0 ? 0.0 : value;  // -0 is 0
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

// The shock levels (G) of "START:STOP:STEP" (START + k STEP for k = 0, 1, ... while not past
// STOP, computed from k so no rounding accumulates; STOP is included when it lies on the
// grid within 1e-9 of a step) or of a comma list "-200,200,500"; ascending, no duplicates.
std::vector<double> parse_levels(const std::string& spec) {
  if (spec.empty()) throw LevelsError("no levels given");
  std::vector<double> levels;
  if (spec.find(':') != std::string::npos) {
    const std::vector<std::string> parts = split(spec, ':');
    if (parts.size() != 3) throw LevelsError("a range is START:STOP:STEP, got \"" + spec + "\"");
    const double start = parse_level(parts[0], "START");
    const double stop = parse_level(parts[1], "STOP");
    const double step = parse_level(parts[2], "STEP");
    if (step == 0.0) throw LevelsError("STEP is 0");
    const double steps = (stop - start) / step;
    if (steps < -1e-9)
      throw LevelsError("STEP " + format_shortest(step) + " goes away from STOP " +
                        format_shortest(stop) + " (START " + format_shortest(start) + ")");
    const double count = std::floor(std::max(steps, 0.0) + 1e-9) + 1.0;
    if (count > static_cast<double>(kMaxLevels))
      throw LevelsError(format_shortest(count) + " levels, more than " +
                        std::to_string(kMaxLevels));
    for (int k = 0; k < static_cast<int>(count); ++k) {
      const double g = start + k * step;
      levels.push_back(g == 0.0 ? 0.0 : g);
    }
  } else {
    for (const std::string& part : split(spec, ',')) levels.push_back(parse_level(part, "level"));
    if (levels.size() > kMaxLevels)
      throw LevelsError(std::to_string(levels.size()) + " levels, more than " +
                        std::to_string(kMaxLevels));
  }
  std::sort(levels.begin(), levels.end());
  const auto twin = std::adjacent_find(levels.begin(), levels.end());
  if (twin != levels.end()) throw LevelsError("level " + format_shortest(*twin) + " appears twice");
  return levels;
}

// The folder of a level: "g+200", "g-800", "g+0"; a non-integer level keeps its shortest
// exact decimal form, "g+12.5", "g-0.25".
std::string level_name(double g) {
  if (g == std::round(g) && std::abs(g) < 1e15) {
    char text[32];
    std::snprintf(text, sizeof text, "g%+lld", static_cast<long long>(g));
    return text;
  }
  return std::string("g") + (g > 0.0 ? "+" : "") + format_shortest(g);
}

// --- Child processes ------------------------------------------------------------------------

// One `opshock run` child: its level, folder and, once it ended, its wait status.
struct Level {
  double g = 0.0;
  fs::path dir;  // the level run's --out
  fs::path log;  // its output: beside dir while it runs, dir/run.log once it ended
  pid_t pid = -1;
  std::optional<int> wait_status;
  std::string spawn_error;
};

fs::path this_executable() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("cannot find the running opshock executable: " + error.message());
  return exe;
}

// Starts `exe run CONFIG --shock-g=G --out DIR --quiet` with stdout and stderr to level.log
// (DIR.log: DIR is the level run's own results folder, which it replaces when it ends) and
// stdin from /dev/null, in a process group of its own.
// On failure returns -1 and sets level.spawn_error.
pid_t spawn_level(const fs::path& exe, const fs::path& config, Level& level) {
  const fs::path& log = level.log;
  std::vector<std::string> args{exe.string(),       "run",
                                config.string(),    "--shock-g=" + format_shortest(level.g),
                                "--out",            level.dir.string(),
                                "--quiet"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  // Each level in its own process group: a terminal's Ctrl-C reaches the sweep alone, which
  // forwards it once to every running level.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, exe.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) {
    level.spawn_error = std::string("cannot start ") + exe.string() + ": " + std::strerror(error);
    return -1;
  }
  return pid;
}

// --- Results --------------------------------------------------------------------------------

// The sweep.csv columns, in order (wall_time_s last, so a comparison can drop it). After
// shock_G and status, each is the summary.json key of the same name (air_bearing_broke 0/1;
// empty when the level has no summary or the event did not happen).
const std::vector<std::string>& sweep_columns() {
  static const std::vector<std::string> columns{
      "shock_G",
      "status",
      summary_key::kMaxNominalFlyHeight_nm,
      summary_key::kMinNominalFlyHeight_nm,
      summary_key::kMinFlyHeight_nm,
      summary_key::kMaxAirBearingForce_N,
      summary_key::kMinAirBearingForce_N,
      summary_key::kMaxContactForce_N,
      summary_key::kMaxImpactForce_N,
      summary_key::kAirBearingBroke,
      summary_key::kBreakTime_s,
      summary_key::kFirstContactTime_s,
      summary_key::kFirstImpactTime_s,
      summary_key::kSteps,
      summary_key::kRejectedSteps,
      summary_key::kWallTime_s};
  return columns;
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

// The last non-empty line of a child's run.log, for the status of a failed level.
std::string last_log_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  const auto start = last.find_last_of('\r');  // a progress line's final state
  return start == std::string::npos ? last : last.substr(start + 1);
}

struct LevelResult {
  double g = 0.0;
  bool ok = false;
  std::string status;     // "ok", "stopped: <why>", "failed: <why>"
  nlohmann::json summary;  // the level's summary.json, or null
  fs::path log;            // the level run's output, relative to the sweep's folder
};

LevelResult collect(const Level& level) {
  LevelResult r;
  r.g = level.g;
  r.log = level.log.filename() == "run.log" ? level.dir.filename() / "run.log"
                                            : level.log.filename();
  const fs::path summary_path = level.dir / "summary.json";
  if (!level.spawn_error.empty()) {
    r.status = "failed: " + level.spawn_error;
    return r;
  }
  const int ws = *level.wait_status;
  std::string exit_text;
  if (WIFEXITED(ws)) exit_text = "exit status " + std::to_string(WEXITSTATUS(ws));
  else if (WIFSIGNALED(ws)) exit_text = "killed by signal " + std::to_string(WTERMSIG(ws));
  else exit_text = "wait status " + std::to_string(ws);

  if (fs::exists(summary_path)) {
    try {
      std::ifstream in(summary_path);
      r.summary = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      r.summary = nullptr;
      r.status = "failed: unreadable summary.json (" + std::string(e.what()) + ")";
      return r;
    }
  }
  const bool exited_ok = WIFEXITED(ws) && WEXITSTATUS(ws) == kExitSuccess;
  const bool completed = r.summary.is_object() && r.summary.value(summary_key::kCompleted, false);
  if (exited_ok && completed) {
    r.ok = true;
    r.status = "ok";
  } else if (r.summary.is_object() && !completed && WIFEXITED(ws) &&
             WEXITSTATUS(ws) == kExitFailure) {
    // The message's first line says why; later lines carry timings, which would make the
    // CSV differ between identical sweeps.
    const std::string message = r.summary.value(summary_key::kMessage, std::string("(no message)"));
    r.status = "stopped: " + message.substr(0, message.find('\n'));
    // Extrema up to the stop are results; with no step taken (no steady state) there are none.
    if (r.summary.value(summary_key::kSteps, 0) == 0) r.summary = nullptr;
  } else {
    r.summary = nullptr;  // whatever it holds is not this run's result
    const std::string why = last_log_line(level.log);
    r.status = "failed: " + exit_text + (why.empty() ? "" : " (" + why + ")");
  }
  r.status = plain_field(r.status);
  return r;
}

std::string csv_value(const nlohmann::json& summary, const std::string& column) {
  if (!summary.is_object() || !summary.contains(column)) return "";
  const nlohmann::json& v = summary.at(column);
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number()) return format_shortest(v.get<double>());
  return "";  // null: no such event
}

// Writes sweep.csv atomically: the header and one row per finished level, by level.
void write_sweep_csv(const fs::path& file, std::vector<LevelResult> results) {
  std::sort(results.begin(), results.end(),
            [](const LevelResult& a, const LevelResult& b) { return a.g < b.g; });
  std::string text;
  for (const std::string& c : sweep_columns()) text += (text.empty() ? "" : ",") + c;
  text += "\n";
  for (const LevelResult& r : results) {
    std::string line = format_shortest(r.g) + "," + r.status;
    for (std::size_t k = 2; k < sweep_columns().size(); ++k)
      line += "," + csv_value(r.summary, sweep_columns()[k]);
    text += line + "\n";
  }
  write_text_file_atomically(file, text);
}

// Plots over the shock level like the study's figures 18 (nominal fly height), 19 and 27
// (air-bearing force), 20 and 28 (contact and impact force), here over the whole swept range.
// Maxima and minima are apart: once the bearing breaks, the maxima (a slider micrometres
// off the disk, the squeeze film of its slap) dwarf the minima (the tension before the break).
void plot_sweep(const fs::path& dir, bool quiet) {
  using plot::Curve;
  using plot::LinePlot;
  const fs::path csv = dir / "sweep.csv";
  const std::string x = "shock level (G)";
  const auto curve = [](const char* column, const char* title, double factor) {
    return Curve{"shock_G", column, title, 1.0, factor};
  };
  const std::vector<LinePlot> plots{
      {csv, dir / "max_fly_height_vs_G.png", "Maximum nominal fly height over the shock level",
       x, "fly height (nm)", {curve(summary_key::kMaxNominalFlyHeight_nm, "max nominal", 1.0)}},
      {csv, dir / "min_fly_height_vs_G.png", "Minimum fly height over the shock level", x,
       "fly height (nm)",
       {curve(summary_key::kMinNominalFlyHeight_nm, "min nominal", 1.0),
        curve(summary_key::kMinFlyHeight_nm, "min (any point)", 1.0)}},
      {csv, dir / "max_air_bearing_force_vs_G.png",
       "Maximum air-bearing force over the shock level", x, "force (mN)",
       {curve(summary_key::kMaxAirBearingForce_N, "max", 1e3)}},
      {csv, dir / "min_air_bearing_force_vs_G.png",
       "Minimum air-bearing force over the shock level (< 0: tension)", x, "force (mN)",
       {curve(summary_key::kMinAirBearingForce_N, "min", 1e3)}},
      {csv, dir / "contact_force_vs_G.png", "Maximum contact and impact force over the shock level",
       x, "force (mN)",
       {curve(summary_key::kMaxContactForce_N, "asperity contact", 1e3),
        curve(summary_key::kMaxImpactForce_N, "impact", 1e3)}},
  };
  plot::render_all(plots, "sweep", quiet);
}

std::string duration_text(double s) {
  char text[32];
  if (s < 60.0) std::snprintf(text, sizeof text, "%.0f s", s);
  else if (s < 3600.0) std::snprintf(text, sizeof text, "%dm%02ds", int(s) / 60, int(s) % 60);
  else std::snprintf(text, sizeof text, "%dh%02dm", int(s) / 3600, int(s) % 3600 / 60);
  return text;
}

void print_table(const std::vector<LevelResult>& results) {
  std::printf("%8s  %9s %9s %9s  %9s %9s  %9s %9s  %5s  %s\n", "G", "max nFH", "min nFH",
              "min FH", "max AB", "min AB", "contact", "impact", "broke", "status");
  std::printf("%8s  %9s %9s %9s  %9s %9s  %9s %9s  %5s\n", "", "(nm)", "(nm)", "(nm)", "(mN)",
              "(mN)", "(mN)", "(mN)", "");
  for (const LevelResult& r : results) {
    const auto num = [&](const char* key, double factor) {
      char text[32] = "-";
      if (r.summary.is_object() && r.summary.contains(key) && r.summary.at(key).is_number())
        std::snprintf(text, sizeof text, "%.3f", r.summary.at(key).get<double>() * factor);
      return std::string(text);
    };
    const std::string broke = !r.summary.is_object() ? "-"
                              : r.summary.value(summary_key::kAirBearingBroke, false) ? "yes"
                                                                            : "no";
    std::printf("%+8g  %9s %9s %9s  %9s %9s  %9s %9s  %5s  %s\n", r.g,
                num(summary_key::kMaxNominalFlyHeight_nm, 1).c_str(),
                num(summary_key::kMinNominalFlyHeight_nm, 1).c_str(), num(summary_key::kMinFlyHeight_nm, 1).c_str(),
                num(summary_key::kMaxAirBearingForce_N, 1e3).c_str(),
                num(summary_key::kMinAirBearingForce_N, 1e3).c_str(),
                num(summary_key::kMaxContactForce_N, 1e3).c_str(), num(summary_key::kMaxImpactForce_N, 1e3).c_str(),
                broke.c_str(), r.status.c_str());
  }
}

int run_sweep(const SweepOptions& o) {
  std::vector<double> gs;
  try {
    gs = parse_levels(o.levels);
  } catch (const LevelsError& e) {
    std::cerr << "opshock sweep: --g " << o.levels << ": " << e.what()
              << " (START:STOP:STEP, e.g. -800:600:100, or a list, e.g. -200,200,500)\n";
    return kExitBadInput;
  }
  Config config = config_from_options(o.run.config);
  if (config.shock.shape == ShockShape::kTabulated)
    throw ConfigError({"a sweep sets shock.amplitude_G per level, which a tabulated pulse "
                       "(shock.shape = \"tabulated\") does not use"});
  for (double g : gs) {  // every level must be a valid case before anything runs
    Config level_config = config;
    level_config.shock.amplitude_G = g;
    validate_config(level_config);
  }
  const double level_bytes = check_grid_memory(config);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::size_t jobs = std::min<std::size_t>(o.jobs > 0 ? o.jobs : cores, gs.size());
  // Levels at a time share the memory: no more of them than fit in it together.
  const auto fitting = static_cast<std::size_t>(std::max(1.0, memory_limit().bytes / level_bytes));
  if (jobs > fitting) {
    std::cerr << "opshock sweep: " << fitting << " levels at a time, not " << jobs
              << ": each needs about " << describe_bytes_approximately(level_bytes) << " of the "
              << describe_bytes_approximately(memory_limit().bytes) << " opshock may use ("
              << memory_limit().source << ")\n";
    jobs = fitting;
  }

  // The sweep's own results folder (written as DIR.partial, moved into place at the end), so an
  // earlier sweep's levels never stay beside this one's.
  const std::unique_ptr<ResultsFolder> folder = open_results_folder(o.run, config, "sweep");
  const fs::path dir = fs::absolute(folder->work());
  const fs::path config_file = fs::absolute(dir / "config.toml");
  const fs::path exe = this_executable();
  std::vector<Level> levels;
  for (double g : gs) {
    Level level;
    level.g = g;
    level.dir = dir / level_name(g);
    level.log = dir / (level_name(g) + ".log");
    levels.push_back(std::move(level));
  }
  if (!o.run.quiet)
    std::fprintf(stderr,
                 "opshock sweep: %zu levels from %+g to %+g G, %zu at a time, in %s (moved to "
                 "%s at the end)\n",
                 levels.size(), gs.front(), gs.back(), jobs, folder->work().string().c_str(),
                 folder->final().string().c_str());

  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  std::size_t next = 0, done = 0, failed = 0;
  std::map<pid_t, std::size_t> running;
  std::vector<LevelResult> results;
  double last_shown = -1.0;
  const auto show_progress = [&](bool force) {
    if (o.run.quiet) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (!force && elapsed - last_shown < 1.0) return;
    last_shown = elapsed;
    std::string eta = "-";
    if (done > 0 && done < levels.size())
      eta = duration_text(elapsed / double(done) * double(levels.size() - done));
    std::fprintf(stderr, "\r  sweep: %zu/%zu levels done, %zu running, %zu failed, %s elapsed, "
                 "ETA %s   ",
                 done, levels.size(), running.size(), failed, duration_text(elapsed).c_str(),
                 eta.c_str());
  };
  const auto finish = [&](std::size_t k) {
    Level& level = levels[k];
    // The log joins the level's results folder (if the level run made one).
    std::error_code error;
    if (fs::is_directory(level.dir, error)) {
      fs::rename(level.log, level.dir / "run.log", error);
      if (!error) level.log = level.dir / "run.log";
    }
    results.push_back(collect(level));
    ++done;
    if (!results.back().ok) ++failed;
    write_sweep_csv(dir / "sweep.csv", results);
    show_progress(true);
  };

  // SIGINT/SIGTERM: forwarded once to every running level (each stops after its current step
  // and keeps its results), no level is started after it, and the sweep waits for them.
  const StopSignals signals;
  bool forwarded = false;
  try {
    while (done < levels.size()) {
      if (StopSignals::received() != 0) {
        if (!forwarded) {
          for (const auto& [child_pid, level] : running) kill(child_pid, StopSignals::received());
          forwarded = true;
        }
        if (running.empty()) break;
      }
      while (StopSignals::received() == 0 && running.size() < jobs && next < levels.size()) {
        const std::size_t k = next++;
        const pid_t pid = spawn_level(exe, config_file, levels[k]);
        if (pid < 0) finish(k);
        else running[pid] = k;
      }
      if (running.empty()) continue;
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid < 0 && errno != EINTR)
        throw std::runtime_error(std::string("waiting for the level runs: ") + std::strerror(errno));
      const auto child = pid > 0 ? running.find(pid) : running.end();
      if (child == running.end()) {
        show_progress(false);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        continue;
      }
      const std::size_t k = child->second;
      running.erase(child);
      levels[k].wait_status = status;
      finish(k);
    }
  } catch (...) {
    // Whatever failed here (writing sweep.csv, waiting), no level run may outlive the sweep
    // and write into the folder it leaves: stop them, wait for them, then report.
    for (const auto& [child_pid, level] : running) kill(child_pid, SIGTERM);
    for (const auto& [child_pid, level] : running) {
      int status = 0;
      while (waitpid(child_pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
    throw;
  }
  if (!o.run.quiet) std::fprintf(stderr, "\n");
  if (const int signal_number = StopSignals::received(); signal_number != 0) {
    folder->publish();
    std::cerr << "opshock sweep: interrupted by " << signal_name(signal_number) << ": "
              << results.size() << " of " << levels.size()
              << " levels ended (the interrupted ones keep their results up to there), "
              << levels.size() - next << " not started; sweep.csv lists the ended ones\n";
    return 128 + signal_number;
  }

  std::sort(results.begin(), results.end(),
            [](const LevelResult& a, const LevelResult& b) { return a.g < b.g; });
  plot_sweep(dir, o.run.quiet);
  folder->publish();
  print_table(results);
  if (failed > 0) {
    std::cerr << "opshock sweep: " << failed << " of " << results.size()
              << " levels did not complete:\n";
    for (const LevelResult& r : results)
      if (!r.ok)
        std::cerr << "  " << level_name(r.g) << ": " << r.status << " (see "
                  << (folder->final() / r.log).string() << ")\n";
    return kExitFailure;
  }
  return kExitSuccess;
}

}  // namespace

Command add_sweep_command(CLI::App& parent) {
  CLI::App* command = parent.add_subcommand(
      "sweep", "the shock run at each of several shock levels, each its own run (DIR/g+200/ "
               "...), in parallel; writes sweep.csv (the extrema per level) and PNG plots over "
               "the shock level");
  auto options = std::make_shared<SweepOptions>();
  add_run_options(*command, options->run);
  command
      ->add_option("--g", options->levels,
                   "shock levels (G): START:STOP:STEP (STOP included when on the grid), e.g. "
                   "-800:600:100, or a list, e.g. -200,200,500")
      ->type_name("LEVELS")
      ->required();
  command
      ->add_option("--jobs", options->jobs,
                   "levels run at a time (processes); default: the number of cores")
      ->check(CLI::PositiveNumber);
  return {command, [options] { return run_sweep(*options); }};
}

}  // namespace opshock::cli
