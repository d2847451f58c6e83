#include "tools/command_line.hpp"

namespace opshock::cli {

namespace {

// Every subcommand, in the order `opshock --help` lists them.
constexpr Command (*kCommands[])(CLI::App&) = {
    add_print_default_command,
    add_check_config_command,
    add_import_rail_command,
    add_fly_command,
    add_modes_command,
    add_structure_command,
    add_fit_command,
    add_run_command,
    add_sweep_command,
    add_study_command,
};

}  // namespace

std::vector<Command> add_commands(CLI::App& app) {
  app.require_subcommand(1);
  std::vector<Command> commands;
  for (const auto add_command : kCommands) commands.push_back(add_command(app));
  return commands;
}

const Command* parsed_command(const std::vector<Command>& commands) {
  for (const Command& command : commands)
    if (command.app->parsed()) return &command;
  return nullptr;
}

}  // namespace opshock::cli
