#pragma once
// The `opshock` command line without its process: every subcommand added to one CLI11
// application, an argument list parsed into one of them. opshock_main.cpp reports its errors and
// exits with its status; the Python module (tools/python/) runs the same subcommands in-process.

#include "tools/command.hpp"

#include <string>
#include <vector>

namespace opshock::cli {

// Adds every subcommand to `app`, in the order `opshock --help` lists them, and requires one.
std::vector<Command> add_commands(CLI::App& app);

// The subcommand `app` parsed into (add_commands, then CLI::App::parse); nullptr when none.
const Command* parsed_command(const std::vector<Command>& commands);

}  // namespace opshock::cli
