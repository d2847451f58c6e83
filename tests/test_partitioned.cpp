// The partitioned coupling scheme (solvers/partitioned_step_solver.hpp, the reference study's
// figure 10) on the shock step system: the subsystem views' Jacobians against finite
// differences and against the full Jacobian's blocks, one step's partitioned iteration against
// the monolithic solve of the same step, and a short moderate shock run with both couplings.

#include "core/config.hpp"
#include "core/jacobian_check.hpp"
#include "models/shock_system.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/history_difference.hpp"
#include "solvers/analysis/shock_partition.hpp"
#include "solvers/analysis/shock_run.hpp"
#include "solvers/analysis/structure_builders.hpp"
#include "solvers/bdf2_integrator.hpp"
#include "solvers/partitioned_step_solver.hpp"
#include "solvers/subsystem_view.hpp"
#include "support/shock_case.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

namespace opshock {
namespace {

// The models of a configuration and its shock step system about the steady flying state.
struct StepCase {
  explicit StepCase(const Config& c, double shock_G)
      : config(c),
        air_bearing(air_bearing_params(config)),
        contact(contact_params(config), air_bearing.reynolds),
        suspension(suspension_modal_structure(suspension_model_params(config))),
        disk(disk_modal_structure(disk_structure_params(config))),
        pulse(ShockShape::kHalfSine, shock_G, config.shock.width_s) {
    const SteadyOptions so = steady_options(config);
    steady = solve_flying_attitude(
        air_bearing.reynolds, suspension_statics(config),
        generic_start_attitude(air_bearing.reynolds), so, &contact);
    system = std::make_unique<ShockSystem>(air_bearing.reynolds, suspension, disk, pulse,
                                           steady.pressure, steady.attitude, &contact);
  }
  // The step options of the shock run.
  NewtonOptions step_newton_options() const { return shock_run_options(config).step_newton; }
  Config config;
  AirBearingCase air_bearing;
  HeadDiskContact contact;
  ModalStructure suspension, disk;
  ShockPulse pulse;
  SteadySolution steady;
  std::unique_ptr<ShockSystem> system;
};

TEST(SubsystemView, JacobiansMatchFiniteDifferencesAndTheFullBlocks) {
  test_support::ReferenceStepCase c(test_support::small_shock_case(24, 20));
  ShockSystem& system = c.system;
  // A state away from equilibrium (as the step system's own check): every block perturbed,
  // the trailing edge penetrating, approaching the disk, inside the pulse, a BDF time level.
  TransientStep& step = c.step;
  const Eigen::VectorXd x = test_support::perturbed_step_state(step, system, 11);
  ASSERT_GT(system.outputs(step.level().memory, x).contact.elements_in_contact, 0);

  const Partition partition = air_bearing_structure_partition(system);
  CscMatrix full = build_jacobian_pattern(step);
  Eigen::VectorXd r_full(system.size());
  step.evaluate(x, r_full, &full);
  const Eigen::MatrixXd full_dense = full.to_dense();

  for (const std::vector<int>* block : {&partition.first, &partition.second}) {
    SubsystemView view(step, *block);
    view.set_frozen_state(x);
    const Eigen::VectorXd xv = view.gather(x);
    JacobianCheckOptions options;
    options.relative_tolerance = 2e-5;  // as the whole step Jacobian's check
    const JacobianCheckResult check = check_jacobian(view, xv, options);
    std::printf("view of %zu unknowns (border %d): %s\n", block->size(),
                view.dense_border_size(), check.report().c_str());
    EXPECT_TRUE(check.passed()) << check.report();

    // The view's residual and Jacobian are exactly the full system's rows and columns.
    CscMatrix jv = build_jacobian_pattern(view);
    Eigen::VectorXd rv(view.size());
    view.evaluate(xv, rv, &jv);
    const Eigen::MatrixXd jd = jv.to_dense();
    const auto full_index = [&](int i) { return (*block)[static_cast<std::size_t>(i)]; };
    double max_difference = 0.0;
    for (int i = 0; i < view.size(); ++i) {
      EXPECT_EQ(rv[i], r_full[full_index(i)]);
      for (int j = 0; j < view.size(); ++j)
        max_difference = std::max(max_difference,
                                  std::abs(jd(i, j) - full_dense(full_index(i), full_index(j))));
    }
    EXPECT_EQ(max_difference, 0.0);
  }
}

// One backward-Euler step from a moving state inside the pulse (the monolithic run's state at
// 0.2 ms): the partitioned iteration ends where the monolithic Newton solve of the same step
// does, for steps its contraction allows.
TEST(PartitionedStepSolver, ConvergesToTheMonolithicStep) {
  Config config = test_support::small_shock_case(32, 28);
  // Both solves' own error far below the partition tolerance (the loads rows at the default
  // 1e-4 would allow 1.5 uN, a third of the load bound below): the comparison is of the
  // fixed points.
  config.solver.time_step_residual_tolerance = 1e-7;
  StepCase sc(config, 200.0);
  ASSERT_TRUE(sc.steady.converged) << sc.steady.message;
  ShockSystem& system = *sc.system;
  const ShockSystemLayout& l = system.layout();
  const NewtonOptions newton_options = sc.step_newton_options();
  const PartitionedOptions partitioned = partitioned_options(config);
  const double half_length_m = 0.5 * sc.air_bearing.reynolds.slider().params().length_m;
  const int cells = sc.air_bearing.reynolds.cells();

  TransientStep step(system);
  NewtonSolver monolithic(newton_options);
  monolithic.bind(step);
  Eigen::VectorXd moving = system.initial_state();
  Bdf2Options bdf2;
  bdf2.initial_step_s = 1e-7;
  const double t0 = 0.2e-3;
  const Bdf2Summary run = Bdf2Integrator(step, monolithic, bdf2)
                              .integrate(0.0, t0, moving, sc.pulse.breakpoints_s(), nullptr);
  ASSERT_TRUE(run.completed) << run.message;

  PartitionedStepSolver solver(step, air_bearing_structure_partition(system), newton_options,
                               partitioned);
  for (double h : {0.3e-6, 0.4e-6}) {
    const double c0 = 1.0 / h;
    step.set_level(test_support::step_level(system, t0 + h, c0, -c0 * system.storage(moving)));
    Eigen::VectorXd x_mono = moving, x_part = moving;
    const NewtonSummary m = monolithic.solve(x_mono);
    ASSERT_TRUE(m.converged()) << m.report();
    const StepSolveSummary p = solver.solve(x_part);
    ASSERT_TRUE(p.converged()) << p.newton.message;
    const std::vector<double>& c = p.interface_changes_m;
    // The contraction rate: the geometric mean over the iterations after the first.
    const double rate =
        c.size() >= 3 ? std::pow(c.back() / c[1], 1.0 / double(c.size() - 2)) : 0.0;
    // The attitude difference in metres (angles through the slider's half length).
    double attitude_difference_m = 0.0, moved_m = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double length = k == 0 ? 1.0 : half_length_m;
      const int i = l.relative + k;
      attitude_difference_m =
          std::max(attitude_difference_m, std::abs(x_part[i] - x_mono[i]) * length);
      moved_m = std::max(moved_m, std::abs(x_mono[i] - moving[i]) * length);
    }
    const double pressure_difference =
        (x_part.head(cells) - x_mono.head(cells)).lpNorm<Eigen::Infinity>();
    const double load_difference_N = std::abs(x_part[l.loads] - x_mono[l.loads]);
    std::printf("h = %.1e s: monolithic %d Newton iterations, %d solves; partitioned %d "
                "iterations (contraction %.3f), %d Newton iterations, %d solves; the step moves "
                "r by %.3e m; partitioned - monolithic: |dr| %.2e m, |dP| %.2e, |df_z| %.2e N\n",
                h, m.iterations, m.linear_solves, p.partition_iterations, rate,
                p.newton.iterations, p.newton.linear_solves, moved_m, attitude_difference_m,
                pressure_difference, load_difference_N);
    // The iteration stops when an iteration moves r by less than the tolerance; with a
    // contraction rate rho the distance left to the fixed point is rho / (1 - rho) times that
    // (rho < 0.5: at most the tolerance), and the monolithic solve's own error (its residual
    // tolerance on rows scaled by a nanometre) is far below.
    ASSERT_GE(c.size(), 3u) << "the step must need a few partition iterations";
    ASSERT_LT(rate, 0.5);
    EXPECT_LT(attitude_difference_m, 2.0 * partitioned.tolerance_m);
    // Pressures and loads carry that attitude difference through the air bearing: dP ~ P dh / h
    // (P ~ 1-10, h ~ 10 nm) and df ~ k dh (k ~ 2e6 N/m).
    const double dh_m = 2.0 * partitioned.tolerance_m;
    EXPECT_LT(pressure_difference, 10.0 * dh_m / 10e-9);
    EXPECT_LT(load_difference_N, 2e6 * dh_m);
  }
  // A step the monolithic run takes at this point (its error control's choice) is beyond the
  // iteration's contraction: printed, as the finding that limits the partitioned run's steps.
  const double h = 2e-6;
  step.set_level(test_support::step_level(system, t0 + h, 1.0 / h, -system.storage(moving) / h));
  Eigen::VectorXd x_part = moving;
  const StepSolveSummary p = solver.solve(x_part);
  std::printf("h = %.1e s: partitioned %s after %d iterations; interface changes (m):", h,
              p.converged() ? "converged" : "failed", p.partition_iterations);
  for (double c : p.interface_changes_m) std::printf(" %.2e", c);
  std::printf("\n");
}

// A moderate negative shock on a small grid (a short pulse and the low modes, as the order
// test of tests/test_shock_run.cpp, so the partitioned run's small steps stay affordable), both
// couplings at the same tolerances, and a monolithic reference at 1/100 of them.
TEST(PartitionedShockRun, ModerateShockAgreesWithTheMonolithicRun) {
  Config config = test_support::small_shock_case(32, 28);
  config.suspension.mode_cutoff_Hz = 12e3;
  config.disk.mode_cutoff_Hz = 10e3;
  config.shock.amplitude_G = -100.0;
  config.shock.width_s = 0.2e-3;
  config.shock.duration_s = 0.25e-3;
  const ShockRunResult mono = run_shock(shock_case(config), shock_run_options(config));
  ASSERT_TRUE(mono.completed) << mono.message;
  Config tight = config;
  tight.solver.time_atol_m /= 100.0;
  tight.solver.time_rtol /= 100.0;
  const ShockRunResult reference = run_shock(shock_case(tight), shock_run_options(tight));
  ASSERT_TRUE(reference.completed) << reference.message;
  config.solver.coupling = CouplingScheme::kPartitioned;
  const ShockRunResult part = run_shock(shock_case(config), shock_run_options(config));
  ASSERT_TRUE(part.completed) << part.message;
  EXPECT_EQ(part.summary.coupling, CouplingScheme::kPartitioned);
  EXPECT_EQ(mono.summary.partition_iterations, 0);

  const auto difference_m = [](const ShockRunResult& a, const ShockRunResult& b) {
    return std::max(max_fly_height_difference_m(a.history, b.history),
                    max_fly_height_difference_m(b.history, a.history));
  };
  const double part_mono_m = difference_m(part, mono);
  const double part_reference_m = difference_m(part, reference);
  const double mono_reference_m = difference_m(mono, reference);
  const Bdf2Summary& mi = mono.summary.integration;
  const Bdf2Summary& pi = part.summary.integration;
  const int part_attempts = pi.steps + pi.rejected();
  std::printf("-100 G, 0.2 ms pulse, 0.25 ms, 32 x 28: monolithic %d steps (%d rejected), "
              "%.2f Newton iterations and %.2f solves per step, %.2f s; partitioned %d steps (%d "
              "rejected, %d of them by the partition iteration), %.2f partition iterations per "
              "attempt, %.2f Newton iterations and %.2f solves per step, %.2f s; max |dFH| "
              "partitioned - monolithic %.4f nm, partitioned - reference %.4f nm, monolithic - "
              "reference %.4f nm (reference: %d steps)\n",
              mi.steps, mi.rejected(), double(mi.newton_iterations) / mi.steps,
              double(mi.linear_solves) / mi.steps, mono.summary.wall_time_s, pi.steps,
              pi.rejected(), pi.rejected_newton,
              double(part.summary.partition_iterations) / part_attempts,
              double(pi.newton_iterations) / pi.steps, double(pi.linear_solves) / pi.steps,
              part.summary.wall_time_s, part_mono_m * 1e9, part_reference_m * 1e9,
              mono_reference_m * 1e9, reference.summary.integration.steps);
  // The partitioned run's steps are held far below what its error control allows (by the
  // iteration's contraction), so its time error is small; what it carries is the partition
  // iteration's: each step stops up to rho / (1 - rho) tol <= tol (rho < 0.5) short of the
  // coupled solution, over ~500 steps (measured 1.9e-11 m from the reference, the monolithic
  // run 0.3e-11 m; the bound of 500 tol in a row, 5e-10 m, is far from reached).
  const double agreement_m = 5.0 * config.solver.time_atol_m;
  EXPECT_LT(part_reference_m, agreement_m);
  // So at equal tolerances the two histories agree to that plus the monolithic run's error.
  EXPECT_LT(part_mono_m, agreement_m + mono_reference_m);
}

}  // namespace
}  // namespace opshock
