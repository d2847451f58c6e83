// opshock run [CONFIG] [--shock-g G] [--set ...] [--out DIR]: the operational-shock run
// (solvers/analysis/shock_run.hpp). Writes DIR/history.csv (one row per accepted step, as the
// run goes), DIR/summary.json, DIR/impacts.csv and PNG plots of attitudes, fly heights and
// forces (each impact's span shaded); a progress
// line on stderr. The files are written into DIR.partial and moved into place as DIR when the
// run ends (tools/results_folder.hpp), once the summary printed on stdout was written. SIGINT,
// SIGTERM, SIGHUP, SIGUSR1 or SIGPIPE (tools/stop_signals.hpp) stops the run after its current
// step:
// the summary says so (completed false, interrupted true) and the exit status is 128 + the
// signal's number.

#include "core/output.hpp"
#include "models/shock_pulse.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/shock_run.hpp"
#include "tools/cli_options.hpp"
#include "tools/command.hpp"
#include "tools/convergence_check.hpp"
#include "tools/impacts_table.hpp"
#include "tools/plot.hpp"
#include "tools/progress_line.hpp"
#include "tools/run_case.hpp"
#include "tools/stop_signals.hpp"
#include "tools/summary_keys.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

namespace opshock::cli {

namespace {

struct RunCommandOptions {
  RunOptions run;
  std::optional<double> shock_g;
  bool check_convergence = false;
};

}  // namespace

// The columns of history.csv; poi1_gap_m ... for the slider's points of interest follow
// nominal_fly_height_m, and limiter_NAME_force_N, limiter_NAME_gap_m of each limiter follow
// the dimple's columns.
std::vector<std::string> history_columns(std::size_t points_of_interest,
                                         const std::vector<LimiterConfig>& limiters) {
  std::vector<std::string> columns{
      "time_s",
      "shock_acceleration_G",
      "slider_z_m",
      "slider_pitch_rad",
      "slider_roll_rad",
      "disk_z_m",
      "disk_pitch_rad",
      "disk_roll_rad",
      "relative_z_m",
      "relative_pitch_rad",
      "relative_roll_rad",
      "nominal_fly_height_m",
      "min_fly_height_m",
      "air_bearing_force_N",
      "positive_force_N",
      "negative_force_N",
      "contact_force_N",
      "impact_force_N",
      "max_contact_pressure_Pa",
      "contact_area_m2",
      "max_penetration_m",
      "penetration_x_m",
      "penetration_y_m",
      "dimple_force_N",
      "dimple_separation_m",
      "step_s",
      "newton_iterations"};
  const auto at = std::find(columns.begin(), columns.end(), "nominal_fly_height_m") + 1;
  std::vector<std::string> poi;
  for (std::size_t k = 0; k < points_of_interest; ++k) poi.push_back("poi" + std::to_string(k + 1) + "_gap_m");
  columns.insert(at, poi.begin(), poi.end());
  std::vector<std::string> limiter_columns;
  for (const LimiterConfig& l : limiters) {
    limiter_columns.push_back("limiter_" + l.name + "_force_N");
    limiter_columns.push_back("limiter_" + l.name + "_gap_m");
  }
  const auto after = std::find(columns.begin(), columns.end(), "dimple_separation_m") + 1;
  columns.insert(after, limiter_columns.begin(), limiter_columns.end());
  // The energy balance's terms, its residual and bound (solvers/analysis/energy_balance.hpp).
  for (const NamedEnergyTerm& term : kEnergyBalanceTerms) columns.emplace_back(term.name);
  columns.emplace_back("energy_residual_J");
  columns.emplace_back("energy_residual_bound_J");
  // Where min_fly_height_m is, the real surface's nominal gap, the sharp surface's lowest over
  // the Reynolds nodes (docs/contact.md); the head-disk contact's work by parts and its
  // energies.
  for (const char* name : {"min_fly_height_x_m", "min_fly_height_y_m", "nominal_surface_gap_m",
                           "min_node_gap_m"})
    columns.emplace_back(name);
  for (const NamedEnergyTerm& term : kContactEnergyTerms) columns.emplace_back(term.name);
  return columns;
}

std::vector<double> history_values(const ShockHistoryRow& r) {
  std::vector<double> values{r.time_s, r.shock_m_per_s2 / kStandardGravity_m_per_s2, r.slider.z_m,
          r.slider.pitch_rad, r.slider.roll_rad, r.plane.z_m, r.plane.pitch_rad,
          r.plane.roll_rad, r.relative.z_m, r.relative.pitch_rad, r.relative.roll_rad,
          r.nominal_fly_height_m};
  values.insert(values.end(), r.poi_gap_m.begin(), r.poi_gap_m.end());
  const std::vector<double> rest{r.min_fly_height_m, r.air_bearing_force_N,
          r.positive_force_N, r.negative_force_N, r.contact_force_N, r.impact_force_N,
          r.max_contact_pressure_Pa, r.contact_area_m2, r.max_penetration_m,
          r.penetration_point_m.x(), r.penetration_point_m.y(), r.dimple_force_N,
          r.dimple_separation_m};
  values.insert(values.end(), rest.begin(), rest.end());
  for (std::size_t k = 0; k < r.limiter_force_N.size(); ++k) {
    values.push_back(r.limiter_force_N[k]);
    values.push_back(r.limiter_gap_m[k]);
  }
  values.push_back(r.step_s);
  values.push_back(static_cast<double>(r.newton_iterations));
  for (const NamedEnergyTerm& term : kEnergyBalanceTerms) values.push_back(r.energy.*term.value);
  values.push_back(r.energy.residual_J);
  values.push_back(r.energy.residual_bound_J);
  values.insert(values.end(), {r.min_fly_height_point_m.x(), r.min_fly_height_point_m.y(),
                               r.nominal_surface_gap_m, r.min_node_gap_m});
  for (const NamedEnergyTerm& term : kContactEnergyTerms) values.push_back(r.energy.*term.value);
  return values;
}

namespace {

nlohmann::json time_or_null(double t) { return std::isnan(t) ? nlohmann::json() : nlohmann::json(t); }

}  // namespace

nlohmann::json summary_json(const ShockRunResult& r, const std::vector<std::string>& warnings) {
  const ShockRunSummary& s = r.summary;
  nlohmann::json j;
  j[summary_key::kCompleted] = r.completed;
  j[summary_key::kMessage] = r.message;
  j[summary_key::kInterrupted] = r.interrupted;
  j[summary_key::kShockG] = s.shock_G;
  j[summary_key::kSteadyNominalFlyHeight_nm] = s.steady_nominal_fly_height_m * 1e9;
  j[summary_key::kSteadyPitch_urad] = s.steady_pitch_rad * 1e6;
  j[summary_key::kMaxNominalFlyHeight_nm] = s.max_nominal_fly_height_m * 1e9;
  j[summary_key::kMinNominalFlyHeight_nm] = s.min_nominal_fly_height_m * 1e9;
  j[summary_key::kMinFlyHeight_nm] = s.min_fly_height_m * 1e9;
  j[summary_key::kMinFlyHeightTime_s] = time_or_null(s.min_fly_height_time_s);
  j[summary_key::kMinFlyHeightPoint_m] =
      std::isnan(s.min_fly_height_time_s)
          ? nlohmann::json()
          : nlohmann::json({s.min_fly_height_point_m.x(), s.min_fly_height_point_m.y()});
  j[summary_key::kMaxAirBearingForce_N] = s.max_air_bearing_force_N;
  j[summary_key::kMinAirBearingForce_N] = s.min_air_bearing_force_N;
  j[summary_key::kMaxContactForce_N] = s.max_contact_force_N;
  j[summary_key::kMaxImpactForce_N] = s.max_impact_force_N;
  j[summary_key::kMaxContactPressure_Pa] = s.max_contact_pressure_Pa;
  j[summary_key::kMaxContactArea_m2] = s.max_contact_area_m2;
  j[summary_key::kMaxPenetration_nm] = s.max_penetration_m * 1e9;
  j[summary_key::kMaxPenetrationTime_s] = time_or_null(s.max_penetration_time_s);
  j[summary_key::kMaxPenetrationPoint_m] =
      std::isnan(s.max_penetration_time_s)
          ? nlohmann::json()
          : nlohmann::json({s.max_penetration_point_m.x(), s.max_penetration_point_m.y()});
  j[summary_key::kAirBearingBroke] = s.air_bearing_broke;
  j[summary_key::kAirBearingBrokeCriterion] =
      "the nominal fly height exceeded " + std::to_string(kLiftOffFlyHeightRatio).substr(0, 3) +
      " times its steady value";
  j[summary_key::kBreakTime_s] = time_or_null(s.break_time_s);
  j[summary_key::kFirstContactTime_s] = time_or_null(s.first_contact_time_s);
  j[summary_key::kFirstImpactTime_s] = time_or_null(s.first_impact_time_s);
  j[summary_key::kMinDimpleForce_N] = s.min_dimple_force_N;
  j[summary_key::kMaxDimpleSeparation_m] = s.max_dimple_separation_m;
  j[summary_key::kFirstDimpleSeparationTime_s] = time_or_null(s.first_dimple_separation_time_s);
  j[summary_key::kMaxLimiterForce_N] = s.max_limiter_force_N;
  j[summary_key::kFirstLimiterContactTime_s] = time_or_null(s.first_limiter_contact_time_s);
  j[summary_key::kImpacts] = impacts_json(s.impacts);
  j[summary_key::kSlaps] = slaps_json(s.slaps);
  j[summary_key::kEventLandings] = s.integration.event_landings;
  j[summary_key::kEventRetries] = s.integration.event_retries;
  j[summary_key::kEnergyResidualMaxRelative] = s.energy_residual_max_relative();
  j[summary_key::kEnergyResidualBoundRelative] = s.energy_residual_bound_relative();
  j[summary_key::kEnergyLargestTerm] = s.energy_largest_term;
  j[summary_key::kSteps] = s.integration.steps;
  j[summary_key::kRejectedSteps] = s.integration.rejected();
  j[summary_key::kRejectedStepsError] = s.integration.rejected_error;
  j[summary_key::kRejectedStepsNewton] = s.integration.rejected_newton;
  j[summary_key::kLastNewtonFailure] = s.integration.last_newton_failure;
  j[summary_key::kNewtonIterations] = s.integration.newton_iterations;
  j[summary_key::kFactorizations] = s.integration.factorizations;
  j[summary_key::kLinearSolves] = s.integration.linear_solves;
  j[summary_key::kGmresIterations] = s.integration.krylov_iterations;
  j[summary_key::kAssemblyTime_s] = s.integration.assembly_time_s;
  j[summary_key::kFactorizationTime_s] = s.integration.factorization_time_s;
  j[summary_key::kSolveTime_s] = s.integration.solve_time_s;
  j[summary_key::kNewtonTime_s] = s.integration.newton_time_s;
  j[summary_key::kCoupling] = to_string(s.coupling);
  j[summary_key::kPartitionIterations] = s.partition_iterations;
  j[summary_key::kSteadyNewtonIterations] = s.steady_newton_iterations;
  j[summary_key::kUnknowns] = r.unknowns;
  j[summary_key::kJacobianNonzeros] = r.jacobian_nonzeros;
  j[summary_key::kFinalTime_s] = s.integration.final_time_s;
  j[summary_key::kWallTime_s] = s.wall_time_s;
  j[summary_key::kWarnings] = warnings;
  if (r.history.empty()) {
    // No state was computed (the steady solve failed): no extrema, not zeros.
    for (const char* key : summary_key::kExtrema) j[key] = nullptr;
    j[summary_key::kAirBearingBroke] = nullptr;
  }
  return j;
}

namespace {

// The attitude plots mark the first dimple separation, when there is one.
std::vector<std::string> plot_history(const std::filesystem::path& dir,
                                      const ShockRunSummary& summary,
                                      const std::vector<LimiterConfig>& limiters, bool quiet) {
  using plot::Curve;
  using plot::LinePlot;
  const std::filesystem::path csv = dir / "history.csv";
  const std::string t = "time (ms)";
  const auto curve = [](const char* column, const char* title, double factor) {
    return Curve{"time_s", column, title, 1e3, factor};
  };
  std::vector<LinePlot> plots{
      {csv, dir / "absolute_z.png", "Absolute z: slider centre and disk plane", t, "z (nm)",
       {curve("slider_z_m", "slider", 1e9), curve("disk_z_m", "disk", 1e9)}},
      {csv, dir / "absolute_pitch.png", "Absolute pitch", t, "pitch (urad)",
       {curve("slider_pitch_rad", "slider", 1e6), curve("disk_pitch_rad", "disk", 1e6)}},
      {csv, dir / "absolute_roll.png", "Absolute roll", t, "roll (urad)",
       {curve("slider_roll_rad", "slider", 1e6), curve("disk_roll_rad", "disk", 1e6)}},
      {csv, dir / "relative_attitude.png", "Relative attitude (slider minus disk)", t,
       "z (nm), pitch and roll (urad)",
       {curve("relative_z_m", "z (nm)", 1e9), curve("relative_pitch_rad", "pitch (urad)", 1e6),
        curve("relative_roll_rad", "roll (urad)", 1e6)}},
      {csv, dir / "fly_height.png", "Nominal and minimum fly height", t, "fly height (nm)",
       {curve("nominal_fly_height_m", "nominal", 1e9),
        curve("min_fly_height_m", "minimum", 1e9)}},
      {csv, dir / "air_bearing_force.png", "Air-bearing force", t, "force (mN)",
       {curve("air_bearing_force_N", "total", 1e3), curve("positive_force_N", "positive", 1e3),
        curve("negative_force_N", "negative (suction)", 1e3)}},
      {csv, dir / "contact_force.png", "Contact and impact force", t, "force (mN)",
       {curve("contact_force_N", "asperity contact", 1e3),
        curve("impact_force_N", "impact", 1e3)}},
      {csv, dir / "contact.png",
       "Elastic-plastic contact: peak pressure, contact area, largest penetration", t,
       "GPa, um^2, nm",
       {curve("max_contact_pressure_Pa", "peak contact pressure (GPa)", 1e-9),
        curve("contact_area_m2", "contact area (um^2)", 1e12),
        curve("max_penetration_m", "penetration (nm)", 1e9)},
       0.0, true, "no elastic-plastic contact in this run"},
      {csv, dir / "dimple.png", "Dimple: compressive force and opening", t,
       "force (mN), opening (nm)",
       {curve("dimple_force_N", "force (mN)", 1e3),
        curve("dimple_separation_m", "opening (nm)", 1e9)}},
      {csv, dir / "shock.png", "Shock pulse", t, "acceleration (G)",
       {Curve{"time_s", "shock_acceleration_G", "shock", 1e3, 1.0}}},
  };
  if (!limiters.empty()) {
    LinePlot p{csv, dir / "limiters.png", "Limiters: contact force", t, "force (mN)", {}};
    for (const LimiterConfig& l : limiters)
      p.curves.push_back(Curve{"time_s", "limiter_" + l.name + "_force_N", l.name, 1e3, 1e3});
    plots.push_back(std::move(p));
  }
  // Each impact's span, from its onset to its release (or the run's end), on the plots of
  // the gap, the forces and the contact; drawn at least kMinSpanShare of the time axis wide,
  // so that a slap of half a microsecond shows on a run of milliseconds.
  constexpr double kMinSpanShare = 2e-3;
  const double t_end_ms = summary.integration.final_time_s * 1e3;
  for (LinePlot& p : plots)
    if (p.png.filename() == "fly_height.png" || p.png.filename() == "contact_force.png" ||
        p.png.filename() == "contact.png" || p.png.filename() == "relative_attitude.png")
      for (const Impact& i : summary.impacts) {
        const double start_ms = i.start_time_s * 1e3;
        const double end_ms = i.ongoing ? t_end_ms : i.end_time_s * 1e3;
        p.spans.emplace_back(start_ms, std::max(end_ms, start_ms + kMinSpanShare * t_end_ms));
      }
  if (!std::isnan(summary.first_dimple_separation_time_s))
    for (LinePlot& p : plots)
      if (p.png.filename().string().rfind("absolute_", 0) == 0 ||
          p.png.filename() == "relative_attitude.png" || p.png.filename() == "dimple.png")
        p.markers.emplace_back(summary.first_dimple_separation_time_s * 1e3,
                               summary.dimple_unilateral ? "dimple separates"
                                                 : "bilateral dimple in tension");
  return plot::render_all(plots, "run", quiet);
}

void print_summary(const ShockRunResult& r) { std::fputs(r.summary.report().c_str(), stdout); }

}  // namespace

Config with_shock_level(Config config, double shock_g) {
  if (config.shock.shape == ShockShape::kTabulated)
    throw ConfigError({"--shock-g sets shock.amplitude_G, which a tabulated pulse (shock.shape "
                       "= \"tabulated\", shock.table_file = \"" + config.shock.table_file +
                       "\") does not use: scale the table's accelerations instead"});
  config.shock.amplitude_G = shock_g;
  validate_config(config);
  return config;
}

namespace {

ShockRunControls shock_callbacks(const RunCaseControls& controls) {
  ShockRunControls callbacks;
  callbacks.progress = controls.progress;
  callbacks.stop = controls.stop;
  return callbacks;
}

void name_stop_cause(ShockRunResult& r, const RunCaseControls& controls) {
  if (r.interrupted && controls.stop_cause)
    r.message = "interrupted by " + controls.stop_cause() + ": " + r.message;
}

// The reference run of --check-convergence; with a `dir`, its config.toml, history.csv (row by
// row) and summary.json go there.
ShockRunResult run_reference(const Config& reference, const std::filesystem::path& dir,
                             const RunCaseControls& controls) {
  ShockRunControls callbacks = shock_callbacks(controls);
  std::optional<CsvWriter> history;
  if (!dir.empty()) {
    std::filesystem::create_directory(dir);
    write_config_toml(dir / "config.toml", reference);
    history.emplace(dir / "history.csv",
                    history_columns(reference.slider.points_of_interest_m.size(),
                                    reference.suspension.limiters));
    callbacks.on_row = [&history](const ShockHistoryRow& row) {
      history->write_row(history_values(row));
    };
  }
  ShockRunResult r = run_shock(shock_case(reference), shock_run_options(reference), callbacks);
  name_stop_cause(r, controls);
  if (history) {
    write_json(dir / "summary.json", summary_json(r, {}));
    history->close();
  }
  return r;
}

// RunCaseResult::reference and ::convergence of a run whose results folder is `dir` (empty:
// nothing written).
void check_convergence(RunCaseResult& result, const Config& config, const Config& reference,
                       const std::filesystem::path& dir, const RunCaseControls& controls) {
  if (!result.run.completed) {
    result.convergence = convergence_not_run("the run did not complete: " + result.run.message);
    return;
  }
  const std::filesystem::path reference_dir =
      dir.empty() ? dir : dir / kConvergenceReferenceFolder;
  result.reference = run_reference(reference, reference_dir, controls);
  result.convergence =
      convergence_json(summary_json(result.run, {}), summary_json(*result.reference, {}), config,
                       reference, dir.empty() ? "" : kConvergenceReferenceFolder);
}

nlohmann::json summary_of(const RunCaseResult& result, const std::vector<std::string>& warnings) {
  nlohmann::json j = summary_json(result.run, warnings);
  if (!result.convergence.is_null()) j[summary_key::kConvergence] = result.convergence;
  return j;
}

}  // namespace

RunCaseResult run_case(const Config& config, const std::optional<RunOptions>& files,
                       const RunCaseControls& controls) {
  const std::optional<Config> reference =
      controls.check_convergence ? std::optional<Config>(convergence_reference_config(config))
                                 : std::nullopt;
  ShockRunControls callbacks = shock_callbacks(controls);
  RunCaseResult result;
  ShockRunResult& r = result.run;
  const auto compute = [&](const std::filesystem::path& dir) {
    r = run_shock(shock_case(config), shock_run_options(config), callbacks);
    name_stop_cause(r, controls);
    if (reference) check_convergence(result, config, *reference, dir, controls);
    return 0;
  };
  if (!files) {
    try {
      compute({});
    } catch (const MemoryLimitExceeded& refusal) {
      throw_grid_too_large(config, refusal);
    }
    return result;
  }
  const std::unique_ptr<ResultsFolder> folder = open_results_folder(*files, config, "run");
  const std::filesystem::path& dir = folder->work();
  if (!files->quiet)
    std::cerr << "opshock run: writing into " << dir << ", moved to " << folder->final()
              << " when the run ends\n";
  // history.csv is written row by row as the run goes (each row flushed): a run that is
  // interrupted or killed leaves the rows up to its last step.
  CsvWriter history(dir / "history.csv",
                    history_columns(config.slider.points_of_interest_m.size(),
                                    config.suspension.limiters));
  callbacks.on_row = [&history](const ShockHistoryRow& row) {
    history.write_row(history_values(row));
  };
  refusing_grids_too_large(config, *folder, [&] { return compute(dir); });
  // The summary first (the results), then the plots (a view of them), then the summary again
  // with the plots' warnings; no plots after an interruption.
  write_json(dir / "summary.json", summary_of(result, {}));
  write_impacts_csv(dir / "impacts.csv", r.summary.impacts);
  history.close();
  if (!r.interrupted) {
    const std::vector<std::string> warnings =
        r.history.size() > 1
            ? plot_history(dir, r.summary, config.suspension.limiters, files->quiet)
            : std::vector<std::string>{"no time steps: no plot written"};
    if (!warnings.empty()) write_json(dir / "summary.json", summary_of(result, warnings));
  }
  // The report goes out before the results move into place: a report that cannot be written
  // is a failed command, whose files go to DIR.failed (publish_after_report).
  if (controls.report) {
    controls.report(r, result.convergence);
    publish_after_report(*folder);
  } else {
    folder->publish();
  }
  result.folder = folder->final();
  return result;
}

namespace {

int run_shock_command(const RunCommandOptions& o) {
  Config config = config_from_options(o.run.config);
  if (o.shock_g) config = with_shock_level(std::move(config), *o.shock_g);
  check_grid_memory(config);
  RunCaseControls controls;
  // A terminal's line a few times a second; a log's at every tenth of the run or 30 s.
  ProgressLine progress(ProgressLine::mode_of_standard_error(), 0.25);
  if (!o.run.quiet)
    controls.progress = [&progress](const ShockRunProgress& p) {
      const double done = p.time_s / p.end_time_s;
      const double eta = done > 0.0 ? p.wall_time_s * (1.0 - done) / done : 0.0;
      char text[160];
      std::snprintf(text, sizeof text, "  t = %8.4f ms of %.3f ms  step %9.3e s  %5.1f%%  ETA %6.1f s ",
                    p.time_s * 1e3, p.end_time_s * 1e3, p.step_s, 100.0 * done, eta);
      progress.update(done, p.wall_time_s, text, done >= 1.0);
    };
  const StopSignals signals;
  stop_with_study();
  controls.stop = [] { return StopSignals::received() != 0; };
  controls.stop_cause = [] { return std::string(signal_name(StopSignals::received())); };
  controls.report = [&progress](const ShockRunResult& r, const nlohmann::json& convergence) {
    progress.finish();
    print_summary(r);
    if (!convergence.is_null()) std::fputs(convergence_report(convergence).c_str(), stdout);
  };
  controls.check_convergence = o.check_convergence;
  const RunCaseResult result = run_case(config, o.run, controls);
  const ShockRunResult& r = result.run;
  if (r.interrupted) {
    std::cerr << "opshock run: " << r.message << "; the results up to there are in "
              << result.folder << "\n";
    return 128 + StopSignals::received();
  }
  if (!r.completed) {
    std::cerr << "opshock run: the run stopped: " << r.message << "\n";
    return kExitFailure;
  }
  if (result.reference && result.reference->interrupted) {
    std::cerr << "opshock run: the convergence reference run was " << result.reference->message
              << "; the results up to there are in " << result.folder << "\n";
    return 128 + StopSignals::received();
  }
  if (result.reference && !result.reference->completed) {
    std::cerr << "opshock run: the convergence reference run stopped: "
              << result.reference->message << "\n";
    return kExitFailure;
  }
  return kExitSuccess;
}

}  // namespace

Command add_run_command(CLI::App& parent) {
  CLI::App* command = parent.add_subcommand(
      "run", "operational-shock run: the shock pulse from the steady flying state, one Newton "
             "system per time step; writes history.csv, summary.json, impacts.csv and PNG "
             "plots");
  auto options = std::make_shared<RunCommandOptions>();
  add_run_options(*command, options->run);
  command->add_option("--shock-g", options->shock_g,
                      "shock amplitude (G), overriding shock.amplitude_G; > 0 pulls the head "
                      "away from the disk; refused for a tabulated pulse")
      ->check([](const std::string& text) {
        return text.empty() ? std::string("an empty --shock-g is no shock level") : std::string();
      });
  command->add_flag(kCheckConvergenceFlag, options->check_convergence,
                    "run the case a second time at a tenth of the time tolerances and a finer "
                    "contact patch (into DIR/convergence_reference/) and report the difference "
                    "of every extremum (summary.json `convergence`)");
  return {command, [options] { return run_shock_command(*options); }};
}

}  // namespace opshock::cli
