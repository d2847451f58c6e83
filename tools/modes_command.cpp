// opshock modes [CONFIG] [--set ...] [--out DIR]: the structures' modes. The disk's (m, n)
// frequencies at rest and spinning (and, for n > 0, the forward and backward travelling waves
// seen from the slider) and the suspension's modes with their damping and character; writes
// DIR/modes.json and prints both tables, and DIR/suspension_modes.csv: the suspension's modes
// seen from the slider in the format suspension.modal_file reads (models/modal_import.hpp),
// so a case run with that file has the same modes as this one.

#include "core/output.hpp"
#include "models/modal_import.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/disk_modes.hpp"
#include "solvers/analysis/suspension_modes.hpp"
#include "tools/cli_options.hpp"
#include "tools/command.hpp"

#include <cstdio>
#include <memory>

namespace opshock::cli {

namespace {

// Modes per nodal-diameter count listed (m = 0, 1, 2).
constexpr int kDiskModesPerN = 3;

int run_modes(const RunOptions& o) {
  const Config config = config_from_options(o.config);
  const std::unique_ptr<ResultsFolder> folder = open_results_folder(o, config, "modes");
  const std::filesystem::path& dir = folder->work();

  const AnnularPlate plate(annular_plate_params(config));
  const std::vector<DiskMode> disk = compute_disk_modes(
      plate, config.operating.rpm, config.disk.max_nodal_diameters, kDiskModesPerN);

  nlohmann::json j;
  j["rpm"] = config.operating.rpm;
  nlohmann::json dj = nlohmann::json::array();
  std::printf("disk modes (%.0f rpm; forward/backward: travelling waves seen from the slider)\n",
              config.operating.rpm);
  std::printf("   n   m   at rest (Hz)   spinning (Hz)   forward (Hz)  backward (Hz)  participation (kg^0.5)\n");
  for (const DiskMode& d : disk) {
    nlohmann::json e{{"n", d.n},
                     {"m", d.m},
                     {"frequency_Hz", d.frequency_Hz},
                     {"frequency_spinning_Hz", d.frequency_spinning_Hz},
                     {"participation_kg_sqrt", d.participation}};
    if (d.n > 0) {
      e["forward_Hz"] = d.forward_Hz;
      e["backward_Hz"] = d.backward_Hz;
      std::printf("%4d%4d %14.2f %15.2f %14.2f %14.2f %14s\n", d.n, d.m, d.frequency_Hz,
                  d.frequency_spinning_Hz, d.forward_Hz, d.backward_Hz, "-");
    } else {
      std::printf("%4d%4d %14.2f %15.2f %14s %14s %14.4e\n", d.n, d.m, d.frequency_Hz,
                  d.frequency_spinning_Hz, "-", "-", d.participation);
    }
    dj.push_back(e);
  }
  j["disk"] = dj;

  nlohmann::json sj = nlohmann::json::array();
  if (config.suspension.modal_file.empty()) {
    const Suspension suspension(suspension_params(config));
    const SuspensionModes modes =
        compute_suspension_modes(suspension, suspension_mode_options(config));
    j["suspension_source"] = "built-in parametric model";
    std::printf("\nsuspension modes (built-in model, below %.0f Hz)\n   #   frequency (Hz)  damping   character\n",
                config.suspension.mode_cutoff_Hz);
    for (std::size_t k = 0; k < modes.modes.size(); ++k) {
      const SuspensionMode& m = modes.modes[k];
      sj.push_back({{"frequency_Hz", m.frequency_Hz},
                    {"damping_ratio", m.damping_ratio},
                    {"character", m.character},
                    {"participation_z_kg_sqrt", modes.participation_z[static_cast<Eigen::Index>(k)]}});
      std::printf("%4zu %16.2f %8.3f   %s\n", k + 1, m.frequency_Hz, m.damping_ratio,
                  m.character.c_str());
    }
  } else {
    const SuspensionModalData data = suspension_modal_data(suspension_model_params(config));
    j["suspension_source"] = data.source;
    std::printf("\nsuspension modes (imported from %s)\n   #   frequency (Hz)  damping\n",
                data.source.c_str());
    for (std::size_t k = 0; k < data.modes.size(); ++k) {
      const SuspensionModeData& m = data.modes[k];
      sj.push_back({{"frequency_Hz", m.frequency_Hz},
                    {"damping_ratio", m.damping_ratio},
                    {"character", "imported"},
                    {"participation_z_kg_sqrt", m.participation_z}});
      std::printf("%4zu %16.2f %8.3f\n", k + 1, m.frequency_Hz, m.damping_ratio);
    }
  }
  j["suspension"] = sj;
  write_json(dir / "modes.json", j);
  // The modes as the shock run takes them (the kept ones, with the limiters' load-beam values).
  write_text_file_atomically(
      dir / "suspension_modes.csv",
      suspension_modal_csv(suspension_modal_data(suspension_model_params(config))));
  publish_after_report(*folder);
  return kExitSuccess;
}

}  // namespace

Command add_modes_command(CLI::App& parent) {
  CLI::App* command = parent.add_subcommand(
      "modes", "the disk's and the suspension's modes; writes modes.json, suspension_modes.csv (the "
             "format suspension.modal_file reads) and prints tables");
  auto options = std::make_shared<RunOptions>();
  add_run_options(*command, *options);
  return {command, [options] { return run_modes(*options); }};
}

}  // namespace opshock::cli
