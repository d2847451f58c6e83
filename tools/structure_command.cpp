// opshock structure [CONFIG] [--shock-g G] [--duration-s T] [--out DIR]: the shock response of
// the structures alone, without the air bearing (the reference study's figures 5-7 and 9): a
// point at the disk's outer diameter spinning and at rest, the disk plane under the slider,
// and the slider centre's z, pitch and roll on the suspension, all relative to the casing
// (DESIGN.md 1), from the modal bases and the exact modal recurrence; CSV time histories,
// their FFTW amplitude spectra and PNG plots.

#include "core/amplitude_spectrum.hpp"
#include "core/output.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/modal_response.hpp"
#include "solvers/analysis/structure_builders.hpp"
#include "tools/cli_options.hpp"
#include "tools/command.hpp"
#include "tools/plot.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

namespace opshock::cli {

namespace {

struct StructureOptions {
  RunOptions run;
  double shock_g = 200.0;       // the study's figures use 200 G
  double duration_s = 20e-3;    // long enough to resolve the 300 Hz suspension mode
  double output_step_s = 2e-6;  // resolves the disk's and suspension's modes to 25 kHz
};

// Physical histories (rows: times; columns: the structure's points) of a modal structure.
Eigen::MatrixXd respond(const ModalStructure& s, const ShockPulse& pulse,
                        const ModalResponseOptions& o, Eigen::VectorXd* time_s,
                        Eigen::VectorXd* shock) {
  std::vector<ModalOscillator> oscillators;
  for (int k = 0; k < s.modes(); ++k) {
    const ModalStructureMode& m = s.mode(k);
    oscillators.push_back({m.omega_rad_per_s, m.damping_ratio, m.participation, 0.0, 0.0});
  }
  const ModalResponse r = modal_shock_response(oscillators, pulse, o);
  if (time_s) *time_s = r.time_s;
  if (shock) *shock = r.shock_acceleration_m_per_s2;
  return r.displacement * s.point_values().transpose();
}

void write_spectra(const std::filesystem::path& path, const Eigen::MatrixXd& histories,
                   const std::vector<std::string>& names, double dt) {
  std::vector<AmplitudeSpectrum> spectra;
  for (Eigen::Index c = 0; c < histories.cols(); ++c)
    spectra.push_back(amplitude_spectrum(Eigen::VectorXd(histories.col(c)), dt,
                                         {SpectrumWindow::kHann, SpectrumPadding::kPowerOfTwo}));
  std::vector<std::string> columns{"frequency_Hz"};
  for (const auto& n : names) columns.push_back(n + "_amplitude");
  CsvWriter csv(path, columns);
  for (std::size_t k = 0; k < spectra[0].frequency_Hz.size(); ++k) {
    std::vector<double> row{spectra[0].frequency_Hz[k]};
    for (const auto& s : spectra) row.push_back(s.amplitude[k]);
    csv.write_row(row);
  }
  csv.close();
}

// Spectrum plots end above the modes that matter: the suspension's flexure modes (< 6 kHz) and
// the disk's first axisymmetric modes (3.1 and 19.7 kHz by default).
constexpr double kSliderSpectrumMax_Hz = 10e3;
constexpr double kDiskSpectrumMax_Hz = 30e3;

void plot_all(const std::filesystem::path& dir, bool quiet) {
  using plot::Curve;
  using plot::LinePlot;
  const std::vector<LinePlot> plots{
      {dir / "disk_od.csv", dir / "disk_od.png", "Disk outer diameter (axisymmetric modes)",
       "time (ms)", "displacement (um)",
       {{"time_s", "od_spinning_m", "spinning", 1e3, 1e6}, {"time_s", "od_rest_m", "at rest", 1e3, 1e6}}},
      {dir / "disk_plane.csv", dir / "disk_plane.png", "Disk plane under the slider", "time (ms)",
       "z (um), pitch and roll (mrad)",
       {{"time_s", "z_m", "z (um)", 1e3, 1e6},
        {"time_s", "pitch_rad", "pitch (mrad)", 1e3, 1e3},
        {"time_s", "roll_rad", "roll (mrad)", 1e3, 1e3}}},
      {dir / "slider.csv", dir / "slider_z.png", "Slider centre on the suspension: z", "time (ms)",
       "z (um)", {{"time_s", "z_m", "z", 1e3, 1e6}}},
      {dir / "slider.csv", dir / "slider_attitude.png", "Slider centre on the suspension: pitch and roll",
       "time (ms)", "angle (mrad)",
       {{"time_s", "pitch_rad", "pitch", 1e3, 1e3}, {"time_s", "roll_rad", "roll", 1e3, 1e3}}},
      {dir / "slider_spectrum.csv", dir / "slider_spectrum.png", "Slider response spectrum",
       "frequency (Hz)", "amplitude (um, mrad)",
       {{"frequency_Hz", "z_m_amplitude", "z (um)", 1.0, 1e6},
        {"frequency_Hz", "pitch_rad_amplitude", "pitch (mrad)", 1.0, 1e3},
        {"frequency_Hz", "roll_rad_amplitude", "roll (mrad)", 1.0, 1e3}},
       kSliderSpectrumMax_Hz, true},
      {dir / "disk_spectrum.csv", dir / "disk_spectrum.png", "Disk outer-diameter spectrum",
       "frequency (Hz)", "amplitude (um)",
       {{"frequency_Hz", "od_spinning_m_amplitude", "spinning", 1.0, 1e6},
        {"frequency_Hz", "od_rest_m_amplitude", "at rest", 1.0, 1e6}},
       kDiskSpectrumMax_Hz, true},
  };
  plot::render_all(plots, "structure", quiet);
}

int run_structure(const StructureOptions& o) {
  Config config = config_from_options(o.run.config);
  config.shock.amplitude_G = o.shock_g;
  validate_config(config);
  if (!(o.duration_s > 0.0) || !(o.output_step_s > 0.0) || o.output_step_s >= o.duration_s)
    throw std::invalid_argument("--duration-s and --step-s must be > 0 with step < duration");
  const std::unique_ptr<ResultsFolder> folder = open_results_folder(o.run, config, "structure");
  const std::filesystem::path& dir = folder->work();
  const ShockPulse pulse = shock_pulse(config);
  ModalResponseOptions ro;
  ro.output_step_s = o.output_step_s;
  ro.duration_s = o.duration_s;

  const double cutoff_Hz = 0.25 / o.output_step_s;  // half the Nyquist frequency
  Eigen::VectorXd t, a;
  // Columns: od_z, plane_z, plane_pitch, plane_roll (disk); slider_z, _pitch, _roll (suspension).
  DiskStructureParams disk = disk_structure_params(config);
  disk.cutoff_Hz = cutoff_Hz;
  const Eigen::MatrixXd spinning = respond(disk_modal_structure(disk), pulse, ro, &t, &a);
  disk.rpm = 0.0;
  const Eigen::MatrixXd rest = respond(disk_modal_structure(disk), pulse, ro, nullptr, nullptr);
  const Eigen::MatrixXd slider =
      respond(suspension_modal_structure(suspension_model_params(config)), pulse, ro, nullptr,
              nullptr)
          .leftCols(3);

  {
    CsvWriter od(dir / "disk_od.csv", {"time_s", "shock_acceleration_G", "od_spinning_m", "od_rest_m"});
    CsvWriter plane(dir / "disk_plane.csv", {"time_s", "z_m", "pitch_rad", "roll_rad"});
    CsvWriter sl(dir / "slider.csv", {"time_s", "z_m", "pitch_rad", "roll_rad"});
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      od.write_row({t[k], a[k] / kStandardGravity_m_per_s2, spinning(k, 0), rest(k, 0)});
      plane.write_row({t[k], spinning(k, 1), spinning(k, 2), spinning(k, 3)});
      sl.write_row({t[k], slider(k, 0), slider(k, 1), slider(k, 2)});
    }
    od.close();
    plane.close();
    sl.close();
  }
  Eigen::MatrixXd od(t.size(), 2);
  od << spinning.col(0), rest.col(0);
  write_spectra(dir / "disk_spectrum.csv", od, {"od_spinning_m", "od_rest_m"}, o.output_step_s);
  write_spectra(dir / "slider_spectrum.csv", slider, {"z_m", "pitch_rad", "roll_rad"}, o.output_step_s);
  auto peak = [](const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); };
  const double od_s = peak(spinning.col(0)), od_r = peak(rest.col(0));
  nlohmann::json j{{"shock", pulse.describe()},
                   {"od_peak_spinning_m", od_s},
                   {"od_peak_rest_m", od_r},
                   {"od_peak_difference_percent", 100.0 * (od_s - od_r) / od_r},
                   {"disk_plane_peak_z_m", peak(spinning.col(1))},
                   {"disk_plane_peak_pitch_rad", peak(spinning.col(2))},
                   {"disk_plane_peak_roll_rad", peak(spinning.col(3))},
                   {"slider_peak_z_m", peak(slider.col(0))},
                   {"slider_peak_pitch_rad", peak(slider.col(1))},
                   {"slider_peak_roll_rad", peak(slider.col(2))}};
  write_json(dir / "structure.json", j);
  plot_all(dir, o.run.quiet);  // a view of the results written above
  std::printf("opshock structure: %s, %.1f ms\n", pulse.describe().c_str(), o.duration_s * 1e3);
  std::printf("  disk outer diameter peak  %.4f um spinning, %.4f um at rest (%+.2f %%)\n",
              od_s * 1e6, od_r * 1e6, 100.0 * (od_s - od_r) / od_r);
  std::printf("  disk plane peak           z %.4f um, pitch %.3f urad, roll %.3f urad\n",
              peak(spinning.col(1)) * 1e6, peak(spinning.col(2)) * 1e6, peak(spinning.col(3)) * 1e6);
  std::printf("  slider centre peak        z %.4f um, pitch %.3f urad, roll %.3f urad\n",
              peak(slider.col(0)) * 1e6, peak(slider.col(1)) * 1e6, peak(slider.col(2)) * 1e6);
  publish_after_report(*folder);
  return kExitSuccess;
}

}  // namespace

Command add_structure_command(CLI::App& parent) {
  CLI::App* command = parent.add_subcommand(
      "structure", "shock response of the disk and the suspension alone (no air bearing): "
                   "CSV histories, amplitude spectra, PNG plots");
  auto options = std::make_shared<StructureOptions>();
  add_run_options(*command, options->run);
  command->add_option("--shock-g", options->shock_g, "shock amplitude (G), sets shock.amplitude_G")
      ->capture_default_str();
  command->add_option("--duration-s", options->duration_s, "simulated time (s)")
      ->capture_default_str();
  command->add_option("--step-s", options->output_step_s, "output time step (s)")
      ->capture_default_str();
  return {command, [options] { return run_structure(*options); }};
}

}  // namespace opshock::cli
