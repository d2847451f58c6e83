// The operational-shock run (models/shock_system.hpp, solvers/bdf2_integrator.hpp,
// solvers/analysis/shock_run.hpp): the whole step Jacobian against finite differences,
// equilibrium under zero shock, BDF2's measured order on an ODE with a known solution and on a
// moderate shock, the step control, the stop request, and the Krylov steps' trajectory
// against the direct path's.

#include "core/config.hpp"
#include "core/jacobian_check.hpp"
#include "models/shock_system.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/structure_builders.hpp"
#include "solvers/analysis/shock_run.hpp"
#include "solvers/bdf2_integrator.hpp"
#include "support/rounding_level.hpp"
#include "support/shock_case.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <limits>
#include <sstream>

namespace opshock {
namespace {

// A damped oscillator with a known solution as a TransientSystem: unknowns (u, v),
// du/dt - v = 0, dv/dt + 2 zeta w v + w^2 u = 0, u(0) = 1, v(0) = 0.
class Oscillator final : public TransientSystem {
 public:
  Oscillator(double omega, double zeta, double atol = 1e-8) : w_(omega), z_(zeta), atol_(atol) {}
  int size() const override { return 2; }
  void declare_pattern(SparsityPatternBuilder& p) const override {
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) p.add(i, j);
  }
  void evaluate(const TimeLevel& level, const Eigen::VectorXd& x, Eigen::VectorXd& r,
                CscMatrix* j) const override {
    const double c0 = level.c0_per_s;
    const Eigen::VectorXd& h = level.history_per_s;
    r[0] = c0 * x[0] + h[0] - x[1];
    r[1] = c0 * x[1] + h[1] + 2 * z_ * w_ * x[1] + w_ * w_ * x[0];
    if (!j) return;
    j->set_zero();
    j->values[static_cast<std::size_t>(j->required_slot(0, 0))] = c0;
    j->values[static_cast<std::size_t>(j->required_slot(0, 1))] = -1.0;
    j->values[static_cast<std::size_t>(j->required_slot(1, 0))] = w_ * w_;
    j->values[static_cast<std::size_t>(j->required_slot(1, 1))] = c0 + 2 * z_ * w_;
  }
  int storage_size() const override { return 2; }
  Eigen::VectorXd storage(const Eigen::VectorXd& x) const override { return x; }
  Eigen::VectorXd error_tolerance() const override { return Eigen::Vector2d(atol_, 0.0); }
  Eigen::VectorXd error_scale_cap() const override { return Eigen::Vector2d::Constant(cap_); }
  void set_cap(double cap) { cap_ = cap; }
  double exact(double t) const {
    const double wd = w_ * std::sqrt(1 - z_ * z_);
    return std::exp(-z_ * w_ * t) * (std::cos(wd * t) + z_ * w_ / wd * std::sin(wd * t));
  }
  double exact_velocity(double t) const {
    const double wd = w_ * std::sqrt(1 - z_ * z_);
    return -w_ * w_ / wd * std::exp(-z_ * w_ * t) * std::sin(wd * t);
  }
  double omega() const { return w_; }

 private:
  double w_, z_, atol_;
  double cap_ = std::numeric_limits<double>::infinity();
};

double oscillator_error(double step, bool fixed, int* steps = nullptr, double atol = 1e-8,
                        double trapezoidal_weight = 0.0) {
  Oscillator osc(2 * M_PI * 1000.0, 0.05, atol);
  TransientStep osc_step(osc);
  NewtonSolver newton;
  newton.bind(osc_step);
  Bdf2Options o;
  o.fixed_step = fixed;
  o.initial_step_s = step;
  o.max_step_s = fixed ? step : 1e-4;
  o.min_step_s = 1e-12;
  o.rtol = 1e-12;
  o.trapezoidal_weight = trapezoidal_weight;
  Bdf2Integrator integrator(osc_step, newton, o);
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0);
  const Bdf2Summary s = integrator.integrate(0.0, 2e-3, x, {}, nullptr);
  EXPECT_TRUE(s.completed) << s.message;
  if (steps) *steps = s.steps;
  return std::abs(x[0] - osc.exact(2e-3));
}

// x' = f(t, x) as a TransientSystem of one unknown, with the tolerance atol = 1 (no rtol cap):
// the residual c0 x + history - f(t, x) and its derivative c0 - df/dx.
class ScalarOde final : public TransientSystem {
 public:
  using Rate = std::function<double(double t, double x)>;
  ScalarOde(Rate f, double df_dx) : f_(std::move(f)), df_dx_(df_dx) {}
  int size() const override { return 1; }
  void declare_pattern(SparsityPatternBuilder& p) const override { p.add(0, 0); }
  void evaluate(const TimeLevel& level, const Eigen::VectorXd& x, Eigen::VectorXd& r,
                CscMatrix* j) const override {
    r[0] = level.c0_per_s * x[0] + level.history_per_s[0] - f_(level.time_s, x[0]);
    if (!j) return;
    j->set_zero();
    j->values[static_cast<std::size_t>(j->required_slot(0, 0))] = level.c0_per_s - df_dx_;
  }
  int storage_size() const override { return 1; }
  Eigen::VectorXd storage(const Eigen::VectorXd& x) const override { return x; }
  Eigen::VectorXd error_tolerance() const override { return Eigen::VectorXd::Constant(1, 1.0); }
  Eigen::VectorXd error_scale_cap() const override {
    return Eigen::VectorXd::Constant(1, std::numeric_limits<double>::infinity());
  }

 private:
  Rate f_;
  double df_dx_;  // constant: the tests' right-hand sides are linear in x
};

// The integrator's options for fixed steps h (BDF2 blended at trapezoidal_weight).
Bdf2Options fixed_step_options(double h, double min_step_s, double trapezoidal_weight) {
  Bdf2Options o;
  o.fixed_step = true;
  o.initial_step_s = h;
  o.max_step_s = h;
  o.min_step_s = min_step_s;
  o.trapezoidal_weight = trapezoidal_weight;
  return o;
}

// Fixed steps h of `system` from x over `steps` steps; the states after each step.
std::vector<Eigen::VectorXd> fixed_steps(TransientSystem& system, Eigen::VectorXd x, double h,
                                         int steps, double trapezoidal_weight) {
  TransientStep step(system);
  NewtonOptions newton_options;
  newton_options.residual_tolerance = 1e-14;
  NewtonSolver newton(newton_options);
  newton.bind(step);
  Bdf2Integrator integrator(step, newton, fixed_step_options(h, h / 8, trapezoidal_weight));
  std::vector<Eigen::VectorXd> states;
  const Bdf2Summary s = integrator.integrate(
      0.0, h * steps, x, {},
      [&](const Bdf2StepInfo&, const Eigen::VectorXd& state) { states.push_back(state); });
  EXPECT_TRUE(s.completed) << s.message;
  return states;
}

// The blend with the trapezoidal rule keeps order 2 and has the smaller global error constant
// (1 + 5a) / (12 (1 - a)), a = (1 - theta) / (3 + theta): 1/6 at theta = 1/2 against BDF2's
// 1/3. On a lightly damped 1 kHz oscillator over 10 periods at fixed steps, the state's error
// (u and v / omega, so the phase error counts wherever the period ends) is then half of BDF2's
// (the backward-Euler first step, the same in both, adds about 2 % to each).
TEST(Bdf2Integrator, TrapezoidalBlendIsOfOrderTwoWithHalfTheErrorAtOneHalf) {
  const auto error = [](double h, double theta) {
    Oscillator osc(2 * M_PI * 1000.0, 0.005);
    const double t_end = 10e-3;
    const std::vector<Eigen::VectorXd> x = fixed_steps(
        osc, Eigen::Vector2d(1.0, 0.0), h, static_cast<int>(std::lround(t_end / h)), theta);
    return std::hypot(x.back()[0] - osc.exact(t_end),
                      (x.back()[1] - osc.exact_velocity(t_end)) / osc.omega());
  };
  const double e1 = error(4e-6, 0.5), e2 = error(2e-6, 0.5), e3 = error(1e-6, 0.5);
  const double bdf2 = error(1e-6, 0.0);
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  std::printf("blend 1/2 on a 1 kHz oscillator: errors %.3e %.3e %.3e, orders %.3f %.3f; "
              "BDF2 / blend at 1 us %.3f\n",
              e1, e2, e3, p1, p2, bdf2 / e3);
  EXPECT_NEAR(p1, 2.0, 0.1);
  EXPECT_NEAR(p2, 2.0, 0.1);
  EXPECT_NEAR(bdf2 / e3, 2.0, 0.1);
}

// At h lambda -> infinity the blend's dominant root is -theta: a stiff component flips sign
// and shrinks by theta a step (BDF2, theta = 0, removes it at once).
TEST(Bdf2Integrator, TrapezoidalBlendDampsAStiffComponentByItsWeight) {
  const double h = 1e-6;
  const double lambda = 1e12;  // h lambda = 1e6
  ScalarOde decay([lambda](double, double u) { return -lambda * u; }, -lambda);
  for (double theta : {0.0, 0.3, 0.5, 1.0}) {
    const std::vector<Eigen::VectorXd> u =
        fixed_steps(decay, Eigen::VectorXd::Constant(1, 1.0), h, 12, theta);
    ASSERT_EQ(u.size(), 12u);
    const double ratio = u[11][0] / u[10][0];
    std::printf("theta %.1f: u_3 = %.4e, u_12 = %.3e, u_12 / u_11 = %.6f\n", theta, u[2][0],
                u[11][0], ratio);
    if (theta == 0.0) {
      // BDF2's third step in closed form (backward Euler, then two BDF2 steps): about
      // -1.5e-12, the start's 1 gone in two steps. (Later steps are below what Newton's
      // absolute tolerance resolves at h lambda = 1e6.)
      const double z = h * lambda, u1 = 1.0 / (1.0 + z), u2 = (2.0 * u1 - 0.5) / (1.5 + z),
                   u3 = (2.0 * u2 - 0.5 * u1) / (1.5 + z);
      EXPECT_NEAR(u[2][0], u3, 1e-6 * std::abs(u3));
    } else {
      EXPECT_NEAR(ratio, -theta, 1e-4);
    }
  }
}

// x' = 3 t^2, x = t^3, constant steps h. Milne's estimate is e = E / (E + P) (x_new - x_pred),
// E x''' the corrector's local error, E = h^3 (2 - theta) / (3 (3 + theta)) (BDF2's 2/9 h^3,
// the blend's 1/7 at 1/2, the trapezoidal rule's 1/12 at 1), P x''' the quadratic predictor's,
// P = h^3. Once the start's parasitic part has died out the accumulated error is linear in n,
// which the predictor extrapolates exactly, so x_new - x_pred = P x''' and e = E P / (E + P)
// x''', to rounding. This pins the past rate's term in E.
TEST(Bdf2Integrator, ErrorEstimateIsTheLocalErrorOnACubic) {
  const double h = 1e-2;
  for (double theta : {0.0, 0.5, 1.0}) {
    ScalarOde cubic([](double t, double) { return 3.0 * t * t; }, 0.0);
    TransientStep step(cubic);
    NewtonOptions newton_options;
    newton_options.residual_tolerance = 1e-14;
    NewtonSolver newton(newton_options);
    newton.bind(step);
    Bdf2Options o;
    o.rtol = 1e-12;  // the tolerance is atol = 1: every step accepted, error_norm = |e|
    o.initial_step_s = h;
    o.max_step_s = h;
    o.trapezoidal_weight = theta;
    Bdf2Integrator integrator(step, newton, o);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
    double last_estimate = 0.0;
    const Bdf2Summary s = integrator.integrate(
        0.0, 40 * h, x, {},
        [&](const Bdf2StepInfo& info, const Eigen::VectorXd&) { last_estimate = info.error_norm; });
    ASSERT_TRUE(s.completed) << s.message;
    const double e = h * h * h * (2.0 - theta) / (3.0 * (3.0 + theta)), p = h * h * h;
    const double expected = e * p / (e + p) * 6.0;
    std::printf("theta %.1f: estimate %.9e, E P / (E + P) x''' %.9e\n", theta, last_estimate,
                expected);
    EXPECT_NEAR(last_estimate, expected, 1e-6 * expected);
  }
}

// A-stability on the imaginary axis: an undamped oscillator's energy u^2 + (v / omega)^2 never
// grows under the blend, resolved or not (omega h from 0.5 to 8, 2000 steps); the trapezoidal
// rule (theta = 1) keeps it. BDF3 fails this (docs/performance.md: the suspension's modes grew).
TEST(Bdf2Integrator, TrapezoidalBlendDoesNotGrowUndampedModes) {
  const double omega = 2 * M_PI * 1000.0;
  Oscillator osc(omega, 0.0);
  for (double theta : {0.3, 0.5, 1.0})
    for (double omega_h : {0.5, 1.0, 2.0, 4.0, 8.0}) {
      const std::vector<Eigen::VectorXd> x =
          fixed_steps(osc, Eigen::Vector2d(1.0, 0.0), omega_h / omega, 2000, theta);
      double largest = 0.0;
      for (std::size_t k = 2; k < x.size(); ++k)
        largest = std::max(largest, x[k][0] * x[k][0] + std::pow(x[k][1] / omega, 2));
      const double start = x[2][0] * x[2][0] + std::pow(x[2][1] / omega, 2);
      EXPECT_LE(largest, start * (1.0 + 1e-9)) << "theta " << theta << ", omega h " << omega_h;
      if (theta == 1.0) {
        const double last = x.back()[0] * x.back()[0] + std::pow(x.back()[1] / omega, 2);
        EXPECT_NEAR(last / start, 1.0, 1e-8) << "omega h " << omega_h;
      }
    }
}

// With the step control on, the blend's error still scales as tol^(2/3) and, its local error
// constant being smaller, it takes fewer steps than BDF2 at the same tolerance.
TEST(Bdf2Integrator, TrapezoidalBlendErrorControlScalesWithTheTolerance) {
  int steps1 = 0, steps2 = 0, bdf2_steps = 0;
  const double e1 = oscillator_error(1e-7, false, &steps1, 8e-8, 0.5);
  const double e2 = oscillator_error(1e-7, false, &steps2, 1e-8, 0.5);
  const double bdf2 = oscillator_error(1e-7, false, &bdf2_steps, 1e-8);
  std::printf("blend 1/2 with step control: atol 8e-8: %d steps, error %.3e; atol 1e-8: %d "
              "steps, error %.3e; BDF2 at 1e-8: %d steps, error %.3e\n",
              steps1, e1, steps2, e2, bdf2_steps, bdf2);
  EXPECT_GT(e1 / e2, 3.0);
  EXPECT_LT(e1 / e2, 5.5);
  EXPECT_NEAR(double(steps2) / steps1, 2.0, 0.4);
  EXPECT_LT(steps2, bdf2_steps);
  EXPECT_LT(e2, bdf2);
}

TEST(Bdf2Integrator, FixedStepOrderIsTwoOnAnOscillator) {
  const double e1 = oscillator_error(4e-6, true), e2 = oscillator_error(2e-6, true),
               e3 = oscillator_error(1e-6, true);
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  std::printf("BDF2 on a 1 kHz oscillator: errors %.3e %.3e %.3e, orders %.3f %.3f\n", e1, e2,
              e3, p1, p2);
  EXPECT_NEAR(p2, 2.0, 0.1);
}

// The step control keeps the local error of each step at the tolerance, so the step count
// grows as tol^(-1/3) (a third-order local error) and the global error as tol^(2/3).
TEST(Bdf2Integrator, ErrorControlScalesWithTheTolerance) {
  int steps1 = 0, steps2 = 0;
  const double e1 = oscillator_error(1e-7, false, &steps1, 8e-8);
  const double e2 = oscillator_error(1e-7, false, &steps2, 1e-8);
  std::printf("BDF2 with step control: atol 8e-8: %d steps, error %.3e; atol 1e-8: %d steps, "
              "error %.3e (ratio %.2f, steps x %.2f)\n",
              steps1, e1, steps2, e2, e1 / e2, double(steps2) / steps1);
  // Error per step at the tolerance: the global error goes as N tol ~ tol^(2/3), 8^(2/3) = 4.
  EXPECT_GT(e1 / e2, 3.0);
  EXPECT_LT(e1 / e2, 5.5);
  EXPECT_NEAR(double(steps2) / steps1, 2.0, 0.4);
  // Well below the fixed 4 us steps' error (1.6e-4, FixedStepOrderIsTwoOnAnOscillator).
  EXPECT_LT(e2, 1e-4);
}

// The relative tolerance scales with min(|u|, cap): on an oscillation of amplitude 1 with
// rtol 1e-3 and a cap of 1e-5, the step control is that of an absolute tolerance of about
// atol + rtol cap (2e-8), not the relative one's 1e-3.
TEST(Bdf2Integrator, TheRelativeToleranceScalesWithTheCappedMagnitude) {
  const auto run = [](double rtol, double atol, double cap, double* error) {
    Oscillator osc(2 * M_PI * 1000.0, 0.05, atol);
    osc.set_cap(cap);
    TransientStep osc_step(osc);
    NewtonSolver newton;
    newton.bind(osc_step);
    Bdf2Options o;
    o.initial_step_s = 1e-7;
    o.max_step_s = 1e-4;
    o.rtol = rtol;
    Bdf2Integrator integrator(osc_step, newton, o);
    Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0);
    const Bdf2Summary s = integrator.integrate(0.0, 2e-3, x, {}, nullptr);
    EXPECT_TRUE(s.completed) << s.message;
    *error = std::abs(x[0] - osc.exact(2e-3));
    return s.steps;
  };
  const double inf = std::numeric_limits<double>::infinity();
  double e_relative = 0.0, e_capped = 0.0, e_absolute = 0.0;
  const int relative = run(1e-3, 1e-8, inf, &e_relative);
  const int capped = run(1e-3, 1e-8, 1e-5, &e_capped);
  const int absolute = run(1e-12, 2e-8, inf, &e_absolute);
  std::printf("rtol 1e-3: %d steps, error %.3e; capped at 1e-5: %d steps, error %.3e; atol 2e-8 "
              "alone: %d steps, error %.3e\n",
              relative, e_relative, capped, e_capped, absolute, e_absolute);
  EXPECT_GT(capped, 5 * relative);
  EXPECT_NEAR(double(capped) / absolute, 1.0, 0.15);
  EXPECT_LT(e_capped, 0.05 * e_relative);
}

// A stop request ends the integration after the step it answers true, not completed, with
// the state of that step.
TEST(Bdf2Integrator, StopRequestEndsAfterTheCurrentStep) {
  Oscillator osc(2 * M_PI * 1000.0, 0.05);
  TransientStep osc_step(osc);
  NewtonSolver newton;
  newton.bind(osc_step);
  Bdf2Options o;
  o.fixed_step = true;
  o.initial_step_s = 1e-6;
  o.max_step_s = 1e-6;
  Bdf2Integrator integrator(osc_step, newton, o);
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0);
  int accepted = 0;
  double last_time_s = 0.0;
  const Bdf2Summary s = integrator.integrate(
      0.0, 2e-3, x, {},
      [&](const Bdf2StepInfo& info, const Eigen::VectorXd&) {
        ++accepted;
        last_time_s = info.time_s;
      },
      [&] { return accepted == 5; });
  EXPECT_FALSE(s.completed);
  EXPECT_TRUE(s.stopped_on_request);
  EXPECT_EQ(s.steps, 5);
  EXPECT_EQ(accepted, 5);
  EXPECT_DOUBLE_EQ(s.final_time_s, last_time_s);
  EXPECT_NE(s.message.find("stopped on request"), std::string::npos) << s.message;
  EXPECT_NE(s.report().find("stopped"), std::string::npos) << s.report();
}

TEST(Bdf2Integrator, CoefficientsAreExactForQuadratics) {
  const double h = 0.3, ratio = 1.7, h1 = h / ratio;
  const Bdf2Coefficients c = bdf2_coefficients(h, ratio);
  // y = t^2 at t = h (new), 0 (n), -h1 (n-1): y' (h) = 2 h.
  const double d = c.c0 * h * h + c.c1 * 0.0 + c.c2 * h1 * h1;
  EXPECT_NEAR(d, 2 * h, 1e-12);
  const double d_linear = c.c0 * h + c.c1 * 0.0 + c.c2 * (-h1);
  EXPECT_NEAR(d_linear, 1.0, 1e-12);
  // Blended with the trapezoidal rule: the past rate y'(0) enters, still exact.
  for (double theta : {0.3, 1.0}) {
    const Bdf2Coefficients b = bdf2_coefficients(h, ratio, theta);
    EXPECT_DOUBLE_EQ(b.d1, -theta);
    EXPECT_NEAR(b.c0 * h * h + b.c2 * h1 * h1 + b.d1 * 0.0, 2 * h, 1e-12);
    EXPECT_NEAR(b.c0 * h + b.c2 * (-h1) + b.d1 * 1.0, 1.0, 1e-12);
    EXPECT_NEAR(b.c0 + b.c1 + b.c2, 0.0, 1e-12);
  }
}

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
  Config config = testing::small_shock_case(40, 36);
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
  testing::ReferenceStepCase c(testing::small_shock_case(24, 20));
  ShockSystem& system = c.system;
  ASSERT_GT(c.suspension.modes(), 5);
  ASSERT_GT(c.disk.modes(), 1);
  const Eigen::VectorXd x = testing::perturbed_step_state(c.step, system, 7);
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
  const Config config = testing::small_shock_case(24, 20);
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
  step.set_level(testing::step_level(system, 0.25e-3, c0, -c0 * system.storage(x0)));

  // Ten times the rounding level of the scaled residual near x0.
  const double floor = 10.0 * testing::residual_rounding_level(step, x0);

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
  Config config = testing::small_shock_case(16, 14);
  config.suspension.dimple_restitution = 0.5;
  config.suspension.limiters = {{"tab", -0.4e-3, 0.1e-3, 50e-6, 2e4, 0.7}};
  testing::ReferenceStepCase c(config);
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
      x = testing::perturbed_step_state(step, system, 7);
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
    testing::perturbed_step_state(step, system, 7);  // the time level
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
  const Config config = testing::small_shock_case(32, 28);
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
  step.set_level(testing::step_level(system, 1e-4, c0, -c0 * system.storage(x)));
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
  Config config = testing::small_shock_case(40, 36);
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
  Config config = testing::small_shock_case(40, 36);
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
  Config config = testing::small_shock_case(40, 36);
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
