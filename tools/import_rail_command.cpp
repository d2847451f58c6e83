// opshock import-rail FILE: a CML Air rail.dat design (core/rail_file.hpp) printed as the
// [slider] section of an opshock configuration, to edit and keep in opshock's own form.

#include "core/config.hpp"
#include "core/config_error.hpp"
#include "core/rail_file.hpp"
#include "tools/command.hpp"

#include <iostream>
#include <memory>
#include <string>

namespace opshock::cli {

Command add_import_rail_command(CLI::App& parent) {
  CLI::App* command = parent.add_subcommand(
      "import-rail",
      "print a CML Air rail.dat slider design as the [slider] section of a configuration "
      "(size, layers, ramps, walls, taper, crown, camber, twist, points of interest); the "
      "density and edge blend are the defaults, the nominal point the trailing-edge centre");
  auto file = std::make_shared<std::string>();
  command->add_option("file", *file, "the rail.dat file")->required();
  return {command, [file] {
            Config config = default_config();
            try {
              apply_rail_design(read_rail_file(*file), config.slider, true);
            } catch (const RailFileError& error) {
              throw ConfigError({error.what()});
            }
            validate_config(config);  // what the design makes of the rest (a slider on the disk)
            std::cout << "# The slider of " << *file
                      << " (CML Air rail.dat), imported by opshock import-rail.\n"
                      << config_section_to_toml(config, "slider");
            return kExitSuccess;
          }};
}

}  // namespace opshock::cli
