// Events of the BDF2 integrator (solvers/bdf2_integrator.hpp, TransientSystem::event_functions):
// a unit mass falling under a constant acceleration onto a stiff unilateral spring, x'' = -a -
// k min(x, 0). Before the contact its height is a quadratic in t, which BDF2 integrates
// to its global error (the backward-Euler start's and the error control's), so the onset of
// x = 0 is known in closed form,
//   x0 + v0 t - a t^2 / 2 = 0;
// the step that would jump into the spring lands on it within the event's tolerance (and in
// time within 1e-3 of the contact's duration of the closed form's); the step after it is the
// restart step, and the release (x rising through 0) is no event.

#include "solvers/bdf2_integrator.hpp"

#include "core/transient_system.hpp"
#include "solvers/newton_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace opshock {
namespace {

// Unknowns (x, v): dx/dt - v = 0, dv/dt + a + k min(x, 0) = 0; the event function x.
class FallOnSpring final : public TransientSystem {
 public:
  FallOnSpring(double accel, double stiffness, double event_tolerance, double restart)
      : a_(accel), k_(stiffness), tol_(event_tolerance), restart_(restart) {}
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
    r[1] = c0 * x[1] + h[1] + a_ + k_ * std::min(x[0], 0.0);
    if (!j) return;
    j->set_zero();
    j->values[static_cast<std::size_t>(j->required_slot(0, 0))] = c0;
    j->values[static_cast<std::size_t>(j->required_slot(0, 1))] = -1.0;
    j->values[static_cast<std::size_t>(j->required_slot(1, 0))] = x[0] < 0.0 ? k_ : 0.0;
    j->values[static_cast<std::size_t>(j->required_slot(1, 1))] = c0;
  }
  Eigen::VectorXd unknown_scale() const override { return Eigen::Vector2d(1e-9, 1e-3); }
  Eigen::VectorXd residual_scale() const override { return Eigen::Vector2d(1e-3, 1.0); }
  int storage_size() const override { return 2; }
  Eigen::VectorXd storage(const Eigen::VectorXd& x) const override { return x; }
  Eigen::VectorXd error_tolerance() const override { return Eigen::Vector2d(1e-11, 0.0); }
  std::vector<EventFunction> event_functions() const override {
    return {{"height", tol_, restart_}};
  }
  Eigen::VectorXd event_values(const Eigen::VectorXd& x) const override {
    return Eigen::VectorXd::Constant(1, x[0]);
  }

 private:
  double a_, k_, tol_, restart_;
};

struct Row {
  double t, x, v, step;
  int event;
};

TEST(Bdf2Events, TheStepLandsOnTheOnsetOfAFallOntoASpring) {
  constexpr double kX0 = 1e-6, kV0 = -0.1, kAccel = 2e3;  // m, m/s, m/s^2
  constexpr double kStiffness = 1e12;                     // per unit mass: 1 / s^2
  constexpr double kTolerance_m = 1e-12, kRestart_m = 1e-9;
  FallOnSpring system(kAccel, kStiffness, kTolerance_m, kRestart_m);
  TransientStep step(system);
  NewtonOptions newton_options;
  newton_options.residual_tolerance = 1e-12;
  NewtonSolver newton(newton_options);
  newton.bind(step);
  Bdf2Options o;
  o.initial_step_s = 1e-7;
  o.max_step_s = 2e-6;
  o.rtol = 1e-6;
  Bdf2Integrator integrator(step, newton, o);
  Eigen::VectorXd x = Eigen::Vector2d(kX0, kV0);
  std::vector<Row> rows;
  const Bdf2Summary s = integrator.integrate(
      0.0, 3e-5, x, {}, [&](const Bdf2StepInfo& info, const Eigen::VectorXd& state) {
        rows.push_back({info.time_s, state[0], state[1], info.step_s, info.event});
      });
  ASSERT_TRUE(s.completed) << s.message;
  // Closed form: the root of x0 + v0 t - a t^2 / 2 (the first positive one).
  const double onset =
      (-kV0 - std::sqrt(kV0 * kV0 + 2.0 * kAccel * kX0)) / (-kAccel);
  const double speed = std::abs(kV0 - kAccel * onset);
  const double duration = M_PI / std::sqrt(kStiffness);  // half a period of the spring
  std::size_t landed = rows.size();
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].event == 0) {
      EXPECT_EQ(landed, rows.size()) << "a second event at t = " << rows[i].t;
      landed = i;
    }
  ASSERT_LT(landed, rows.size()) << "no event landed";
  ASSERT_LT(landed + 1, rows.size());
  const Row& on = rows[landed];
  std::printf("onset %.9e s landed at %.9e s (x %.3e m), %d retries, next step %.3e s, "
              "%d steps, %d rejected\n",
              onset, on.t, on.x, s.event_retries, rows[landed + 1].step, s.steps, s.rejected());
  EXPECT_LE(std::abs(on.x), kTolerance_m);
  // The time: the numerical trajectory's own root is within the tolerance over the speed of
  // the landing; the closed form's differs from it by the integration's global error, a few
  // times the step control's 1e-11 m (the backward-Euler start alone puts x a h0^2 / 2 =
  // 1e-11 m below the parabola).
  constexpr double kGlobalError_m = 10.0 * 1e-11;
  EXPECT_LE(std::abs(on.t - onset), (kTolerance_m + kGlobalError_m) / speed);
  EXPECT_LE(std::abs(on.t - onset), 1e-3 * duration);
  EXPECT_GE(s.event_retries, 1);
  EXPECT_EQ(s.event_landings, 1);  // the release and the flight after it are no events
  // The restart step: restart / |dx/dt|, the rate from the quadratic through the last three
  // states (the numerical rate, within 1e-4 of the closed form's).
  EXPECT_LE(rows[landed + 1].step, kRestart_m / speed * (1.0 + 1e-4));
  // The rebound: out of the spring at the speed it came in at (an undamped spring).
  EXPECT_GT(rows.back().x, 0.0);
}

}  // namespace
}  // namespace opshock
