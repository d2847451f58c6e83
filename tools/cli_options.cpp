#include "tools/cli_options.hpp"

#include "core/config_error.hpp"
#include "core/input_file.hpp"
#include "core/output.hpp"
#include "solvers/analysis/case_setup.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>

namespace opshock::cli {

void add_config_options(CLI::App& command, ConfigOptions& options) {
  command.add_option("config", options.config_path,
                     "TOML configuration file ('-' reads standard input); without it, the "
                     "embedded default case (see print-default)");
  command
      .add_option("--set", options.overrides,
                  "override one key, e.g. --set operating.rpm=5400 --set shock.shape=haversine "
                  "(repeatable, applied after the file)")
      ->type_name("SECTION.KEY=VALUE")
      ->allow_extra_args(false);
}

void add_run_options(CLI::App& command, RunOptions& options) {
  add_config_options(command, options.config);
  command.add_option("--out", options.out_dir, "output folder, created if missing")
      ->capture_default_str();
  command.add_flag("--quiet", options.quiet, "no progress output on standard error");
}

namespace {

// The configuration on standard input: a read that fails (standard input closed, a folder) is
// bad input, never an empty case.
std::string read_standard_input() {
  std::clearerr(stdin);
  std::string text;
  try {
    text = read_input_text(std::cin, "<stdin>", kConfigFile);
  } catch (const std::invalid_argument& error) {
    throw ConfigError({error.what()});
  }
  if (std::ferror(stdin) || std::cin.bad()) {
    const int read_error = errno;
    throw ConfigError({"<stdin>: the configuration on standard input ('-') cannot be read (" +
                       std::string(read_error != 0 ? std::strerror(read_error) : "read error") +
                       "): give a configuration file, or pipe one in"});
  }
  return text;
}

Config load_from_options(const ConfigOptions& options) {
  if (options.config_path.empty()) return opshock::load_config(std::nullopt, options.overrides);
  if (options.config_path == "-")
    return load_config_from_text(options.standard_input_text ? *options.standard_input_text
                                                             : read_standard_input(),
                                 "<stdin>", options.overrides);
  return opshock::load_config(std::filesystem::path(options.config_path), options.overrides);
}

}  // namespace

Config config_from_options(const ConfigOptions& options) {
  Config config = load_from_options(options);
  check_case_inputs(config);
  return config;
}

// What only the case's files and its built surface can tell, as bad input.
void check_case_inputs(const Config& config) {
  check_referenced_files(config);
  // The surface as the models build it: what only the built geometry can tell (a wall wider
  // than its corners allow) is bad input too.
  try {
    const SliderGeometry slider(slider_geometry_params(config));
  } catch (const std::invalid_argument& error) {
    throw ConfigError({std::string("the slider's surface: ") + error.what()});
  }
}

void keep_standard_input(ConfigOptions& options) {
  if (options.config_path == "-" && !options.standard_input_text)
    options.standard_input_text = read_standard_input();
}

Config point_config_from_options(const ConfigOptions& options,
                                 const std::vector<std::string>& point_overrides) {
  if (options.config_path == "-" && !options.standard_input_text)
    throw std::logic_error("point_config_from_options: standard input's case was not kept");
  ConfigOptions point = options;
  point.overrides.insert(point.overrides.end(), point_overrides.begin(), point_overrides.end());
  return config_from_options(point);
}

std::vector<ResultsFolder::Input> case_inputs(const ConfigOptions& options, const Config& config) {
  std::vector<ResultsFolder::Input> inputs;
  if (!options.config_path.empty() && options.config_path != "-")
    inputs.push_back({"the configuration file", options.config_path});
  if (!config.slider.rail_file.empty())
    inputs.push_back({"slider.rail_file", config.slider.rail_file});
  if (config.shock.shape == ShockShape::kTabulated && !config.shock.table_file.empty())
    inputs.push_back({"shock.table_file", config.shock.table_file});
  if (!config.suspension.modal_file.empty())
    inputs.push_back({"suspension.modal_file", config.suspension.modal_file});
  return inputs;
}

double check_grid_memory(const Config& config) {
  double limit = 0.0;
  try {
    limit = memory_limit().bytes;
  } catch (const std::invalid_argument& e) {
    throw ConfigError({e.what()});
  }
  const double predicted = predicted_grid_lu_bytes(config.grid.nx, config.grid.ny);
  if (predicted > limit)
    throw_grid_too_large(config, MemoryLimitExceeded(
                                     predicted, config.grid.nx * config.grid.ny,
                                     "predicted from the symbolic analysis of the grid's pattern"));
  return predicted;
}

void throw_grid_too_large(const Config& config, const MemoryLimitExceeded& refusal) {
  // The grid proposed: both cell counts scaled by one factor s, found by bisection, so that the
  // estimate scaled as n log n is at most kTargetFraction of the limit.
  constexpr double kTargetFraction = 0.8;
  constexpr int kMinCells = 8;  // grid.nx and grid.ny's smallest allowed value
  const double n = static_cast<double>(config.grid.nx) * config.grid.ny;
  const double target = kTargetFraction * refusal.limit_bytes();
  const auto estimate = [&](double s) {
    return refusal.estimate_bytes() * s * s * std::log(std::max(2.0, s * s * n)) / std::log(n);
  };
  double lo = 0.0, hi = 1.0;
  while (hi - lo > 1e-6) {
    const double mid = 0.5 * (lo + hi);
    (estimate(mid) <= target ? lo : hi) = mid;
  }
  const std::string grid = "grid.nx = " + std::to_string(config.grid.nx) + ", grid.ny = " +
                           std::to_string(config.grid.ny) + ": " + refusal.what();
  const int nx = static_cast<int>(lo * config.grid.nx), ny = static_cast<int>(lo * config.grid.ny);
  if (nx < kMinCells || ny < kMinCells)
    throw ConfigError({grid + "; no grid of this shape with at least " +
                       std::to_string(kMinCells) + " cells a side fits"});
  throw ConfigError({grid + "; a grid that fits: --set grid.nx=" + std::to_string(nx) +
                     " --set grid.ny=" + std::to_string(ny)});
}

std::string describe_config_source(const ConfigOptions& options) {
  std::string text = options.config_path.empty() ? "the embedded default case"
                     : options.config_path == "-" ? "standard input"
                                                  : options.config_path;
  if (!options.overrides.empty()) {
    text += " + " + std::to_string(options.overrides.size()) + " --set override" +
            (options.overrides.size() == 1 ? "" : "s");
  }
  return text;
}

std::unique_ptr<ResultsFolder> open_results_folder(
    const RunOptions& options, const Config& config, const std::string& command,
    const std::vector<ResultsFolder::Input>& more_inputs) {
  std::vector<ResultsFolder::Input> inputs = case_inputs(options.config, config);
  inputs.insert(inputs.end(), more_inputs.begin(), more_inputs.end());
  ResultsFolder::check_inputs_outside(std::filesystem::path(options.out_dir), inputs);
  auto folder = std::make_unique<ResultsFolder>(std::filesystem::path(options.out_dir), command);
  try {
    write_config_toml(folder->work() / "config.toml", config);
  } catch (const std::runtime_error& e) {  // an --out that cannot be written is bad input
    throw ConfigError({"--out " + options.out_dir + ": " + e.what()});
  }
  return folder;
}

void prepare_standard_streams() {
  for (int fd = STDIN_FILENO; fd <= STDERR_FILENO; ++fd) {
    if (::fcntl(fd, F_GETFD) >= 0 || errno != EBADF) continue;
    const int opened = ::open("/dev/null", fd == STDIN_FILENO ? O_WRONLY : O_RDONLY);
    if (opened >= 0 && opened != fd) {
      ::dup2(opened, fd);
      ::close(opened);
    }
  }
  std::signal(SIGPIPE, SIG_IGN);
}

void publish_after_report(ResultsFolder& folder) {
  std::cout.flush();
  if (std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout) {
    const int write_error = errno;
    throw std::runtime_error(
        "cannot write standard output (" +
        std::string(write_error != 0 ? std::strerror(write_error) : "write error") +
        ")");
  }
  folder.publish();
}

}  // namespace opshock::cli
