// The steady flying attitude of the default femto slider and the solver behind it: it flies
// like a femto slider in force balance, its Newton converges quadratically, the grid
// convergence of fly height, pitch and load is measured, the 2-D solver tends to the 1-D
// plane slider as the width grows, and the air-bearing stiffness has the physical signs and
// matches finite differences of fixed-attitude solves; with the head-disk contact, 3 gf (beyond
// the air bearing's capacity clear of the disk) settles partly on the asperities and the
// default case is unchanged. (The skew x gram-load sweep and the finest grid are in
// test_flying_attitude_long.cpp.)

#include "core/nonlinear_system.hpp"
#include "models/head_disk_contact.hpp"
#include "models/steady_air_bearing_system.hpp"
#include "solvers/newton_solver.hpp"
#include "support/flying_case.hpp"
#include "support/plane_slider.hpp"
#include "support/plane_slider_fv.hpp"
#include "support/rounding_level.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace opshock {
namespace {

using test_support::default_case_on_grid;
using test_support::observed_order;

// Flying solves of the default case from the generic start, one per grid, shared by the
// tests of this file (computed on first use).
const test_support::FlyingRun& flight_on(int nx, int ny) {
  static std::map<std::pair<int, int>, test_support::FlyingRun> runs;
  auto it = runs.find({nx, ny});
  if (it == runs.end())
    it = runs.emplace(std::make_pair(nx, ny), test_support::fly(default_case_on_grid(nx, ny)))
             .first;
  return it->second;
}
const test_support::FlyingRun& default_flight() {
  const Config c = default_config();
  return flight_on(c.grid.nx, c.grid.ny);
}

// --------------------------------------------------------------------------------------
// 1. The default case flies like a femto slider.
// --------------------------------------------------------------------------------------

TEST(FlyingAttitude, DefaultCaseFliesLikeAFemtoSlider) {
  const Config config = default_config();
  const test_support::FlyingRun& run = default_flight();
  const SteadySolution& s = run.solution;
  std::printf("default case %d x %d: %.3f s, %d Newton iterations in %zu solves, %d "
              "continuation stages\n",
              config.grid.nx, config.grid.ny, run.seconds, s.newton_iterations, s.solves.size(),
              s.continuation_stages);
  std::printf("  nominal fly height %.4f nm, min %.4f nm at (%.4f, %.4f) mm, pitch %.3f urad, "
              "roll %.4f urad\n",
              s.nominal_fly_height_m * 1e9, s.min_gap.gap_m * 1e9, s.min_gap.x_m * 1e3,
              s.min_gap.y_m * 1e3, s.attitude.pitch_rad * 1e6, s.attitude.roll_rad * 1e6);
  std::printf("  force %.6e N (positive %.6e, negative %.6e), pitch moment %.4e N m, roll "
              "moment %.4e N m\n",
              s.loads.force_N, s.loads.positive_force_N, s.loads.negative_force_N,
              s.loads.pitch_moment_Nm, s.loads.roll_moment_Nm);
  ASSERT_TRUE(s.converged) << s.message;

  // The femto-slider window.
  EXPECT_GE(s.nominal_fly_height_m, 8e-9);
  EXPECT_LE(s.nominal_fly_height_m, 12e-9);
  EXPECT_GE(s.attitude.pitch_rad, 50e-6);
  EXPECT_LE(s.attitude.pitch_rad, 250e-6);
  // A clear suction force: more than a tenth of the gram load.
  const SuspensionStatics susp = suspension_statics(config);
  EXPECT_LT(s.loads.negative_force_N, -0.1 * susp.gram_load_N);
  // The positive and negative parts make up the total (sums of the same cell terms: a few
  // ulps of the positive part, 1e-12 of it is far above that).
  EXPECT_NEAR(s.loads.positive_force_N + s.loads.negative_force_N, s.loads.force_N,
              1e-12 * s.loads.positive_force_N);

  // Force balance to the Newton tolerance: the force row's residual F - W is scaled by W, so
  // a solve converged on the residual criterion has |F - W| <= tol W. (A solve stopped by
  // the step criterion is at the round-off floor, below that too.)
  const double tol = config.solver.newton_residual_tolerance;
  EXPECT_LE(std::abs(s.loads.force_N - susp.gram_load_N), tol * susp.gram_load_N)
      << "F " << s.loads.force_N << " N, W " << susp.gram_load_N << " N";
  // The moment rows, scaled by W L: the air-bearing moments against the suspension's.
  const double l = config.slider.length_m;
  const double pitch_balance = s.loads.pitch_moment_Nm + susp.gram_load_N * susp.load_offset_x_m -
                               susp.pitch_stiffness_Nm_per_rad *
                                   (s.attitude.pitch_rad - susp.pitch_static_attitude_rad);
  const double roll_balance = s.loads.roll_moment_Nm - susp.gram_load_N * susp.load_offset_y_m -
                              susp.roll_stiffness_Nm_per_rad *
                                  (s.attitude.roll_rad - susp.roll_static_attitude_rad);
  EXPECT_LE(std::abs(pitch_balance), tol * susp.gram_load_N * l);
  EXPECT_LE(std::abs(roll_balance), tol * susp.gram_load_N * l);

  // The minimum over the grid's nodes is no higher than the gap at the nominal point (the
  // trailing edge's centre, a node of the default grid), and the slider flies clear of the
  // disk.
  EXPECT_LE(s.min_gap.gap_m, s.nominal_fly_height_m);
  EXPECT_GT(s.min_gap.gap_m, 0.0);
}

// --------------------------------------------------------------------------------------
// 2. Quadratic convergence of the flying-attitude Newton.
// --------------------------------------------------------------------------------------

// Convergence rates log(r_{k+1} / r_k) / log(r_k / r_{k-1}) of the triples made by two full
// (undamped) Newton steps whose newest residual is above `floor`.
struct Rate {
  int k;
  double rate;
};
std::vector<Rate> convergence_rates(const NewtonSummary& summary, double floor) {
  const std::vector<double>& r = summary.residual_norms;
  const std::vector<double>& a = summary.step_fractions;  // a[k]: the step from x_k to x_k+1
  std::vector<Rate> out;
  for (std::size_t k = 1; k + 1 < r.size(); ++k)
    if (r[k + 1] > floor && r[k] < r[k - 1] && a[k - 1] == 1.0 && a[k] == 1.0)
      out.push_back({static_cast<int>(k), std::log(r[k + 1] / r[k]) / std::log(r[k] / r[k - 1])});
  return out;
}

// Prints a Newton history and its rates; returns the rates.
std::vector<Rate> print_history(const char* what, const NewtonSummary& summary, double floor) {
  std::printf("%s (%s): scaled residual norms:", what, to_string(summary.status).c_str());
  for (double v : summary.residual_norms) std::printf(" %.3e", v);
  std::printf("\n  step fractions:");
  for (double a : summary.step_fractions) std::printf(" %.3g", a);
  std::printf("\n  residuals below %.2e (10 x the rounding level) are left out\n", floor);
  const std::vector<Rate> rates = convergence_rates(summary, floor);
  for (const Rate& rt : rates)
    std::printf("  rate log(r%d/r%d) / log(r%d/r%d) = %.3f\n", rt.k + 1, rt.k, rt.k, rt.k - 1,
                rt.rate);
  return rates;
}

// Quadratic convergence: the rate tends to 2 (and exceeds it before the asymptotic range);
// 1.8 leaves 10 % for the higher-order terms at the last triple above round-off.
constexpr double kMinQuadraticRate = 1.8;
// A residual within this factor of the rounding level says nothing about the rate.
constexpr double kRoundingMargin = 10.0;

TEST(FlyingAttitude, NewtonConvergesQuadraticallyNearTheFlyingAttitude) {
  const Config config = default_config();
  const AirBearingCase c(air_bearing_params(config));
  const SuspensionStatics susp = suspension_statics(config);
  const SteadyOptions options = steady_options(config);
  const SteadySolution& s = default_flight().solution;
  ASSERT_TRUE(s.converged) << s.message;

  SteadyAirBearingSystem system(c.reynolds, AttitudeMode::kFlying, s.attitude, susp);
  Eigen::VectorXd solution = system.initial_guess(s.attitude);
  solution.head(c.reynolds.cells()) = s.pressure;
  const double floor = kRoundingMargin * test_support::residual_rounding_level(system, solution);

  // (a) The coupled solve from the generic start, as solve_flying_attitude ran it.
  const std::vector<Rate> from_generic =
      print_history("from the generic start, solve_flying_attitude's coupled solve",
                    s.solves.back(), floor);
  ASSERT_FALSE(from_generic.empty()) << "no two full steps above the rounding level";
  EXPECT_GT(from_generic.back().rate, kMinQuadraticRate);

  // (b) A start near the solution: nominal fly height +2 nm, pitch +20 urad, roll +2 urad,
  // its pressure the converged fixed-attitude field there. Newton runs until rounding stops
  // it (no residual or step criterion), so the whole quadratic range is seen.
  const Attitude start = attitude_from_nominal(c.reynolds, s.nominal_fly_height_m + 2e-9,
                                               s.attitude.pitch_rad + 20e-6,
                                               s.attitude.roll_rad + 2e-6);
  const SteadySolution fixed = solve_fixed_attitude(c.reynolds, start, options);
  ASSERT_TRUE(fixed.converged) << fixed.message;
  Eigen::VectorXd x = system.initial_guess(start);
  x.head(c.reynolds.cells()) = fixed.pressure;
  NewtonOptions no = options.newton;
  no.residual_tolerance = std::numeric_limits<double>::min();
  no.step_tolerance = 0.0;
  no.max_iterations = 12;
  NewtonSolver newton(no);
  newton.bind(system);
  const NewtonSummary summary = newton.solve(x);
  const std::vector<Rate> from_near =
      print_history("from a start near the solution", summary, floor);
  ASSERT_FALSE(from_near.empty()) << "no two full steps above the rounding level";
  EXPECT_GT(from_near.back().rate, kMinQuadraticRate);
  // At the rounding level: the residual fell to within kRoundingMargin of it.
  EXPECT_LE(*std::min_element(summary.residual_norms.begin(), summary.residual_norms.end()),
            floor);
  // And to the attitude solve_flying_attitude found, within what its tolerance leaves: the
  // residual 1e-8 times the scales over the stiffness, far below 1e-3 of 1 nm, 1 urad.
  const Attitude a = system.attitude(x);
  EXPECT_NEAR(a.z_m, s.attitude.z_m, 1e-12);
  EXPECT_NEAR(a.pitch_rad, s.attitude.pitch_rad, 1e-9);
  EXPECT_NEAR(a.roll_rad, s.attitude.roll_rad, 1e-9);
}

// --------------------------------------------------------------------------------------
// 4. Grid convergence of the default case (the 256 x 224 grid: the long tests).
// --------------------------------------------------------------------------------------

TEST(FlyingAttitude, GridConvergenceOfFlyHeightPitchAndLoad) {
  const int grids[3][2] = {{32, 28}, {64, 56}, {128, 112}};
  std::vector<double> fh, pitch;
  for (const auto& g : grids) {
    const test_support::FlyingRun& run = flight_on(g[0], g[1]);
    ASSERT_TRUE(run.solution.converged) << g[0] << " x " << g[1] << ": " << run.solution.message;
    fh.push_back(run.solution.nominal_fly_height_m);
    pitch.push_back(run.solution.attitude.pitch_rad);
    std::printf("grid %4d x %4d: nominal fly height %.5f nm, pitch %.4f urad, roll %.5f urad "
                "(%.2f s)\n",
                g[0], g[1], fh.back() * 1e9, pitch.back() * 1e6,
                run.solution.attitude.roll_rad * 1e6, run.seconds);
  }
  const double p_fh = observed_order(fh[0], fh[1], fh[2]);
  const double p_pitch = observed_order(pitch[0], pitch[1], pitch[2]);
  std::printf("nominal fly height: differences %.4e, %.4e nm, observed order %.3f\n",
              (fh[1] - fh[0]) * 1e9, (fh[2] - fh[1]) * 1e9, p_fh);
  std::printf("pitch: differences %.4e, %.4e urad, observed order %.3f\n",
              (pitch[1] - pitch[0]) * 1e6, (pitch[2] - pitch[1]) * 1e6, p_pitch);
  // Faster than first order: the grid is refined at steps and at the trailing edge, where the
  // upwinded fluxes of Lambda ~ 1e4 cells would otherwise leave O(h).
  EXPECT_GT(p_fh, 1.0);
  EXPECT_GT(p_pitch, 1.0);

  // The load at one fixed attitude, the default grid's flying attitude, on the same grids.
  const Attitude at = default_flight().solution.attitude;
  std::vector<double> load;
  for (const auto& g : grids) {
    const Config config = default_case_on_grid(g[0], g[1]);
    const AirBearingCase c(air_bearing_params(config));
    const SteadySolution s = solve_fixed_attitude(c.reynolds, at, steady_options(config));
    ASSERT_TRUE(s.converged) << s.message;
    load.push_back(s.loads.force_N);
    std::printf("grid %4d x %4d at the fixed attitude: force %.6e N (positive %.6e, negative "
                "%.6e), pitch moment %.5e N m\n",
                g[0], g[1], s.loads.force_N, s.loads.positive_force_N,
                s.loads.negative_force_N, s.loads.pitch_moment_Nm);
  }
  const double p_load = observed_order(load[0], load[1], load[2]);
  std::printf("fixed-attitude load: differences %.4e, %.4e N, observed order %.3f\n",
              load[1] - load[0], load[2] - load[1], p_load);
  EXPECT_GT(p_load, 1.0);
}

// --------------------------------------------------------------------------------------
// 5. The 2-D plane slider tends to the infinitely wide one as the width grows.
// --------------------------------------------------------------------------------------

TEST(FlyingAttitude, WidePlaneSliderApproachesTheOneDimensionalReference) {
  constexpr double kLambda = 20.0;
  constexpr SlipModel kSlip = SlipModel::kFukuiKaneko;
  const std::vector<double> ref = test_support::compressible_plane_slider(
      {test_support::kPlaneInletGap / test_support::kPlaneHref,
       test_support::kPlaneOutletGap / test_support::kPlaneHref},
      kLambda, kSlip, test_support::plane_inverse_knudsen_per_PH(), 20000);
  // Rows about L / 8 wide, an odd count so that a row is centred on y = W / 2.
  auto rows_for = [](double width_over_length) {
    return 2 * static_cast<int>(std::lround(4.0 * width_over_length)) + 1;
  };
  auto centre_error = [&](double width_over_length, int nx) {
    const Grid1D y = make_uniform_grid(width_over_length * test_support::kPlaneLength,
                                       rows_for(width_over_length));
    const test_support::CentreRow row = test_support::solve_plane_centre_row(kLambda, kSlip, nx, y);
    EXPECT_TRUE(row.converged) << row.message;
    const double err = test_support::max_error(row, ref);
    std::printf("plane slider, Lambda %.0f, width %4.1f L (%d x %d cells): centre-row max "
                "|P - P_1D| %.4e\n",
                kLambda, width_over_length, nx, y.cells(), err);
    return err;
  };
  constexpr int kNx = 160;
  std::vector<double> errors;
  for (double w : {1.0, 4.0, 16.0}) errors.push_back(centre_error(w, kNx));
  // Side leakage lowers the centre row's pressure; it decays with the distance to the sides.
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) EXPECT_LT(errors[k + 1], errors[k]);
  // At 16 L the sides are 8 L away (leakage ~ exp(-8 pi), nothing): what is left is the
  // x discretization of the 1-D problem, 1e-3 on 160 cells by test_reynolds' bound ...
  EXPECT_LT(errors.back(), 1e-3);
  // ... and it is discretization: doubling nx divides it by about 4 (second order; 3 allows
  // an observed order down to log2(3) = 1.6).
  const double finer = centre_error(16.0, 2 * kNx);
  EXPECT_LT(finer, errors.back() / 3.0);
}

// --------------------------------------------------------------------------------------
// 6. The stiffness of the default flying attitude.
// --------------------------------------------------------------------------------------

TEST(FlyingAttitude, StiffnessHasPhysicalSignsAndMatchesFiniteDifferences) {
  const Config config = default_case_on_grid(64, 56);
  const AirBearingCase c(air_bearing_params(config));
  const SteadySolution& s = flight_on(64, 56).solution;
  ASSERT_TRUE(s.converged) << s.message;
  const Eigen::Matrix3d& k = s.stiffness;
  std::printf("stiffness on 64 x 56 at %.3f nm, %.2f urad, %.3f urad (rows force [N], pitch, "
              "roll moment [N m]; columns fly height [m], pitch, roll [rad]):\n",
              s.nominal_fly_height_m * 1e9, s.attitude.pitch_rad * 1e6, s.attitude.roll_rad * 1e6);
  for (int i = 0; i < 3; ++i) std::printf("  %12.5e %12.5e %12.5e\n", k(i, 0), k(i, 1), k(i, 2));
  EXPECT_GT(k(0, 0), 0.0) << "the force must rise as the fly height falls";
  EXPECT_GT(k(1, 1), 0.0) << "pitch must be restoring";
  EXPECT_GT(k(2, 2), 0.0) << "roll must be restoring";

  // Central differences of fixed-attitude loads in (nominal fly height, pitch, roll). The
  // steps move the pads' gaps by ~0.05-0.4 nm, about 1 % of gaps of 10-100 nm: truncation
  // (dh / h)^2 ~ 1e-4 relative at most. Solved to 1e-12, the loads' solve error over 2 steps
  // is below 1e-6 relative. Tolerance: 1e-3 of the row's scale, 10 x the truncation bound.
  constexpr double kFdTolerance = 1e-3;
  SteadyOptions tight = steady_options(config);
  tight.newton.residual_tolerance = 1e-12;
  const double q0[3] = {s.nominal_fly_height_m, s.attitude.pitch_rad, s.attitude.roll_rad};
  const double steps[3] = {0.05e-9, 0.5e-6, 0.5e-6};
  const Eigen::Vector3d step_vector(steps[0], steps[1], steps[2]);
  for (int col = 0; col < 3; ++col) {
    double qp[3] = {q0[0], q0[1], q0[2]}, qm[3] = {q0[0], q0[1], q0[2]};
    qp[col] += steps[col];
    qm[col] -= steps[col];
    const SteadySolution sp = solve_fixed_attitude(
        c.reynolds, attitude_from_nominal(c.reynolds, qp[0], qp[1], qp[2]), tight);
    const SteadySolution sm = solve_fixed_attitude(
        c.reynolds, attitude_from_nominal(c.reynolds, qm[0], qm[1], qm[2]), tight);
    ASSERT_TRUE(sp.converged && sm.converged);
    const Eigen::Vector3d lp(sp.loads.force_N, sp.loads.pitch_moment_Nm, sp.loads.roll_moment_Nm);
    const Eigen::Vector3d lm(sm.loads.force_N, sm.loads.pitch_moment_Nm, sm.loads.roll_moment_Nm);
    const Eigen::Vector3d fd = -(lp - lm) / (2.0 * steps[col]);
    for (int row = 0; row < 3; ++row) {
      // Row scale: the row's largest load change over the steps, per unit of this column's
      // step, so near-zero couplings compare in absolute terms.
      const double scale =
          k.row(row).cwiseAbs().cwiseProduct(step_vector.transpose()).maxCoeff() / steps[col];
      std::printf("  K(%d, %d): Jacobian %.6e, central difference %.6e, difference / row "
                  "scale %.2e\n",
                  row, col, k(row, col), fd[row], (k(row, col) - fd[row]) / scale);
      EXPECT_NEAR(k(row, col), fd[row], kFdTolerance * scale) << "K(" << row << ", " << col << ")";
    }
  }
}

// --------------------------------------------------------------------------------------
// 7. With the head-disk contact: beyond the air bearing's capacity the slider settles on the
//    asperities; at the default load nothing changes.
// --------------------------------------------------------------------------------------

// The force and moment rows of the flying system, air bearing plus contact, against the
// suspension, each relative to its scale (W, W L).
Eigen::Vector3d scaled_balance(const SteadySolution& s, const Config& config) {
  const SuspensionStatics susp = suspension_statics(config);
  const double w = susp.gram_load_N, l = config.slider.length_m;
  const Eigen::Vector3d c = s.contact.total();
  return {(s.loads.force_N + c[0] - w) / w,
          (s.loads.pitch_moment_Nm + c[1] + w * susp.load_offset_x_m -
           susp.pitch_stiffness_Nm_per_rad * (s.attitude.pitch_rad - susp.pitch_static_attitude_rad)) /
              (w * l),
          (s.loads.roll_moment_Nm + c[2] - w * susp.load_offset_y_m -
           susp.roll_stiffness_Nm_per_rad * (s.attitude.roll_rad - susp.roll_static_attitude_rad)) /
              (w * l)};
}

// The flying solve at its heaviest load: the default slider touches the disk above
// about 2.3 gf, so at 3 gf the flying solve must converge with part of the load on the
// asperities (Greenwood-Williamson below the glide height), balanced at the full gram load.
TEST(FlyingAttitudeBeyondCapacity, ThreeGramsForceConvergesPartlyOnTheAsperities) {
  Config config = default_case_on_grid(64, 56);
  config.suspension.gram_load_N = 3.0 * test_support::kGramForce_N;
  const test_support::FlyingRun run = test_support::fly_with_contact(config);
  const SteadySolution& s = run.solution;
  const Eigen::Vector3d balance = scaled_balance(s, config);
  std::printf("3 gf with contact: %s (%s), %d iterations, %d continuation stages, %.2f s\n",
              s.converged ? "converged" : "NOT converged", s.message.c_str(), s.newton_iterations,
              s.continuation_stages, run.seconds);
  std::printf("  nominal %.4f nm, min %.4f nm at (%.4f, %.4f) mm, pitch %.3f urad, roll %.4f "
              "urad\n",
              s.nominal_fly_height_m * 1e9, s.min_gap.gap_m * 1e9, s.min_gap.x_m * 1e3,
              s.min_gap.y_m * 1e3, s.attitude.pitch_rad * 1e6, s.attitude.roll_rad * 1e6);
  std::printf("  air bearing %.6e N, asperity contact %.6e N (%d patches, max %.4e Pa), impact "
              "%.6e N (%d elements); scaled balance %.2e %.2e %.2e\n",
              s.loads.force_N, s.contact.asperity_force_N, s.contact.patches,
              s.contact.max_asperity_pressure_Pa, s.contact.impact_force_N,
              s.contact.elements_in_contact, balance[0], balance[1], balance[2]);
  ASSERT_TRUE(s.converged) << s.message;
  // Balanced at the full gram load, to the Newton tolerance of each row's scale.
  const double tol = config.solver.newton_residual_tolerance;
  for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(balance[k]), tol) << "row " << k;
  // Partly on the asperities: a positive contact force, a minimum gap below the glide height.
  EXPECT_GT(s.contact.asperity_force_N, 0.0);
  EXPECT_GT(s.contact.patches, 0);
  EXPECT_LT(s.min_gap.gap_m, config.contact.glide_height_m);
  // The contact takes the load the air bearing cannot: the air bearing still carries most of
  // it (its capacity clear of the disk is about 2.3-2.4 gf).
  EXPECT_GT(s.loads.force_N, 0.5 * config.suspension.gram_load_N);
  EXPECT_LT(s.loads.force_N, config.suspension.gram_load_N);
}

// At the default 1.5 gf the slider flies at ~10 nm, far above the glide height: the contact
// model adds nothing (exactly: no screening cell is below the asperity onset), so the solve is
// the same.
TEST(FlyingAttitudeWithContact, DefaultCaseIsUnchangedByTheContactModel) {
  const SteadySolution& without = default_flight().solution;
  const test_support::FlyingRun run = test_support::fly_with_contact(default_config());
  const SteadySolution& with = run.solution;
  ASSERT_TRUE(with.converged) << with.message;
  EXPECT_EQ(with.contact.patches, 0);
  EXPECT_FALSE(with.contact.in_contact());
  EXPECT_EQ(with.contact.total().norm(), 0.0);
  EXPECT_EQ(with.attitude.z_m, without.attitude.z_m);
  EXPECT_EQ(with.attitude.pitch_rad, without.attitude.pitch_rad);
  EXPECT_EQ(with.attitude.roll_rad, without.attitude.roll_rad);
  EXPECT_EQ(with.newton_iterations, without.newton_iterations);
}

}  // namespace
}  // namespace opshock
