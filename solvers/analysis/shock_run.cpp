#include "solvers/analysis/shock_run.hpp"

#include "core/scoped_timer.hpp"
#include "models/head_disk_contact.hpp"
#include "models/shock_system.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/modal_structures.hpp"
#include "solvers/analysis/shock_partition.hpp"
#include "solvers/step_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

namespace opshock {

namespace {

ShockHistoryRow history_row(const ShockSystem& system, const ShockPulse& pulse, double t,
                            const Eigen::VectorXd& x) {
  const ShockSystemOutputs o = system.outputs(x);
  ShockHistoryRow row;
  row.time_s = t;
  row.shock_m_per_s2 = pulse.acceleration_m_per_s2(t);
  row.slider = o.slider;
  row.plane = o.plane;
  row.relative = o.relative;
  row.nominal_fly_height_m = o.nominal_fly_height_m;
  row.min_fly_height_m = o.min_gap.gap_m;
  row.air_bearing_force_N = o.air.force_N;
  row.positive_force_N = o.air.positive_force_N;
  row.negative_force_N = o.air.negative_force_N;
  row.contact_force_N = o.contact.asperity_force_N;
  row.impact_force_N = o.contact.impact_force_N;
  return row;
}

Bdf2Options bdf2_options(const Config& config) {
  Bdf2Options o;
  o.rtol = config.solver.time_rtol;
  o.initial_step_s = config.solver.initial_step_s;
  o.max_step_s = config.solver.max_step_s;
  o.min_step_s = config.solver.min_step_s;
  return o;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

ShockRunSummary summarize_history(const std::vector<ShockHistoryRow>& history,
                                  double steady_fh) {
  ShockRunSummary s;
  if (history.empty()) return s;
  s.steady_nominal_fly_height_m = steady_fh;
  s.max_nominal_fly_height_m = s.min_nominal_fly_height_m = history.front().nominal_fly_height_m;
  s.min_fly_height_m = history.front().min_fly_height_m;
  s.max_air_bearing_force_N = s.min_air_bearing_force_N = history.front().air_bearing_force_N;
  for (const ShockHistoryRow& r : history) {
    s.max_nominal_fly_height_m = std::max(s.max_nominal_fly_height_m, r.nominal_fly_height_m);
    s.min_nominal_fly_height_m = std::min(s.min_nominal_fly_height_m, r.nominal_fly_height_m);
    s.min_fly_height_m = std::min(s.min_fly_height_m, r.min_fly_height_m);
    s.max_air_bearing_force_N = std::max(s.max_air_bearing_force_N, r.air_bearing_force_N);
    s.min_air_bearing_force_N = std::min(s.min_air_bearing_force_N, r.air_bearing_force_N);
    s.max_contact_force_N = std::max(s.max_contact_force_N, r.contact_force_N);
    s.max_impact_force_N = std::max(s.max_impact_force_N, r.impact_force_N);
    if (r.contact_force_N > 0.0 && std::isnan(s.first_contact_time_s))
      s.first_contact_time_s = r.time_s;
    if (r.impact_force_N > 0.0 && std::isnan(s.first_impact_time_s))
      s.first_impact_time_s = r.time_s;
    if (!s.air_bearing_broke && r.nominal_fly_height_m > kLiftOffFlyHeightRatio * steady_fh) {
      s.air_bearing_broke = true;
      s.break_time_s = r.time_s;
    }
  }
  return s;
}

ShockRunResult run_shock(const Config& config, const ShockRunControls& controls) {
  const auto start = std::chrono::steady_clock::now();
  ShockRunResult result;

  const AirBearingCase air_bearing(config);
  const ReynoldsModel& reynolds = air_bearing.reynolds;
  const HeadDiskContact contact(contact_params(config), reynolds);
  const SuspensionStatics statics = suspension_statics(config);

  // The initial state: the steady flying attitude from a generic start.
  SteadyOptions steady_options;
  steady_options.newton = newton_options(config);
  const Attitude generic = attitude_from_nominal(reynolds, 30e-9, 200e-6, 0.0);
  result.steady = solve_flying_attitude(reynolds, statics, generic, steady_options, &contact);
  if (!result.steady.converged) {
    result.message = "the steady flying attitude did not converge: " + result.steady.message;
    return result;
  }

  const ModalStructure suspension = suspension_modal_structure(config);
  const ModalStructure disk =
      disk_modal_structure(config, config.operating.rpm, config.disk.mode_cutoff_Hz);
  const ShockPulse pulse = shock_pulse(config);
  ShockSystem system(reynolds, suspension, disk, pulse, result.steady.pressure,
                     result.steady.attitude, &contact);
  system.set_error_tolerance(config.solver.time_atol_m);

  NewtonOptions newton_opts = newton_options(config, NewtonUse::kTimeStep);
  newton_opts.reuse_across_solves = config.solver.reuse_factorization;
  newton_opts.residual_tolerance = config.solver.time_step_residual_tolerance;
  // The step solver: one Newton solve of the whole system, or the partitioned iteration of
  // the air bearing and the structures (each a view of the same system, with the same Newton
  // options).
  std::unique_ptr<NewtonSolver> newton;
  std::unique_ptr<StepSolver> step_solver;
  if (config.solver.coupling == CouplingScheme::kMonolithic) {
    newton = std::make_unique<NewtonSolver>(newton_opts);
    newton->bind(system);
    result.jacobian_nonzeros = newton->jacobian().nnz();
    step_solver = std::make_unique<MonolithicStepSolver>(*newton);
  } else {
    step_solver = std::make_unique<PartitionedStepSolver>(
        system, air_bearing_structure_partition(system), newton_opts,
        partitioned_options(config));
    result.jacobian_nonzeros = build_jacobian_pattern(system).nnz();
  }
  result.unknowns = system.size();

  Eigen::VectorXd x = system.initial_state();
  result.history.push_back(history_row(system, pulse, 0.0, x));
  const double t_end = config.shock.duration_s;
  Bdf2Integrator integrator(system, *step_solver,
                            controls.integrator.value_or(bdf2_options(config)));
  const Bdf2Summary integration = integrator.integrate(
      0.0, t_end, x, pulse.breakpoints_s(),
      [&](const Bdf2StepInfo& info, const Eigen::VectorXd& state) {
        ShockHistoryRow row = history_row(system, pulse, info.time_s, state);
        row.step_s = info.step_s;
        row.newton_iterations = info.newton_iterations;
        result.history.push_back(row);
        if (controls.progress)
          controls.progress({info.time_s, t_end, info.step_s, seconds_since(start)});
      });

  result.summary = summarize_history(result.history, result.steady.nominal_fly_height_m);
  result.summary.shock_G = pulse.amplitude_G();
  result.summary.steady_pitch_rad = result.steady.attitude.pitch_rad;
  result.summary.integration = integration;
  result.summary.coupling = config.solver.coupling;
  result.summary.partition_iterations = integration.partition_iterations;
  result.summary.steady_newton_iterations = result.steady.newton_iterations;
  result.summary.wall_time_s = seconds_since(start);
  result.completed = integration.completed;
  result.message = integration.message;
  return result;
}

}  // namespace opshock
