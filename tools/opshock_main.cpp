// The `opshock` command: subcommands registered in one list below, each defined in its own
// file. It turns flags and files into options, calls the library and reports; exit status 0
// on success, 1 on a runtime failure, 2 on a bad configuration or bad usage.

#include "core/config_error.hpp"
#include "solvers/heap_reuse.hpp"
#include "tools/cli_options.hpp"
#include "tools/command.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <vector>

#ifndef OPSHOCK_VERSION
#define OPSHOCK_VERSION "unknown"
#endif

namespace {

using opshock::cli::Command;

// Every subcommand, in the order `opshock --help` lists them.
constexpr Command (*kCommands[])(CLI::App&) = {
    opshock::cli::add_print_default_command,
    opshock::cli::add_check_config_command,
    opshock::cli::add_import_rail_command,
    opshock::cli::add_fly_command,
    opshock::cli::add_modes_command,
    opshock::cli::add_structure_command,
    opshock::cli::add_fit_command,
    opshock::cli::add_run_command,
    opshock::cli::add_sweep_command,
    opshock::cli::add_study_command,
};

// Standard output's last writes, checked: a full disk or a closed pipe is a failure, not a
// silently truncated result.
int check_standard_output(const Command& command, int status) {
  std::cout.flush();
  if (std::fflush(stdout) == 0 && std::cout) return status;
  std::cerr << "opshock " << command.app->get_name()
            << ": error: cannot write standard output (" << std::strerror(errno) << ")\n";
  return opshock::cli::kExitFailure;
}

int run_reporting_errors(const Command& command) {
  try {
    return check_standard_output(command, command.run());
  } catch (const opshock::ConfigError& error) {
    std::cerr << "opshock " << command.app->get_name() << ": configuration error: "
              << error.what() << "\n";
    return opshock::cli::kExitBadInput;
  } catch (const std::exception& error) {
    std::cerr << "opshock " << command.app->get_name() << ": error: " << error.what() << "\n";
    return opshock::cli::kExitFailure;
  }
}

}  // namespace

int main(int argc, char** argv) {
  opshock::cli::prepare_standard_streams();
  // Freed factorizations stay in the heap for the next one (solvers/heap_reuse.hpp); a C
  // library that refuses costs time, not results.
  (void)opshock::keep_freed_heap_memory();
  CLI::App app{"opshock: operational-shock simulation of a hard-disk drive (air bearing, "
               "slider, suspension and disk in one Newton system per time step)"};
  app.set_version_flag("--version", "opshock " OPSHOCK_VERSION);
  app.require_subcommand(1);
  std::vector<Command> commands;
  for (const auto add_command : kCommands) commands.push_back(add_command(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int status = app.exit(error);  // prints help, the version, or the usage error
    return status == 0 ? opshock::cli::kExitSuccess : opshock::cli::kExitBadInput;
  }
  for (const Command& command : commands) {
    if (command.app->parsed()) return run_reporting_errors(command);
  }
  return opshock::cli::kExitBadInput;  // unreachable: require_subcommand(1)
}
