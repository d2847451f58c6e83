#pragma once
// The options every computing subcommand shares: an optional TOML config path (or "-" for
// standard input), repeated --set section.key=value, --out DIR and --quiet; and turning them
// into a validated Config and a prepared output folder.

#include "core/config.hpp"
#include "solvers/memory_limit.hpp"
#include "tools/results_folder.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace opshock::cli {

struct ConfigOptions {
  std::string config_path;         // "" = the embedded default case, "-" = standard input
  std::vector<std::string> overrides;  // "section.key=value", applied in order
  // "-": standard input's text once read (keep_standard_input), so that a study's points
  // re-read the same case; not set: read standard input when the case is loaded.
  std::optional<std::string> standard_input_text;
};

struct RunOptions {
  ConfigOptions config;
  std::string out_dir = "opshock-out";
  bool quiet = false;  // no progress output on stderr
};

void add_config_options(CLI::App& command, ConfigOptions& options);
void add_run_options(CLI::App& command, RunOptions& options);

// The validated configuration of the options, its referenced files (shock table, imported
// modes) read and checked too (check_referenced_files), and its slider surface built once
// (walls that fold over are found there). Throws ConfigError.
Config config_from_options(const ConfigOptions& options);
// What config_from_options checks beyond load_config: the referenced files and the surface.
void check_case_inputs(const Config& config);

// With config_path "-": reads standard input now (bad input when it cannot be read) and keeps
// its text in the options, so that every later load reads the same case.
void keep_standard_input(ConfigOptions& options);

// The same for a point of a study or sweep: the case of `options` with `point_overrides` after
// its own --set, through the same checks as check-config (config_from_options), so a point is
// refused exactly where check-config with those --set refuses. With config_path "-" the text
// must have been kept (keep_standard_input; std::logic_error otherwise).
Config point_config_from_options(const ConfigOptions& options,
                                 const std::vector<std::string>& point_overrides);

// The files the case reads (the configuration file, slider.rail_file, shock.table_file,
// suspension.modal_file), each with its key, for ResultsFolder::check_inputs_outside.
std::vector<ResultsFolder::Input> case_inputs(const ConfigOptions& options, const Config& config);

// Refuses (ConfigError, as throw_grid_too_large) a grid whose factorization is predicted to
// need more memory than opshock may use (predicted_grid_lu_bytes, memory_limit()), before
// anything of its size is built; returns the prediction (bytes). A malformed
// OPSHOCK_MEMORY_LIMIT_MB is a ConfigError too.
double check_grid_memory(const Config& config);

// A factorization refused for memory (MemoryLimitExceeded, from the symbolic analysis) as bad
// input: a ConfigError naming the grid, the estimate and a grid that fits (both cell counts
// scaled alike, the factors' entries taken to grow as n log n, to 80 % of the limit).
[[noreturn]] void throw_grid_too_large(const Config& config, const MemoryLimitExceeded& refusal);

// compute(), with a factorization refused for memory as bad input (throw_grid_too_large), the
// results folder's work discarded (nothing was computed).
template <class Compute>
auto refusing_grids_too_large(const Config& config, ResultsFolder& folder, Compute&& compute) {
  try {
    return compute();
  } catch (const MemoryLimitExceeded& refusal) {
    folder.discard();
    throw_grid_too_large(config, refusal);
  }
}

// Where the configuration came from, for a report line: "case.toml + 2 --set overrides".
std::string describe_config_source(const ConfigOptions& options);

// Opens the results folder of --out (ResultsFolder: locked, written in a work folder beside
// it and moved into place by publish()) and saves the effective configuration in the work
// folder as config.toml, so the run can be reproduced. `command` names the writer. An --out
// that holds one of the case's input files (case_inputs) or of `more_inputs` is refused first.
std::unique_ptr<ResultsFolder> open_results_folder(
    const RunOptions& options, const Config& config, const std::string& command,
    const std::vector<ResultsFolder::Input>& more_inputs = {});

// Before anything else in main: a standard stream the caller closed (0, 1 or 2) is opened on
// /dev/null the wrong way round (standard input for writing, the outputs for reading), so the
// next file opened (a lock, a history) cannot take its number and receive what is meant for the
// stream, and its reads or writes fail as on a closed stream. SIGPIPE is ignored outside the
// stop signals' watch (tools/stop_signals.hpp), so a write to a closed pipe fails with EPIPE,
// which the writer reports.
void prepare_standard_streams();

// Publishes the folder once standard output has taken the command's report (call it after the
// last print): a report that cannot be written is a failure (std::runtime_error naming the
// reason), so the results go to DIR.failed and earlier results in DIR stay.
void publish_after_report(ResultsFolder& folder);

}  // namespace opshock::cli
