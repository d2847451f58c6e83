// opshock fly [CONFIG] [--fixed FH_NM,PITCH_URAD,ROLL_URAD] [--set ...] [--out DIR]: the
// steady air bearing. Without --fixed, the flying attitude (pressure and attitude in one
// Newton system, from a generic start, with the head-disk contact's static loads in the balance);
// with it, the pressure field at that attitude (and the contact there, reported).
// Writes DIR/steady.json, DIR/pressure.csv, DIR/gap.csv and PNG maps, prints a table.

#include "core/output.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/steady_flying.hpp"
#include "tools/cli_options.hpp"
#include "tools/command.hpp"
#include "tools/fly_case.hpp"
#include "tools/plot.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

namespace opshock::cli {

namespace {

struct FlyOptions {
  RunOptions run;
  FlyAttitude attitude;
};

}  // namespace

nlohmann::json steady_json(const SteadySolution& s, const ReynoldsModel& r, bool flying) {
  nlohmann::json j;
  j["mode"] = flying ? "flying" : "fixed";
  j["converged"] = s.converged;
  j["clear_of_disk"] = s.min_gap.gap_m > 0.0;
  j["nominal_fly_height_nm"] = s.nominal_fly_height_m * 1e9;
  j["min_fly_height_nm"] = s.min_gap.gap_m * 1e9;
  j["min_fly_height_point_m"] = {s.min_gap.x_m, s.min_gap.y_m};
  // The slider's points of interest (slider.points_of_interest_m), in their order.
  nlohmann::json points = nlohmann::json::array();
  const auto& where = r.slider().params().points_of_interest_m;
  for (std::size_t k = 0; k < s.poi_gap_m.size(); ++k) {
    points.push_back({{"point_m", {where[k].x(), where[k].y()}}, {"gap_nm", s.poi_gap_m[k] * 1e9}});
  }
  j["points_of_interest"] = points;
  j["z_center_nm"] = s.attitude.z_m * 1e9;
  j["pitch_urad"] = s.attitude.pitch_rad * 1e6;
  j["roll_urad"] = s.attitude.roll_rad * 1e6;
  j["air_bearing_force_N"] = s.loads.force_N;
  j["positive_force_N"] = s.loads.positive_force_N;
  j["negative_force_N"] = s.loads.negative_force_N;
  j["pitch_moment_Nm"] = s.loads.pitch_moment_Nm;
  j["roll_moment_Nm"] = s.loads.roll_moment_Nm;
  j["shear_force_x_N"] = s.loads.shear_force_x_N;
  j["shear_force_y_N"] = s.loads.shear_force_y_N;
  j["shear_pitch_moment_Nm"] = s.loads.shear_pitch_moment_Nm;
  j["shear_roll_moment_Nm"] = s.loads.shear_roll_moment_Nm;
  j["moments_about"] = "the load point: slider centre, a slider thickness above the ABS";
  // The head-disk contact at the attitude (static): Greenwood-Williamson asperity contact below
  // the glide height, elastic-plastic contact where the slider's surface interpenetrates the
  // disk; moments about the slider centre.
  const HeadDiskContact::Loads& c = s.contact;
  j["in_contact"] = c.in_contact();
  j["contact_force_N"] = c.asperity_force_N;
  j["contact_pitch_moment_Nm"] = c.asperity[1];
  j["contact_roll_moment_Nm"] = c.asperity[2];
  j["impact_force_N"] = c.impact_force_N;
  j["impact_pitch_moment_Nm"] = c.impact[1];
  j["impact_roll_moment_Nm"] = c.impact[2];
  j["contact_patches"] = c.patches;
  j["max_asperity_pressure_Pa"] = c.max_asperity_pressure_Pa;
  j["max_contact_pressure_Pa"] = c.max_impact_pressure_Pa;
  j["contact_area_m2"] = c.contact_area_m2;
  j["max_penetration_nm"] = c.max_penetration_m * 1e9;
  nlohmann::json k = nlohmann::json::array();
  for (int row = 0; row < 3; ++row)
    k.push_back({s.stiffness(row, 0), s.stiffness(row, 1), s.stiffness(row, 2)});
  j["stiffness"] = k;
  j["stiffness_rows"] = {"force_N", "pitch_moment_Nm", "roll_moment_Nm"};
  j["stiffness_columns"] = {"nominal_fly_height_m", "pitch_rad", "roll_rad"};
  j["stiffness_definition"] =
      "K[i][j] = -d(load_i)/d(coordinate_j), each coordinate varied with the other two fixed";
  nlohmann::json kc = nlohmann::json::array();
  for (int row = 0; row < 3; ++row)
    kc.push_back({s.contact_stiffness(row, 0), s.contact_stiffness(row, 1),
                  s.contact_stiffness(row, 2)});
  j["contact_stiffness"] = kc;  // the same for the contact's loads (asperity + impact)
  j["grid"] = {{"nx", r.grid().nx()}, {"ny", r.grid().ny()}};
  j["newton_iterations"] = s.newton_iterations;
  j["factorizations"] = s.factorizations;
  j["continuation_stages"] = s.continuation_stages;
  j["message"] = s.message;
  return j;
}

void check_fly_attitude(const FlyAttitude& o) {
  if (!o.fixed.empty() && o.fixed.size() != 3)
    throw std::invalid_argument("--fixed takes FH_NM,PITCH_URAD,ROLL_URAD (three numbers)");
  if (o.start.size() != 3)
    throw std::invalid_argument("--start takes FH_NM,PITCH_URAD,ROLL_URAD (three numbers)");
}

SteadySolution solve_fly(const Config& config, const AirBearingCase& c,
                         const HeadDiskContact& contact, const FlyAttitude& o) {
  const SteadyOptions so = steady_options(config);
  if (o.fixed.empty()) {
    const Attitude start = attitude_from_nominal(c.reynolds, o.start[0] * 1e-9,
                                                 o.start[1] * 1e-6, o.start[2] * 1e-6);
    return solve_flying_attitude(c.reynolds, suspension_statics(config), start, so, &contact);
  }
  const Attitude a = attitude_from_nominal(c.reynolds, o.fixed[0] * 1e-9, o.fixed[1] * 1e-6,
                                           o.fixed[2] * 1e-6);
  return solve_fixed_attitude(c.reynolds, a, so, &contact);
}

namespace {

void write_fields(const std::filesystem::path& dir, const SteadySolution& s,
                  const ReynoldsModel& r) {
  const TensorGrid& g = r.grid();
  const double pa = r.air().ambient_pressure_Pa;
  const Eigen::VectorXd gaps = r.cell_gaps_m(s.attitude);
  const std::vector<double> depths = r.slider().cell_depths_m(g);
  CsvWriter pressure(dir / "pressure.csv", {"x_m", "y_m", "pressure_Pa", "gauge_pressure_Pa"});
  CsvWriter gap(dir / "gap.csv", {"x_m", "y_m", "recess_depth_m", "gap_nm"});
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) {
      const int c = g.index(i, j);
      const double p = s.pressure[c] * pa;
      pressure.write_row({g.x.centers[i], g.y.centers[j], p, p - pa});
      gap.write_row({g.x.centers[i], g.y.centers[j], depths[static_cast<std::size_t>(c)],
                     gaps[c] * 1e9});
    }
  pressure.close();
  gap.close();
}

void plot_fields(const std::filesystem::path& dir, const SteadySolution& s,
                 const ReynoldsModel& r, bool quiet) {
  const TensorGrid& g = r.grid();
  std::vector<double> x_mm, y_mm, p_ratio, depth_um;
  for (double x : g.x.faces) x_mm.push_back(x * 1e3);
  for (double y : g.y.faces) y_mm.push_back(y * 1e3);
  const std::vector<double> depths = r.slider().cell_depths_m(g);
  for (int c = 0; c < r.cells(); ++c) {
    p_ratio.push_back(s.pressure[c]);
    depth_um.push_back(depths[static_cast<std::size_t>(c)] * 1e6);
  }
  plot::MapPlot pressure = plot::cell_map(x_mm, y_mm, p_ratio);
  pressure.png = dir / "pressure.png";
  pressure.title = "Air-bearing pressure (nominal fly height " +
                   std::to_string(s.nominal_fly_height_m * 1e9).substr(0, 5) + " nm)";
  pressure.x_label = "x (mm), leading edge at 0";
  pressure.y_label = "y (mm)";
  pressure.value_label = "p / p_a";
  plot::MapPlot recess = plot::cell_map(x_mm, y_mm, depth_um);
  recess.png = dir / "recess.png";
  recess.title = "Air-bearing surface: recess depth";
  recess.x_label = pressure.x_label;
  recess.y_label = "y (mm)";
  recess.value_label = "depth (um)";
  plot::render_all({pressure, recess}, "fly", quiet);
}

void print_table(const SteadySolution& s, const ReynoldsModel& r, bool flying) {
  std::printf("opshock fly: %s attitude, grid %d x %d, %s after %d Newton iterations\n",
              flying ? "flying" : "fixed", r.grid().nx(), r.grid().ny(),
              s.converged ? "converged" : "NOT converged", s.newton_iterations);
  std::printf("  nominal fly height   %10.3f nm\n", s.nominal_fly_height_m * 1e9);
  std::printf("  minimum fly height   %10.3f nm at (%.4f, %.4f) mm\n", s.min_gap.gap_m * 1e9,
              s.min_gap.x_m * 1e3, s.min_gap.y_m * 1e3);
  std::printf("  pitch                %10.2f urad\n", s.attitude.pitch_rad * 1e6);
  std::printf("  roll                 %10.3f urad\n", s.attitude.roll_rad * 1e6);
  std::printf("  air-bearing force    %10.4f mN (positive %.4f, suction %.4f)\n",
              s.loads.force_N * 1e3, s.loads.positive_force_N * 1e3,
              s.loads.negative_force_N * 1e3);
  std::printf("  pitch moment         %10.4e N m (of it shear %.4e)\n", s.loads.pitch_moment_Nm,
              s.loads.shear_pitch_moment_Nm);
  std::printf("  roll moment          %10.4e N m (of it shear %.4e)\n", s.loads.roll_moment_Nm,
              s.loads.shear_roll_moment_Nm);
  std::printf("  shear force x, y     %10.4e, %.4e N\n", s.loads.shear_force_x_N,
              s.loads.shear_force_y_N);
  std::printf("  asperity contact     %10.4f mN (max %.4g MPa)\n",
              s.contact.asperity_force_N * 1e3, s.contact.max_asperity_pressure_Pa * 1e-6);
  std::printf("  elastic contact      %10.4f mN on %.4g um^2 (max %.4g MPa, penetration %.3f nm)\n",
              s.contact.impact_force_N * 1e3, s.contact.contact_area_m2 * 1e12,
              s.contact.max_impact_pressure_Pa * 1e-6, s.contact.max_penetration_m * 1e9);
  std::printf("  stiffness -dL/dq (rows F, M_pitch, M_roll; columns FH [m], pitch, roll [rad]):\n");
  for (int row = 0; row < 3; ++row)
    std::printf("    %12.4e %12.4e %12.4e\n", s.stiffness(row, 0), s.stiffness(row, 1),
                s.stiffness(row, 2));
  if (s.contact.in_contact()) {
    std::printf("  contact stiffness, the same for the contact's loads:\n");
    for (int row = 0; row < 3; ++row)
      std::printf("    %12.4e %12.4e %12.4e\n", s.contact_stiffness(row, 0),
                  s.contact_stiffness(row, 1), s.contact_stiffness(row, 2));
  }
}

int run_fly(const FlyOptions& o) {
  const Config config = config_from_options(o.run.config);
  check_grid_memory(config);
  check_fly_attitude(o.attitude);
  const std::unique_ptr<ResultsFolder> folder = open_results_folder(o.run, config, "fly");
  const std::filesystem::path& dir = folder->work();
  const AirBearingCase c(air_bearing_params(config));
  const HeadDiskContact contact(contact_params(config), c.reynolds);
  const bool flying = o.attitude.fixed.empty();
  const SteadySolution s = refusing_grids_too_large(
      config, *folder, [&] { return solve_fly(config, c, contact, o.attitude); });
  write_fields(dir, s, c.reynolds);
  write_json(dir / "steady.json", steady_json(s, c.reynolds, flying));
  plot_fields(dir, s, c.reynolds, o.run.quiet);
  print_table(s, c.reynolds, flying);
  if (s.converged && flying && s.contact.in_contact())
    std::cout << "opshock fly: the air bearing alone cannot carry the gram load clear of the "
                 "disk; the slider rests partly on the asperities ("
              << (s.contact.asperity_force_N + s.contact.impact_force_N) * 1e3
              << " mN of contact, minimum gap " << s.min_gap.gap_m * 1e9 << " nm)\n";
  publish_after_report(*folder);
  if (!s.converged) {
    std::cerr << "opshock fly: the solve did not converge: " << s.message << "\n";
    return kExitFailure;
  }
  return kExitSuccess;
}

}  // namespace

Command add_fly_command(CLI::App& parent) {
  CLI::App* command = parent.add_subcommand(
      "fly", "steady air bearing: the flying attitude (default) or the pressure at a fixed "
             "attitude; writes steady.json, pressure.csv, gap.csv and PNG maps");
  auto options = std::make_shared<FlyOptions>();
  add_run_options(*command, options->run);
  command->add_option("--fixed", options->attitude.fixed,
                      "solve the pressure only, at this nominal fly height (nm), pitch (urad) "
                      "and roll (urad)")
      ->delimiter(',')
      ->expected(3)
      ->type_name("FH_NM,PITCH_URAD,ROLL_URAD");
  command->add_option("--start", options->attitude.start,
                      "start of the flying-attitude Newton iteration (nm, urad, urad)")
      ->delimiter(',')
      ->expected(3)
      ->capture_default_str()
      ->type_name("FH_NM,PITCH_URAD,ROLL_URAD");
  return {command, [options] { return run_fly(*options); }};
}

}  // namespace opshock::cli
