#pragma once
// The subcommands of `opshock`. Each lives in its own file as one function that adds its
// CLI11 subcommand (with its options) to the application and returns what to run when the
// user picks it; opshock_main.cpp registers them all in one list.

#include <CLI/CLI.hpp>

#include <functional>

namespace opshock::cli {

// Exit statuses of every subcommand.
enum ExitStatus : int {
  kExitSuccess = 0,
  kExitFailure = 1,   // a runtime failure (I/O, a solve that failed)
  kExitBadInput = 2,  // a bad configuration or bad command-line usage
};

struct Command {
  CLI::App* app;             // the subcommand, to test whether it was chosen
  std::function<int()> run;  // returns an ExitStatus; may throw (see opshock_main.cpp)
};

Command add_print_default_command(CLI::App& parent);
Command add_check_config_command(CLI::App& parent);
Command add_import_rail_command(CLI::App& parent);
Command add_fly_command(CLI::App& parent);
Command add_modes_command(CLI::App& parent);
Command add_structure_command(CLI::App& parent);
Command add_fit_command(CLI::App& parent);
Command add_run_command(CLI::App& parent);
Command add_sweep_command(CLI::App& parent);
Command add_study_command(CLI::App& parent);

}  // namespace opshock::cli
