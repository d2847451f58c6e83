#include "solvers/analysis/shock_run.hpp"

#include "core/scoped_timer.hpp"
#include "models/head_disk_contact.hpp"
#include "models/shock_system.hpp"
#include "solvers/analysis/structure_builders.hpp"
#include "solvers/analysis/shock_partition.hpp"
#include "solvers/step_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

namespace opshock {

namespace {

ShockHistoryRow history_row(const ShockSystemOutputs& o, const ShockPulse& pulse, double t) {
  ShockHistoryRow row;
  row.time_s = t;
  row.shock_m_per_s2 = pulse.acceleration_m_per_s2(t);
  row.slider = o.slider;
  row.plane = o.plane;
  row.relative = o.relative;
  row.nominal_fly_height_m = o.nominal_fly_height_m;
  row.poi_gap_m = o.poi_gap_m;
  row.min_fly_height_m = o.min_gap.gap_m;
  row.min_fly_height_point_m = {o.min_gap.x_m, o.min_gap.y_m};
  row.nominal_surface_gap_m = o.nominal_surface_gap_m;
  row.min_node_gap_m = o.min_node_gap.gap_m;
  row.air_bearing_force_N = o.air.force_N;
  row.positive_force_N = o.air.positive_force_N;
  row.negative_force_N = o.air.negative_force_N;
  row.contact_force_N = o.contact.asperity_force_N;
  row.impact_force_N = o.contact.impact_force_N;
  row.max_contact_pressure_Pa = o.contact.max_impact_pressure_Pa;
  row.contact_area_m2 = o.contact.contact_area_m2;
  row.max_penetration_m = o.contact.max_penetration_m;
  row.penetration_point_m = o.contact.penetration_point_m;
  // The dimple first, then the limiters (suspension_contacts()).
  for (std::size_t k = 0; k < o.suspension_contacts.size(); ++k) {
    const SuspensionContacts::State& c = o.suspension_contacts[k];
    if (k == 0) {
      row.dimple_force_N = c.force_N;
      row.dimple_separation_m = std::max(-c.closure_m, 0.0);
    } else {
      row.limiter_force_N.push_back(c.force_N);
      row.limiter_gap_m.push_back(-c.closure_m);
      row.limiter_touching.push_back(c.touching);
    }
  }
  return row;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::string ShockRunSummary::report() const {
  const auto when = [](double t) {
    return std::isnan(t) ? std::string("none") : std::to_string(t * 1e3).substr(0, 6) + " ms";
  };
  std::string text;
  const auto add = [&text](const char* format, auto... values) {
    char line[256];
    std::snprintf(line, sizeof line, format, values...);
    text += line;
  };
  add("opshock run: %+.1f G, %s (%d steps, %d rejected, %d Newton iterations, %.1f s)\n",
      shock_G, integration.completed ? "completed" : "STOPPED", integration.steps,
      integration.rejected(), integration.newton_iterations, wall_time_s);
  add("  steady nominal fly height   %10.3f nm, pitch %.2f urad\n",
      steady_nominal_fly_height_m * 1e9, steady_pitch_rad * 1e6);
  add("  nominal fly height          %10.3f .. %.3f nm\n", min_nominal_fly_height_m * 1e9,
      max_nominal_fly_height_m * 1e9);
  if (std::isnan(min_fly_height_time_s))
    add("  minimum fly height          %10.3f nm\n", min_fly_height_m * 1e9);
  else
    add("  minimum fly height          %10.3f nm at %s, (%.4f, %.4f) mm\n",
        min_fly_height_m * 1e9, when(min_fly_height_time_s).c_str(),
        min_fly_height_point_m.x() * 1e3, min_fly_height_point_m.y() * 1e3);
  add("  air-bearing force           %10.4f .. %.4f mN\n", min_air_bearing_force_N * 1e3,
      max_air_bearing_force_N * 1e3);
  add("  max contact / impact force  %10.4f / %.4f mN\n", max_contact_force_N * 1e3,
      max_impact_force_N * 1e3);
  add("  max contact pressure, area  %10.4f GPa, %.4g um^2\n", max_contact_pressure_Pa * 1e-9,
      max_contact_area_m2 * 1e12);
  if (std::isnan(max_penetration_time_s)) {
    add("  max penetration                   none\n");
  } else {
    add("  max penetration             %10.3f nm at %s, (%.4f, %.4f) mm\n",
        max_penetration_m * 1e9, when(max_penetration_time_s).c_str(),
        max_penetration_point_m.x() * 1e3, max_penetration_point_m.y() * 1e3);
  }
  const std::string broke_at = air_bearing_broke ? " at " + when(break_time_s) : "";
  add("  air bearing broke           %10s%s\n", air_bearing_broke ? "yes" : "no",
      broke_at.c_str());
  add("  first contact, impact       %10s, %s\n", when(first_contact_time_s).c_str(),
      when(first_impact_time_s).c_str());
  if (std::isnan(first_dimple_separation_time_s)) {
    add("  dimple separation                 none (min force %.4f mN)\n",
        min_dimple_force_N * 1e3);
  } else if (dimple_unilateral) {
    add("  dimple separation           %10s, opening up to %.3f nm\n",
        when(first_dimple_separation_time_s).c_str(), max_dimple_separation_m * 1e9);
  } else {
    add("  bilateral dimple in tension %10s, stretched up to %.3f nm, %.4f mN\n",
        when(first_dimple_separation_time_s).c_str(), max_dimple_separation_m * 1e9,
        -min_dimple_force_N * 1e3);
  }
  if (!std::isnan(first_limiter_contact_time_s))
    add("  first limiter contact       %10s, max force %.4f mN\n",
        when(first_limiter_contact_time_s).c_str(), max_limiter_force_N * 1e3);
  add("  impacts                     %10zu (%d onsets landed on)\n", impacts.size(),
      integration.event_landings);
  constexpr std::size_t kImpactsListed = 5;
  for (std::size_t k = 0; k < std::min(impacts.size(), kImpactsListed); ++k) {
    const Impact& i = impacts[k];
    add("    %2zu: start %.5f ms, peak %.4f mN at %.5f ms, impulse %.4e N s, %s\n", k + 1,
        i.start_time_s * 1e3, i.peak_force_N * 1e3, i.peak_time_s * 1e3, i.impulse_N_s,
        i.ongoing ? "still going at the end"
                  : ("lasting " + std::to_string((i.end_time_s - i.start_time_s) * 1e6)
                                      .substr(0, 7) + " us").c_str());
  }
  if (impacts.size() > kImpactsListed)
    add("    ... (%zu more in impacts.csv)\n", impacts.size() - kImpactsListed);
  if (slaps.first_slap >= 0) {
    const Impact& first = impacts[static_cast<std::size_t>(slaps.first_slap)];
    add("  first slap                  impact %d: peak %.4f mN, impulse %.4e N s\n",
        slaps.first_slap + 1, first.peak_force_N * 1e3, first.impulse_N_s);
    if (slaps.later_slaps > 0)
      add("  later slaps, an envelope    %10d: peak up to %.4f mN, impulse %.4e N s in all, "
          "penetration up to %.3f nm\n",
          slaps.later_slaps, slaps.max_peak_force_N * 1e3, slaps.total_impulse_N_s,
          slaps.max_penetration_m * 1e9);
  }
  return text;
}

double ShockRunSummary::energy_residual_max_relative() const {
  return energy_largest_term_J > 0.0 ? energy_residual_max_J / energy_largest_term_J : 0.0;
}

double ShockRunSummary::energy_residual_bound_relative() const {
  return energy_largest_term_J > 0.0 ? energy_residual_bound_J / energy_largest_term_J : 0.0;
}

ShockRunSummary summarize_history(const std::vector<ShockHistoryRow>& history,
                                  double steady_fh) {
  ShockRunSummary s;
  if (history.empty()) return s;
  s.steady_nominal_fly_height_m = steady_fh;
  s.max_nominal_fly_height_m = s.min_nominal_fly_height_m = history.front().nominal_fly_height_m;
  s.min_fly_height_m = history.front().min_fly_height_m;
  s.min_fly_height_time_s = history.front().time_s;
  s.min_fly_height_point_m = history.front().min_fly_height_point_m;
  s.max_air_bearing_force_N = s.min_air_bearing_force_N = history.front().air_bearing_force_N;
  s.min_dimple_force_N = history.front().dimple_force_N;
  for (const ShockHistoryRow& r : history) {
    s.max_nominal_fly_height_m = std::max(s.max_nominal_fly_height_m, r.nominal_fly_height_m);
    s.min_nominal_fly_height_m = std::min(s.min_nominal_fly_height_m, r.nominal_fly_height_m);
    if (r.min_fly_height_m < s.min_fly_height_m) {
      s.min_fly_height_m = r.min_fly_height_m;
      s.min_fly_height_time_s = r.time_s;
      s.min_fly_height_point_m = r.min_fly_height_point_m;
    }
    s.max_air_bearing_force_N = std::max(s.max_air_bearing_force_N, r.air_bearing_force_N);
    s.min_air_bearing_force_N = std::min(s.min_air_bearing_force_N, r.air_bearing_force_N);
    s.max_contact_force_N = std::max(s.max_contact_force_N, r.contact_force_N);
    s.max_impact_force_N = std::max(s.max_impact_force_N, r.impact_force_N);
    s.max_contact_pressure_Pa = std::max(s.max_contact_pressure_Pa, r.max_contact_pressure_Pa);
    s.max_contact_area_m2 = std::max(s.max_contact_area_m2, r.contact_area_m2);
    if (r.max_penetration_m > s.max_penetration_m) {
      s.max_penetration_m = r.max_penetration_m;
      s.max_penetration_time_s = r.time_s;
      s.max_penetration_point_m = r.penetration_point_m;
    }
    if (r.contact_force_N > 0.0 && std::isnan(s.first_contact_time_s))
      s.first_contact_time_s = r.time_s;
    if (r.impact_force_N > 0.0 && std::isnan(s.first_impact_time_s))
      s.first_impact_time_s = r.time_s;
    s.min_dimple_force_N = std::min(s.min_dimple_force_N, r.dimple_force_N);
    s.max_dimple_separation_m = std::max(s.max_dimple_separation_m, r.dimple_separation_m);
    if (r.dimple_separation_m > 0.0 && std::isnan(s.first_dimple_separation_time_s))
      s.first_dimple_separation_time_s = r.time_s;
    for (std::size_t k = 0; k < r.limiter_force_N.size(); ++k) {
      s.max_limiter_force_N = std::max(s.max_limiter_force_N, r.limiter_force_N[k]);
      if (r.limiter_touching[k] && std::isnan(s.first_limiter_contact_time_s))
        s.first_limiter_contact_time_s = r.time_s;
    }
    s.energy_residual_max_J = std::max(s.energy_residual_max_J, std::abs(r.energy.residual_J));
    for (const NamedEnergyTerm& term : kEnergyBalanceTerms)
      if (std::abs(r.energy.*term.value) > s.energy_largest_term_J) {
        s.energy_largest_term_J = std::abs(r.energy.*term.value);
        s.energy_largest_term = term.name;
      }
    if (!s.air_bearing_broke && r.nominal_fly_height_m > kLiftOffFlyHeightRatio * steady_fh) {
      s.air_bearing_broke = true;
      s.break_time_s = r.time_s;
    }
  }
  s.energy_residual_bound_J = history.back().energy.residual_bound_J;
  s.impacts = find_impacts(history);
  s.slaps = slap_envelope(s.impacts, s.break_time_s);
  return s;
}

ShockRunResult run_shock(const ShockCase& shock_case, const ShockRunOptions& options,
                         const ShockRunControls& controls) {
  const auto start = std::chrono::steady_clock::now();
  ShockRunResult result;

  const AirBearingCase air_bearing(shock_case.air_bearing);
  const ReynoldsModel& reynolds = air_bearing.reynolds;
  const HeadDiskContact contact(shock_case.contact, reynolds);

  // The initial state: the steady flying attitude from the generic start.
  result.steady = solve_flying_attitude(reynolds, shock_case.statics,
                                        generic_start_attitude(reynolds), options.steady,
                                        &contact);
  if (!result.steady.converged) {
    result.message = "the steady flying attitude did not converge: " + result.steady.message;
    return result;
  }

  const ModalStructure suspension = suspension_modal_structure(shock_case.suspension);
  const ModalStructure disk = disk_modal_structure(shock_case.disk);
  const ShockPulse& pulse = shock_case.pulse;
  const SuspensionContacts suspension_contacts_model =
      suspension_contacts(shock_case.suspension_contacts, suspension);
  ShockSystem system(reynolds, suspension, disk, pulse, result.steady.pressure,
                     result.steady.attitude, &contact, &suspension_contacts_model);
  system.set_error_tolerance(options.displacement_tolerance_m, options.gap_error_scale_cap_m);
  TransientStep step(system);  // the system at the integrator's time level

  // The step solver: one Newton solve of the whole system, or the partitioned iteration of
  // the air bearing and the structures (each a view of the same system, with the same Newton
  // options).
  std::unique_ptr<NewtonSolver> newton;
  std::unique_ptr<StepSolver> step_solver;
  if (options.coupling == CouplingScheme::kMonolithic) {
    newton = std::make_unique<NewtonSolver>(options.step_newton);
    newton->bind(step);
    result.jacobian_nonzeros = newton->jacobian().nnz();
    step_solver = std::make_unique<MonolithicStepSolver>(*newton);
  } else {
    step_solver = std::make_unique<PartitionedStepSolver>(
        step, air_bearing_structure_partition(system), options.step_newton,
        options.partitioned);
    result.jacobian_nonzeros = build_jacobian_pattern(step).nnz();
  }
  result.unknowns = system.size();

  Eigen::VectorXd x = system.initial_state();
  const ShockSystemOutputs outputs0 = system.outputs(system.initial_memory(), x);
  EnergyBalance energy(system, suspension, disk, pulse, &suspension_contacts_model, 0.0, x,
                       outputs0);
  result.history.push_back(history_row(outputs0, pulse, 0.0));
  result.history.back().energy = energy.terms();
  const Eigen::VectorXd initial_events = system.event_values(x);
  if (initial_events.size() > 0) result.history.back().surface_event_gap_m = initial_events[0];
  if (controls.on_row) controls.on_row(result.history.back());
  const double t_end = options.duration_s;
  Bdf2Integrator integrator(step, *step_solver, options.integrator);
  const Bdf2Summary integration = integrator.integrate(
      0.0, t_end, x, pulse.step_boundaries_s(),
      [&](const Bdf2StepInfo& info, const Eigen::VectorXd& state) {
        const ShockSystemOutputs o = system.outputs(*info.memory, state);
        ShockHistoryRow row = history_row(o, pulse, info.time_s);
        row.step_s = info.step_s;
        row.newton_iterations = info.newton_iterations;
        if (info.event_values && info.event_values->size() > 0)
          row.surface_event_gap_m = (*info.event_values)[0];
        row.landed_on_impact = info.event == 0;
        energy.accept(info.time_s, info.order, state, o);
        row.energy = energy.terms();
        result.history.push_back(row);
        if (controls.on_row) controls.on_row(row);
        if (controls.progress)
          controls.progress({info.time_s, t_end, info.step_s, seconds_since(start)});
      },
      controls.stop);

  result.summary = summarize_history(result.history, result.steady.nominal_fly_height_m);
  result.summary.shock_G = pulse.amplitude_G();
  result.summary.steady_pitch_rad = result.steady.attitude.pitch_rad;
  result.summary.dimple_unilateral = shock_case.suspension_contacts.dimple_separation;
  result.summary.integration = integration;
  result.summary.coupling = options.coupling;
  result.summary.partition_iterations = integration.partition_iterations;
  result.summary.steady_newton_iterations = result.steady.newton_iterations;
  result.summary.wall_time_s = seconds_since(start);
  result.completed = integration.completed;
  result.interrupted = integration.stopped_on_request;
  result.message = integration.message;
  return result;
}

}  // namespace opshock
