// The operational-shock run (models/shock_system.hpp, solvers/analysis/shock_run.hpp): the whole
// step Jacobian against finite differences, equilibrium under zero shock, BDF2's measured order
// on a moderate shock, and the Krylov steps' trajectory against the direct path's.

#include "core/config.hpp"
#include "core/jacobian_check.hpp"
#include "models/shock_system.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/structure_builders.hpp"
#include "solvers/analysis/shock_run.hpp"
#include "solvers/bdf2_integrator.hpp"
#include "support/fixed_step_options.hpp"
#include "support/rounding_level.hpp"
#include "support/shock_case.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace opshock {
namespace {

using test_support::fixed_step_options;

// The nominal fly height of history `b` at time t, linear between its rows.
double fly_height_at(const std::vector<ShockHistoryRow>& b, double t) {
  const auto it = std::lower_bound(b.begin(), b.end(), t, [](const ShockHistoryRow& r,
                                                             double time) {
    return r.time_s < time;
  });
  if (it == b.begin()) return it->nominal_fly_height_m;
  if (it == b.end()) return b.back().nominal_fly_height_m;
  const ShockHistoryRow& hi = *it;
  const ShockHistoryRow& lo = *(it - 1);
  const double f = (t - lo.time_s) / (hi.time_s - lo.time_s);
  return lo.nominal_fly_height_m + f * (hi.nominal_fly_height_m - lo.nominal_fly_height_m);
}

// The shock run (+200 G on 40 x 36 cells, through the pulse and 0.3 ms after it) with the
// factorization kept over iterations and steps as GMRES's preconditioner gives the trajectory
// of the path that refactors every iteration: the nominal fly heights differ by less than the
// absolute local-error tolerance solver.time_atol_m (both solve every step to the same
// Newton tolerance, so they differ by far less), with a fraction of the factorizations.
TEST(ShockRun, ReusedFactorizationGivesTheRefactoringPathsTrajectory) {
  Config config = test_support::small_shock_case(40, 36);
  config.shock.duration_s = 0.8e-3;
  config.solver.linear_iteration = LinearIteration::kDirect;
  const ShockRunResult direct = run_shock(shock_case(config), shock_run_options(config));
  config.solver.linear_iteration = LinearIteration::kKrylov;
  const ShockRunResult krylov = run_shock(shock_case(config), shock_run_options(config));
  ASSERT_TRUE(direct.completed) << direct.message;
  ASSERT_TRUE(krylov.completed) << krylov.message;
  double worst = 0.0;
  for (const ShockHistoryRow& row : krylov.history)
    worst = std::max(worst, std::abs(row.nominal_fly_height_m -
                                     fly_height_at(direct.history, row.time_s)));
  const Bdf2Summary& d = direct.summary.integration;
  const Bdf2Summary& k = krylov.summary.integration;
  std::printf("direct: %d steps, %d Newton, %d factorizations; krylov: %d steps, %d Newton, %d "
              "factorizations; largest fly-height difference %.3e nm\n",
              d.steps, d.newton_iterations, d.factorizations, k.steps, k.newton_iterations,
              k.factorizations, worst * 1e9);
  EXPECT_LT(worst, config.solver.time_atol_m);
  EXPECT_EQ(d.factorizations, d.newton_iterations);
  EXPECT_LT(4 * k.factorizations, d.factorizations);
  EXPECT_LE(k.newton_iterations, d.newton_iterations + d.steps / 10);
}

TEST(ShockSystem, StepJacobianMatchesFiniteDifferences) {
  test_support::ReferenceStepCase c(test_support::small_shock_case(24, 20));
  ShockSystem& system = c.system;
  ASSERT_GT(c.suspension.modes(), 5);
  ASSERT_GT(c.disk.modes(), 1);
  const Eigen::VectorXd x = test_support::perturbed_step_state(c.step, system, 7);
  const ShockSystemOutputs o = system.outputs(c.step.level().memory, x);
  ASSERT_GT(o.contact.max_asperity_pressure_Pa, 0.0);
  ASSERT_GT(o.contact.elements_in_contact, 0);
  JacobianCheckOptions options;
  options.relative_tolerance = 2e-5;
  const JacobianCheckResult r = check_jacobian(c.step, x, options);
  std::printf("step Jacobian FD check: %s\n", r.report().c_str());
  EXPECT_TRUE(r.passed()) << r.report();
}

// Newton stays quadratic in contact: a backward-Euler step of 2 us at 0.25 ms into a 300 G
// pulse from a slider at rest with its trailing edge 0.5 nm inside the disk (the system's rest
// state, so the asperity and impact loads of that attitude are its static loads), solved with a
// fresh factorization every iteration and no stopping test until rounding stops it. The step's
// solution is still in contact (impact and asperity loads on the slider, elastic elements
// pressed), and the convergence rate log(r_k+1 / r_k) / log(r_k / r_k-1) of the last full steps
// above the rounding level is 2 (2.01 here; 1.8 leaves room for the higher-order terms).
TEST(ShockSystem, NewtonConvergesQuadraticallyInContact) {
  const Config config = test_support::small_shock_case(24, 20);
  const AirBearingCase air(air_bearing_params(config));
  const HeadDiskContact contact(contact_params(config), air.reynolds);
  const ModalStructure suspension = suspension_modal_structure(suspension_model_params(config));
  const ModalStructure disk = disk_modal_structure(disk_structure_params(config));
  const ShockPulse pulse(ShockShape::kHalfSine, 300.0, 0.5e-3);
  ShockSystem system(air.reynolds, suspension, disk, pulse,
                     Eigen::VectorXd::Ones(air.reynolds.cells()),
                     attitude_from_nominal(air.reynolds, -0.5e-9, 150e-6, 2e-6), &contact);
  TransientStep step(system);
  const Eigen::VectorXd x0 = system.initial_state();
  const double c0 = 1.0 / 2e-6;
  step.set_level(test_support::step_level(system, 0.25e-3, c0, -c0 * system.storage(x0)));

  // Ten times the rounding level of the scaled residual near x0.
  const double floor = 10.0 * test_support::residual_rounding_level(step, x0);

  NewtonOptions options;
  options.linear_iteration = LinearIteration::kDirect;
  options.residual_tolerance = std::numeric_limits<double>::min();
  options.step_tolerance = 0.0;
  options.max_iterations = 10;
  NewtonSolver newton(options);
  newton.bind(step);
  // From the rest state with its pressures disturbed by up to 10 %, so that the nonlinear rows
  // keep residuals above the rounding level for three iterations (the first norm, 1.5e5, is the
  // modal rows' shock load: linear rows, which the first step solves exactly).
  Eigen::VectorXd x = x0;
  for (int c = 0; c < air.reynolds.cells(); ++c)
    x[system.layout().pressure + c] *= 1.0 + 0.1 * std::sin(0.7 * c);
  const NewtonSummary summary = newton.solve(x);
  const ShockSystemOutputs o = system.outputs(step.level().memory, x);
  std::printf("in contact: impact %.4e N, asperity %.4e N, %d elements pressed, penetration "
              "%.3f nm; scaled residual norms:",
              o.contact.impact_force_N, o.contact.asperity_force_N, o.contact.elements_in_contact,
              o.contact.max_penetration_m * 1e9);
  for (double v : summary.residual_norms) std::printf(" %.3e", v);
  std::printf(" (floor %.2e)\n", floor);
  EXPECT_GT(o.contact.impact_force_N, 0.0);
  EXPECT_GT(o.contact.asperity_force_N, 0.0);
  EXPECT_GT(o.contact.elements_in_contact, 0);
  const std::vector<double>& n = summary.residual_norms;
  const std::vector<double>& a = summary.step_fractions;
  double last_rate = 0.0;
  int rates = 0;
  // From the second step on: the first step's rate mixes in the linear rows' exact solve.
  for (std::size_t k = 2; k + 1 < n.size(); ++k)
    if (n[k + 1] > floor && n[k] < n[k - 1] && a[k - 1] == 1.0 && a[k] == 1.0) {
      last_rate = std::log(n[k + 1] / n[k]) / std::log(n[k] / n[k - 1]);
      std::printf("  rate log(r%zu/r%zu) / log(r%zu/r%zu) = %.3f\n", k + 1, k, k, k - 1,
                  last_rate);
      ++rates;
    }
  ASSERT_GT(rates, 0) << "no two full steps above the rounding level";
  EXPECT_GT(last_rate, 1.8);
  EXPECT_LE(*std::min_element(n.begin(), n.end()), floor);
}

// The suspension's contacts in the step: a dimple with a dashpot closed, inside its smoothing
// and open, and a limiter at the slider's leading edge engaged while the dimple is open. Without
// the head-disk contact, whose rows StepJacobianMatchesFiniteDifferences checks (it would
// triple this test's time under the sanitizers).
TEST(ShockSystem, StepJacobianWithSuspensionContactsMatchesFiniteDifferences) {
  Config config = test_support::small_shock_case(16, 14);
  config.suspension.dimple_restitution = 0.5;
  config.suspension.limiters = {{"tab", -0.4e-3, 0.1e-3, 50e-6, 2e4, 0.7}};
  test_support::ReferenceStepCase c(config);
  SuspensionContactsParams params = suspension_contacts_params(config);
  ASSERT_TRUE(params.dimple_separation);
  struct Case {
    const char* what;
    double dimple_closure_m, limiter_closure_m;
  };
  for (const Case& k : {Case{"dimple closed", 20e-9, -1e-6},
                        Case{"dimple at its kink", 0.03e-9, -1e-6},
                        Case{"dimple open, limiter engaged", -40e-9, 3e-9}}) {
    // The state first; the dimple's preload and the limiter's clearance then put their
    // closures where the case wants them (moving the modes instead would make the closures
    // small differences of micrometres, which the difference quotients cannot resolve).
    const SuspensionContacts probe = suspension_contacts(params, c.suspension);
    ASSERT_EQ(probe.size(), 2);
    Eigen::VectorXd x;
    {
      ShockSystem system(c.air_bearing.reynolds, c.suspension, c.disk, c.pulse,
                         Eigen::VectorXd::Ones(c.air_bearing.reynolds.cells()),
                         attitude_from_nominal(c.air_bearing.reynolds, 10e-9, 150e-6, 2e-6),
                         nullptr, &probe);
      TransientStep step(system);
      x = test_support::perturbed_step_state(step, system, 7);
      const ShockSystemLayout& l = system.layout();
      const int ns = c.suspension.modes();
      // Every suspension mode moved as in a shock, 0.3 um at its largest point (not a random
      // fraction of a nanometre): a difference step relative to q then resolves the contacts'
      // rows, whose tens of nanometres of closure a low mode changes by hundredths.
      const Eigen::VectorXd scale = system.unknown_scale();
      for (int i = 0; i < ns; ++i) {
        const double sign = i % 2 ? -1.0 : 1.0;
        x[l.suspension_q + i] = 300.0 * sign * scale[l.suspension_q + i];
        x[l.suspension_v + i] = -300.0 * sign * scale[l.suspension_v + i];
      }
      const auto closure = [&](int contact) {
        return probe.state(contact, x.segment(l.suspension_q, ns), x.segment(l.suspension_v, ns))
            .closure_m;
      };
      params.preload_N += params.dimple_stiffness_N_per_m * (k.dimple_closure_m - closure(0));
      params.limiters[0].clearance_m += closure(1) - k.limiter_closure_m;
    }
    const SuspensionContacts contacts = suspension_contacts(params, c.suspension);
    ShockSystem system(c.air_bearing.reynolds, c.suspension, c.disk, c.pulse,
                       Eigen::VectorXd::Ones(c.air_bearing.reynolds.cells()),
                       attitude_from_nominal(c.air_bearing.reynolds, 10e-9, 150e-6, 2e-6),
                       nullptr, &contacts);
    TransientStep step(system);
    test_support::perturbed_step_state(step, system, 7);  // the time level
    const ShockSystemOutputs o = system.outputs(step.level().memory, x);
    ASSERT_EQ(o.suspension_contacts.size(), 2u);
    EXPECT_NEAR(o.suspension_contacts[0].closure_m, k.dimple_closure_m, 1e-15) << k.what;
    EXPECT_NEAR(o.suspension_contacts[1].closure_m, k.limiter_closure_m, 1e-15) << k.what;
    JacobianCheckOptions options;
    options.relative_tolerance = 2e-5;
    const JacobianCheckResult r = check_jacobian(step, x, options);
    std::printf("step Jacobian FD check, %s: %s\n", k.what, r.report().c_str());
    EXPECT_TRUE(r.passed()) << k.what << ": " << r.report();
  }
}

TEST(ShockSystem, RestStateIsAnExactSolutionWithoutShock) {
  const Config config = test_support::small_shock_case(32, 28);
  const AirBearingCase ab(air_bearing_params(config));
  const HeadDiskContact contact(contact_params(config), ab.reynolds);
  const ModalStructure suspension = suspension_modal_structure(suspension_model_params(config));
  DiskStructureParams disk_params = disk_structure_params(config);
  disk_params.cutoff_Hz = 60e3;
  const ModalStructure disk = disk_modal_structure(disk_params);
  const ShockPulse pulse(ShockShape::kHalfSine, 0.0, 0.5e-3);
  const SteadyOptions so = steady_options(config);
  const SteadySolution steady =
      solve_flying_attitude(ab.reynolds, suspension_statics(config),
                            generic_start_attitude(ab.reynolds), so);
  ASSERT_TRUE(steady.converged) << steady.message;
  ShockSystem system(ab.reynolds, suspension, disk, pulse, steady.pressure, steady.attitude,
                     &contact);
  const Eigen::VectorXd x = system.initial_state();
  // The steady loads the system holds are the suspension's static loads to the steady
  // solve's tolerance.
  const SuspensionStatics st = suspension_statics(config);
  EXPECT_NEAR(system.static_loads()[0], st.gram_load_N, 1e-6 * st.gram_load_N);
  // A BDF time level whose history is that of a state at rest: dS/dt = c0 (S - S_rest).
  const double c0 = 1.0 / 1e-6;
  TransientStep step(system);
  step.set_level(test_support::step_level(system, 1e-4, c0, -c0 * system.storage(x)));
  Eigen::VectorXd r(system.size());
  step.evaluate(x, r, nullptr);
  const Eigen::VectorXd scaled = r.cwiseQuotient(system.residual_scale()).cwiseAbs();
  Eigen::Index worst = 0;
  const double norm = scaled.maxCoeff(&worst);
  // The steady solve's own tolerance (its residual rows are these Reynolds rows).
  EXPECT_LT(norm, so.newton.residual_tolerance)
      << "the state at rest must satisfy every row of a step; worst row " << worst;

  // The step control's cap on the magnitude the relative tolerance scales with: only the
  // relative attitude's (the gap's), angles through the slider's half length.
  EXPECT_TRUE(system.error_scale_cap().array().isInf().all());
  system.set_error_tolerance(1e-11, 1e-7);
  const Eigen::VectorXd cap = system.error_scale_cap();
  const int rel = system.layout().relative;
  const double half_length_m = 0.5 * ab.reynolds.slider().params().length_m;
  for (int i = 0; i < system.size(); ++i) {
    if (i == rel) EXPECT_DOUBLE_EQ(cap[i], 1e-7);
    else if (i == rel + 1 || i == rel + 2) EXPECT_DOUBLE_EQ(cap[i], 1e-7 / half_length_m);
    else EXPECT_TRUE(std::isinf(cap[i])) << "unknown " << i;
  }
  EXPECT_THROW(system.set_error_tolerance(1e-11, 0.0), std::invalid_argument);
  EXPECT_THROW(system.set_error_tolerance(1e-11, std::nan("")), std::invalid_argument);
}

// The default case at zero shock for 1 ms: the state stays put.
TEST(ShockRun, ZeroShockKeepsTheSteadyState) {
  Config config = default_config();
  config.shock.amplitude_G = 0.0;
  config.shock.duration_s = 1e-3;
  const ShockRunResult r = run_shock(shock_case(config), shock_run_options(config));
  ASSERT_TRUE(r.completed) << r.message;
  double fh_drift = 0.0, pitch_drift = 0.0;
  for (const ShockHistoryRow& row : r.history) {
    fh_drift = std::max(fh_drift, std::abs(row.nominal_fly_height_m -
                                           r.steady.nominal_fly_height_m));
    pitch_drift = std::max(pitch_drift, std::abs(row.relative.pitch_rad -
                                                 r.steady.attitude.pitch_rad));
  }
  std::printf("zero shock, 1 ms: %d steps, fly-height drift %.2e nm, pitch drift %.2e urad\n",
              r.summary.integration.steps, fh_drift * 1e9, pitch_drift * 1e6);
  EXPECT_LT(fh_drift, 0.01e-9);
  EXPECT_LT(pitch_drift, 0.1e-6);
}

// Fixed steps h, h/2, h/4 on a moderate shock: the nominal fly height and relative pitch at
// the end converge with order about 2, with BDF2 and with its blend with the trapezoidal rule.
// The blend's errors are smaller (its differences of FH and pitch between 4 and 2 us are 3.2
// and 2.7 times smaller than BDF2's), so it is measured from 4 us down: below 0.5 us both
// runs reach the floor that the Newton tolerance of every step leaves (about 1e-4 nm of fly
// height at Newton's former 1e-7; at 1e-4 the orders are 2.11 / 2.05 and 2.03 / 2.07).
void expect_time_step_convergence_order_two(double trapezoidal_weight, double h0) {
  Config config = test_support::small_shock_case(40, 36);
  config.suspension.mode_cutoff_Hz = 12e3;
  config.disk.mode_cutoff_Hz = 10e3;
  config.shock.amplitude_G = -100.0;
  config.shock.width_s = 0.2e-3;
  config.shock.duration_s = 0.25e-3;
  std::vector<double> fh, pitch;
  for (double h : {h0, h0 / 2, h0 / 4}) {
    ShockRunOptions options = shock_run_options(config);
    options.integrator = fixed_step_options(h, h / 64, trapezoidal_weight);
    const ShockRunResult r = run_shock(shock_case(config), options);
    ASSERT_TRUE(r.completed) << r.message;
    fh.push_back(r.history.back().nominal_fly_height_m);
    pitch.push_back(r.history.back().relative.pitch_rad);
  }
  const double p_fh = std::log2(std::abs(fh[0] - fh[1]) / std::abs(fh[1] - fh[2]));
  const double p_pitch =
      std::log2(std::abs(pitch[0] - pitch[1]) / std::abs(pitch[1] - pitch[2]));
  std::printf("-100 G, 0.2 ms, trapezoidal weight %.1f: nominal FH %.6f %.6f %.6f nm (order "
              "%.2f), pitch %.5f %.5f %.5f urad (order %.2f)\n",
              trapezoidal_weight, fh[0] * 1e9, fh[1] * 1e9, fh[2] * 1e9, p_fh, pitch[0] * 1e6,
              pitch[1] * 1e6, pitch[2] * 1e6, p_pitch);
  EXPECT_NEAR(p_fh, 2.0, 0.3);
  EXPECT_NEAR(p_pitch, 2.0, 0.3);
}

TEST(ShockRun, TimeStepConvergenceOrderIsAboutTwo) {
  expect_time_step_convergence_order_two(0.0, 2e-6);
}

TEST(ShockRun, TimeStepConvergenceOrderIsAboutTwoWithTheTrapezoidalBlend) {
  expect_time_step_convergence_order_two(0.5, 4e-6);
}

// The shock run (+200 G on 40 x 36 cells, 0.8 ms) with the trapezoidal blend (weight 1/2) at
// the default tolerances is closer to a BDF2 run at 1/100 of them than BDF2 at the default
// tolerances is, in fewer steps: the smaller error constant on the whole system (the Reynolds
// rows' squeeze term, the structures, the error estimate with the past rate).
TEST(ShockRun, TrapezoidalBlendIsCloserToTheTightRunInFewerSteps) {
  Config config = test_support::small_shock_case(40, 36);
  config.shock.duration_s = 0.8e-3;
  const ShockRunResult bdf2 = run_shock(shock_case(config), shock_run_options(config));
  config.solver.trapezoidal_weight = 0.5;
  const ShockRunResult blend = run_shock(shock_case(config), shock_run_options(config));
  config.solver.trapezoidal_weight = 0.0;
  config.solver.time_rtol /= 100.0;
  config.solver.time_atol_m /= 100.0;
  const ShockRunResult tight = run_shock(shock_case(config), shock_run_options(config));
  ASSERT_TRUE(bdf2.completed) << bdf2.message;
  ASSERT_TRUE(blend.completed) << blend.message;
  ASSERT_TRUE(tight.completed) << tight.message;
  const auto worst = [&](const ShockRunResult& r) {
    double w = 0.0;
    for (const ShockHistoryRow& row : r.history)
      w = std::max(w, std::abs(row.nominal_fly_height_m -
                               fly_height_at(tight.history, row.time_s)));
    return w;
  };
  const double e_bdf2 = worst(bdf2), e_blend = worst(blend);
  const int s_bdf2 = bdf2.summary.integration.steps, s_blend = blend.summary.integration.steps;
  std::printf("+200 G, 0.8 ms, from the 1/100 run: BDF2 %.4f nm in %d steps, blend 1/2 %.4f nm "
              "in %d steps (the 1/100 run %d steps)\n",
              e_bdf2 * 1e9, s_bdf2, e_blend * 1e9, s_blend, tight.summary.integration.steps);
  EXPECT_LT(e_blend, e_bdf2);
  EXPECT_LT(s_blend, s_bdf2);
}

}  // namespace
}  // namespace opshock


namespace opshock {
namespace {

// The linear limit: a 1 G shock's relative attitude from the full nonlinear run against the
// linearized system built independently here: the structures' modes coupled at the slider and
// the disk plane by the linearized Reynolds equation about the steady state (its stiffness,
// squeeze and compressibility terms, i.e. the air bearing's frequency-dependent stiffness and
// damping), y = (dP, Q, V):
//   M_PP dP' + M_Pr phi V + J_PP dP + J_Pr phi Q = 0,   Q' = V,
//   V' = -2 zeta omega V - omega^2 Q + Gamma a(t) + phi' (L_P dP + L_r phi Q),
// phi the modes' relative attitude (suspension at the slider minus disk at the plane), J and L
// the steady Jacobian and load derivatives, M the time term's d(PH) derivatives. Integrated by
// the trapezoidal rule with a fixed step and a sparse LU (no BDF2, no Newton).
TEST(ShockRun, OneGShockMatchesTheLinearizedSystem) {
  Config config = test_support::small_shock_case(40, 36);
  config.suspension.mode_cutoff_Hz = 20e3;
  config.disk.mode_cutoff_Hz = 30e3;
  config.shock.amplitude_G = 1.0;
  config.shock.duration_s = 1.5e-3;
  config.solver.time_atol_m = 1e-14;
  config.solver.time_rtol = 1e-6;
  const ShockRunResult run = run_shock(shock_case(config), shock_run_options(config));
  ASSERT_TRUE(run.completed) << run.message;

  const AirBearingCase ab(air_bearing_params(config));
  const ReynoldsModel& reynolds = ab.reynolds;
  const int n = reynolds.cells();
  const Attitude a0 = run.steady.attitude;
  Eigen::VectorXd x0(n + 3);
  x0.head(n) = run.steady.pressure;
  x0.tail<3>() << a0.z_m, a0.pitch_rad, a0.roll_rad;
  const ReynoldsModel::Offsets at{0, n};
  const JacobianEntries entries = reynolds.jacobian_entries(at);
  std::vector<double> steady_values, timed_values;
  Eigen::VectorXd rows(n + 3);
  reynolds.evaluate(x0, at, nullptr, rows, &steady_values);
  const Eigen::VectorXd zero_history = Eigen::VectorXd::Zero(n);
  const ReynoldsTimeTerm unit_time{1.0, &zero_history};
  reynolds.evaluate(x0, at, &unit_time, rows, &timed_values);
  AirBearingLoadJacobian dl;
  reynolds.loads(x0, at, &dl);

  const ModalStructure sus = suspension_modal_structure(suspension_model_params(config));
  DiskStructureParams disk_params = disk_structure_params(config);
  disk_params.cutoff_Hz = 30e3;
  const ModalStructure disk = disk_modal_structure(disk_params);
  const int ns = sus.modes(), nd = disk.modes(), m = ns + nd;
  Eigen::MatrixXd phi(3, m);
  const std::string slider_points[3] = {"slider_z", "slider_pitch", "slider_roll"};
  const std::string plane_points[3] = {"plane_z", "plane_pitch", "plane_roll"};
  for (int k = 0; k < 3; ++k) {
    phi.block(k, 0, 1, ns) = sus.point_values().row(sus.point_index(slider_points[k]));
    phi.block(k, ns, 1, nd) = -disk.point_values().row(disk.point_index(plane_points[k]));
  }
  Eigen::VectorXd omega(m), zeta(m), gamma(m);
  for (int i = 0; i < m; ++i) {
    const ModalStructureMode& mode = i < ns ? sus.mode(i) : disk.mode(i - ns);
    omega[i] = mode.omega_rad_per_s;
    zeta[i] = mode.damping_ratio;
    gamma[i] = mode.participation;
  }

  // E y' = A y + b a(t), sizes n + 2m.
  const int size = n + 2 * m;
  std::vector<Eigen::Triplet<double>> e_t, a_t;
  const Eigen::MatrixXd lr_phi = dl.d_attitude * phi;  // 3 x m
  Eigen::MatrixXd jpr(n, 3), mpr(n, 3);
  jpr.setZero();
  mpr.setZero();
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const auto [row, col] = entries[k];
    const double j = steady_values[k], mass = timed_values[k] - steady_values[k];
    if (col < n) {
      a_t.emplace_back(row, col, -j);
      if (mass != 0.0) e_t.emplace_back(row, col, mass);
    } else {
      jpr(row, col - n) += j;
      mpr(row, col - n) += mass;
    }
  }
  const Eigen::MatrixXd jpr_phi = jpr * phi, mpr_phi = mpr * phi;  // n x m
  for (int row = 0; row < n; ++row)
    for (int i = 0; i < m; ++i) {
      a_t.emplace_back(row, n + i, -jpr_phi(row, i));      // Q
      a_t.emplace_back(row, n + m + i, -mpr_phi(row, i));  // V (the M_Pr phi Q' term)
    }
  const Eigen::MatrixXd coupling_p = phi.transpose() * dl.d_pressure;  // m x n
  const Eigen::MatrixXd coupling_q = phi.transpose() * lr_phi;          // m x m
  for (int i = 0; i < m; ++i) {
    e_t.emplace_back(n + i, n + i, 1.0);
    e_t.emplace_back(n + m + i, n + m + i, 1.0);
    a_t.emplace_back(n + i, n + m + i, 1.0);
    a_t.emplace_back(n + m + i, n + m + i, -2.0 * zeta[i] * omega[i]);
    a_t.emplace_back(n + m + i, n + i, -omega[i] * omega[i]);
    for (int j = 0; j < m; ++j) a_t.emplace_back(n + m + i, n + j, coupling_q(i, j));
    for (int c = 0; c < n; ++c) a_t.emplace_back(n + m + i, c, coupling_p(i, c));
  }
  Eigen::SparseMatrix<double> e(size, size), a(size, size);
  e.setFromTriplets(e_t.begin(), e_t.end());
  a.setFromTriplets(a_t.begin(), a_t.end());
  Eigen::VectorXd b = Eigen::VectorXd::Zero(size);
  b.segment(n + m, m) = gamma;

  const double h = 0.5e-6;
  const Eigen::SparseMatrix<double> left = e - 0.5 * h * a, right = e + 0.5 * h * a;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(left);
  ASSERT_EQ(lu.info(), Eigen::Success);
  const ShockPulse pulse = shock_pulse(config);
  std::vector<double> times{0.0}, linear_z{0.0};
  Eigen::VectorXd y = Eigen::VectorXd::Zero(size);
  for (int k = 0; (k + 1) * h <= config.shock.duration_s + 1e-15; ++k) {
    const double t0 = k * h, t1 = (k + 1) * h;
    const Eigen::VectorXd rhs =
        right * y + 0.5 * h * b * (pulse.acceleration_m_per_s2(t0) + pulse.acceleration_m_per_s2(t1));
    y = lu.solve(rhs);
    times.push_back(t1);
    linear_z.push_back((phi * y.segment(n, m))[0]);
  }
  // Compare at the run's accepted times (linear interpolation of the fine linear history).
  double max_linear = 0.0, max_difference = 0.0;
  for (const ShockHistoryRow& row : run.history) {
    const double f = row.time_s / h;
    const std::size_t k = std::min(static_cast<std::size_t>(f), times.size() - 2);
    const double w = f - static_cast<double>(k);
    const double lin = (1 - w) * linear_z[k] + w * linear_z[k + 1];
    max_linear = std::max(max_linear, std::abs(lin));
    max_difference = std::max(max_difference, std::abs(row.relative.z_m - a0.z_m - lin));
  }
  std::printf("1 G: relative z response peak %.4e nm, largest difference full - linear %.3e nm "
              "(%.2f%% of the peak), %zu run steps\n",
              max_linear * 1e9, max_difference * 1e9, 100 * max_difference / max_linear,
              run.history.size());
  EXPECT_GT(max_linear, 1e-13);
  EXPECT_LT(max_difference, 0.02 * max_linear);
}

}  // namespace
}  // namespace opshock
