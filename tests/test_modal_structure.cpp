// The modal structure's rows: Jacobian against finite differences (with the time term), the
// static response to a constant shock and to a coupling load, and the time-term convention:
// backward-Euler steps through the one Newton solver converge at first order to the exact
// modal response of the same half-sine.

#include "core/jacobian_check.hpp"
#include "models/modal_structure.hpp"
#include "models/shock_pulse.hpp"
#include "solvers/analysis/modal_response.hpp"
#include "solvers/newton_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace opshock {
namespace {

// The structure's rows as a system: constant shock and coupling loads, optional time term.
class StructureSystem final : public NonlinearSystem {
 public:
  StructureSystem(const ModalStructure& s, double a, Eigen::VectorXd loads)
      : s_(s), a_(a), loads_(std::move(loads)), block_(s.jacobian_entries(offsets())) {}
  ModalStructure::Offsets offsets() const { return {0, s_.modes()}; }
  void set_time(double c0, const Eigen::VectorXd* history) {
    time_.c0_per_s = c0;
    time_.history_per_s = history;
  }
  void set_acceleration(double a) { a_ = a; }
  int size() const override { return 2 * s_.modes(); }
  void declare_pattern(SparsityPatternBuilder& p) const override { block_.declare(p); }
  void bind_jacobian(const CscMatrix& j) override { block_.bind(j); }
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& r, CscMatrix* j) const override {
    std::vector<double> v;
    s_.evaluate(x, offsets(), time_.history_per_s ? &time_ : nullptr, a_, loads_, r,
                j ? &v : nullptr);
    if (j) {
      j->set_zero();
      block_.scatter_add(v, *j);
    }
  }

 private:
  const ModalStructure& s_;
  double a_;
  Eigen::VectorXd loads_;
  JacobianBlock block_;
  ModalTimeTerm time_;
};

ModalStructure two_modes() {
  std::vector<ModalStructureMode> modes{{2.0 * M_PI * 300.0, 0.02, 1.5e-3},
                                        {2.0 * M_PI * 2000.0, 0.05, -4e-4}};
  Eigen::MatrixXd phi(2, 2);
  phi << 800.0, -300.0, 7e4, 2e5;  // slider z, slider pitch
  return ModalStructure(modes, phi, {"slider_z", "slider_pitch"});
}

TEST(ModalStructure, JacobianWithTheTimeTermMatchesFiniteDifferences) {
  const ModalStructure s = two_modes();
  StructureSystem system(s, 200.0 * 9.80665, Eigen::Vector2d(1e-3, -2e-7));
  const Eigen::VectorXd history = Eigen::Vector4d(0.1, -0.2, 3.0, 4.0);
  system.set_time(1.5e6, &history);
  const JacobianCheckResult res = check_jacobian(system, Eigen::Vector4d(1e-4, -2e-5, 0.3, 0.01));
  EXPECT_TRUE(res.passed()) << res.report();
}

TEST(ModalStructure, StaticResponseToAConstantShockAndACouplingLoad) {
  const ModalStructure s = two_modes();
  const double a = 200.0 * 9.80665;
  const Eigen::Vector2d loads(2e-3, 0.0);  // a force at slider_z [N]
  StructureSystem system(s, a, loads);
  NewtonSolver newton;
  newton.bind(system);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  ASSERT_TRUE(newton.solve(x).converged());
  for (int i = 0; i < 2; ++i) {
    const double w = i == 0 ? 2.0 * M_PI * 300.0 : 2.0 * M_PI * 2000.0;
    const double gamma = i == 0 ? 1.5e-3 : -4e-4;
    const double exact = (gamma * a + s.point_values()(0, i) * loads[0]) / (w * w);
    EXPECT_NEAR(x[i], exact, 1e-12 * std::abs(exact));
    EXPECT_NEAR(x[2 + i], 0.0, 1e-12);
  }
  EXPECT_NEAR(s.point_displacements(x, system.offsets())[0],
              s.point_values().row(0).dot(x.head(2)), 1e-18);
}

// Backward Euler: d(q, v)/dt at t_{n+1} = (x_{n+1} - x_n) / dt, i.e. c0 = 1 / dt and
// history = -x_n / dt; one Newton solve per step (linear: one iteration).
double backward_euler_max_error(double dt) {
  const ShockPulse pulse(ShockShape::kHalfSine, 200.0, 0.5e-3);
  const double duration = 2e-3;
  ModalResponseOptions o;
  o.output_step_s = dt;
  o.duration_s = duration;
  const ModalResponse exact =
      modal_shock_response({{2.0 * M_PI * 300.0, 0.02, 1.5e-3, 0.0, 0.0}}, pulse, o);

  const ModalStructure one({{2.0 * M_PI * 300.0, 0.02, 1.5e-3}}, Eigen::MatrixXd::Ones(1, 1), {"p"});
  StructureSystem system(one, 0.0, Eigen::VectorXd());
  NewtonOptions no;
  no.reuse_factorization = true;
  no.reuse_across_solves = true;
  NewtonSolver newton(no);
  newton.bind(system);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2), history(2);
  double err = 0.0, peak = 0.0;
  for (Eigen::Index n = 1; n < exact.time_s.size(); ++n) {
    history = -x / dt;
    system.set_time(1.0 / dt, &history);
    system.set_acceleration(pulse.acceleration_m_per_s2(exact.time_s[n]));
    if (!newton.solve(x).converged()) return INFINITY;
    err = std::max(err, std::abs(x[0] - exact.displacement(n, 0)));
    peak = std::max(peak, std::abs(exact.displacement(n, 0)));
  }
  return err / peak;
}

TEST(ModalStructure, BackwardEulerStepsConvergeAtFirstOrderToTheExactResponse) {
  const double e1 = backward_euler_max_error(2e-6), e2 = backward_euler_max_error(1e-6);
  const double order = std::log2(e1 / e2);
  std::printf("backward Euler, 300 Hz mode under 200 G: relative error %.3e -> %.3e, order %.2f\n",
              e1, e2, order);
  EXPECT_NEAR(order, 1.0, 0.1);
  EXPECT_LT(e2, 0.02);
}

}  // namespace
}  // namespace opshock
