#include "tools/cli_options.hpp"

#include "core/config_error.hpp"
#include "core/input_file.hpp"
#include "core/output.hpp"
#include "solvers/analysis/case_setup.hpp"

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

Config load_from_options(const ConfigOptions& options) {
  if (options.config_path.empty()) return opshock::load_config(std::nullopt, options.overrides);
  if (options.config_path == "-") {
    std::string text;
    try {
      text = read_input_text(std::cin, "<stdin>", kConfigFile);
    } catch (const std::invalid_argument& error) {
      throw ConfigError({error.what()});
    }
    return load_config_from_text(text, "<stdin>", options.overrides);
  }
  return opshock::load_config(std::filesystem::path(options.config_path), options.overrides);
}

}  // namespace

Config config_from_options(const ConfigOptions& options) {
  Config config = load_from_options(options);
  check_referenced_files(config);
  return config;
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

std::filesystem::path prepare_output_directory(const RunOptions& options, const Config& config) {
  const std::filesystem::path directory(options.out_dir);
  try {
    ensure_output_directory(directory);
    write_config_toml(directory / "config.toml", config);
  } catch (const std::runtime_error& e) {  // an --out that cannot be written is bad input
    throw ConfigError({"--out " + directory.string() + ": " + e.what()});
  }
  return directory;
}

}  // namespace opshock::cli
