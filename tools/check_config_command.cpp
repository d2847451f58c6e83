// opshock check-config [CONFIG] [--set ...]: validates a configuration and prints the
// effective one (defaults, file and overrides merged) as TOML.

#include "core/config.hpp"
#include "tools/cli_options.hpp"
#include "tools/command.hpp"

#include <iostream>
#include <memory>

namespace opshock::cli {

Command add_check_config_command(CLI::App& parent) {
  CLI::App* command = parent.add_subcommand(
      "check-config",
      "validate a configuration and print the effective one (exit status 2 with the problems "
      "if it is invalid)");
  auto options = std::make_shared<ConfigOptions>();
  add_config_options(*command, *options);
  return {command, [options] {
            const Config config = config_from_options(*options);
            check_grid_memory(config);
            std::cout << "# check-config: valid configuration from "
                      << describe_config_source(*options) << "\n"
                      << config_to_toml(config);
            return kExitSuccess;
          }};
}

}  // namespace opshock::cli
