#pragma once
// The options every computing subcommand shares: an optional TOML config path (or "-" for
// standard input), repeated --set section.key=value, --out DIR and --quiet; and turning them
// into a validated Config and a prepared output folder.

#include "core/config.hpp"
#include "tools/results_folder.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace opshock::cli {

struct ConfigOptions {
  std::string config_path;         // "" = the embedded default case, "-" = standard input
  std::vector<std::string> overrides;  // "section.key=value", applied in order
};

struct RunOptions {
  ConfigOptions config;
  std::string out_dir = "opshock-out";
  bool quiet = false;  // no progress output on stderr
};

void add_config_options(CLI::App& command, ConfigOptions& options);
void add_run_options(CLI::App& command, RunOptions& options);

// The validated configuration of the options, its referenced files (shock table, imported
// modes) read and checked too (check_referenced_files). Throws ConfigError.
Config config_from_options(const ConfigOptions& options);

// Where the configuration came from, for a report line: "case.toml + 2 --set overrides".
std::string describe_config_source(const ConfigOptions& options);

// Opens the results folder of --out (ResultsFolder: locked, written in a work folder beside
// it and moved into place by publish()) and saves the effective configuration in the work
// folder as config.toml, so the run can be reproduced. `command` names the writer.
std::unique_ptr<ResultsFolder> open_results_folder(const RunOptions& options,
                                                   const Config& config,
                                                   const std::string& command);

}  // namespace opshock::cli
