// The BDF2 integrator (solvers/bdf2_integrator.hpp) on ODEs with known solutions: the measured
// order at fixed steps, the trapezoidal blend's error constant, damping and undamped modes, the
// local-error estimate, the error control's scaling with the tolerances, the stop request, and
// the variable-step coefficients.

#include "solvers/bdf2_integrator.hpp"

#include "core/transient_system.hpp"
#include "solvers/newton_solver.hpp"
#include "support/fixed_step_options.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace opshock {
namespace {

using test_support::fixed_step_options;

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

}  // namespace
}  // namespace opshock
