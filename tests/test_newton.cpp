// The Newton core on real nonlinear problems: the Bratu equation in 1-D (closed-form solution)
// and 2-D (manufactured solution) with UMFPACK, quadratic convergence, second-order
// discretization error, the line search, factorization reuse, the stale-LU-preconditioned
// GMRES steps and failure statuses.

#include "core/jacobian_check.hpp"
#include "solvers/newton_solver.hpp"
#include "support/bratu.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace opshock {
namespace {

using test_support::BratuSystem;

NewtonOptions tight_options() {
  NewtonOptions o;
  o.residual_tolerance = 1e-8;  // scaled residual ~ 1/h^2 * u: round-off sits near 1e-12
  o.step_tolerance = 0.0;       // converge on the residual only, so the history is complete
  return o;
}

double max_error_2d(const BratuSystem& s, const Eigen::VectorXd& u) {
  double err = 0.0;
  for (int k = 0; k < s.size(); ++k)
    err = std::max(err, std::abs(u[k] - s.exact(k % s.n(), k / s.n())));
  return err;
}

TEST(Newton, BratuJacobianMatchesFiniteDifferences) {
  BratuSystem s(2, 8, 6.0, 0.0);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(s.size(), 0.7);
  const JacobianCheckResult res = check_jacobian(s, u);
  EXPECT_TRUE(res.passed()) << res.report();
}

TEST(Newton, Bratu2dConvergesQuadraticallyToTheManufacturedSolution) {
  // lambda e^u* stays below the smallest eigenvalue 2 pi^2 of -lap, so the solution is unique.
  constexpr double kLambda = 1.0, kAmplitude = 2.0;
  std::vector<double> errors;
  for (int n : {15, 31, 63}) {
    BratuSystem s(2, n, kLambda, kAmplitude);
    NewtonSolver newton(tight_options());
    newton.bind(s);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(s.size());
    const NewtonSummary sum = newton.solve(u);
    ASSERT_TRUE(sum.converged()) << sum.report();
    EXPECT_EQ(sum.backtracks, 0) << sum.report();

    // Quadratic convergence: once Newton is in its asymptotic range, the order estimate
    // log(r_{k+1} / r_k) / log(r_k / r_{k-1}) is close to 2. Use only norms well above the
    // round-off level of the residual (~1e-12 here).
    const auto& r = sum.residual_norms;
    double best_order = 0.0;
    for (std::size_t k = 1; k + 1 < r.size(); ++k) {
      if (r[k + 1] < 1e-9) break;
      best_order = std::max(best_order, std::log(r[k + 1] / r[k]) / std::log(r[k] / r[k - 1]));
    }
    EXPECT_GT(best_order, 1.8) << sum.report();
    EXPECT_LE(sum.iterations, 8) << sum.report();
    // One analysis per run, one factorization per iteration.
    EXPECT_EQ(newton.linear_solver_stats().analyses, 1);
    EXPECT_EQ(sum.factorizations, sum.iterations);
    // The timers add up: the parts are inside the total.
    EXPECT_GT(sum.total_time_s, 0.0);
    EXPECT_LE(sum.assembly_time_s + sum.analysis_time_s + sum.factorization_time_s +
                  sum.solve_time_s,
              sum.total_time_s);
    errors.push_back(max_error_2d(s, u));
  }
  // Second-order central differences: the error falls by 4 per halving of h.
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
    const double order = std::log2(errors[k] / errors[k + 1]);
    EXPECT_NEAR(order, 2.0, 0.1) << "errors " << errors[k] << " -> " << errors[k + 1];
  }
  EXPECT_LT(errors.back(), 2e-3);
}

TEST(Newton, Bratu1dMatchesTheClosedFormSolution) {
  constexpr double kLambda = 3.0;  // below the fold at lambda_c = 3.513830719
  std::vector<double> errors;
  for (int n : {31, 63, 127}) {
    BratuSystem s(1, n, kLambda, 0.0);
    NewtonSolver newton(tight_options());
    newton.bind(s);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
    const NewtonSummary sum = newton.solve(u);
    ASSERT_TRUE(sum.converged()) << sum.report();
    double err = 0.0;
    for (int i = 0; i < n; ++i)
      err = std::max(err, std::abs(u[i] - test_support::bratu_1d_exact(kLambda, (i + 1) * s.h())));
    errors.push_back(err);
  }
  // Known value at the centre: u(1/2) = 2 ln cosh(theta / 4) with theta(3) = 2.7192...
  EXPECT_NEAR(test_support::bratu_1d_exact(kLambda, 0.5),
              2.0 * std::log(std::cosh(test_support::bratu_1d_theta(kLambda) / 4.0)), 1e-15);
  for (std::size_t k = 0; k + 1 < errors.size(); ++k)
    EXPECT_NEAR(std::log2(errors[k] / errors[k + 1]), 2.0, 0.1);
}

TEST(Newton, FactorizationReuseConvergesWithFewerFactorizations) {
  BratuSystem s(2, 31, 1.0, 2.0);
  NewtonOptions full = tight_options();
  NewtonOptions reuse = full;
  reuse.reuse_factorization = true;
  reuse.reuse_max_ratio = 0.5;
  reuse.max_iterations = 60;

  NewtonSolver a(full), b(reuse);
  a.bind(s);
  b.bind(s);
  Eigen::VectorXd ua = Eigen::VectorXd::Zero(s.size()), ub = ua;
  const NewtonSummary sa = a.solve(ua), sb = b.solve(ub);
  ASSERT_TRUE(sa.converged()) << sa.report();
  ASSERT_TRUE(sb.converged()) << sb.report();
  EXPECT_LT(sb.factorizations, sa.factorizations) << sb.report();
  EXPECT_LT(sb.factorizations, sb.iterations) << sb.report();
  EXPECT_LT(sb.jacobian_evaluations, sa.jacobian_evaluations);
  EXPECT_LT((ua - ub).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(Newton, ReuseAcrossSolvesStartsFromTheKeptFactorization) {
  BratuSystem s(2, 15, 1.0, 2.0);
  NewtonOptions o = tight_options();
  o.reuse_factorization = true;
  o.reuse_across_solves = true;
  o.max_iterations = 60;
  NewtonSolver newton(o);
  newton.bind(s);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(s.size());
  ASSERT_TRUE(newton.solve(u).converged());
  // Restart close to the solution: the kept factorization suffices, no new one.
  u *= 1.0 + 1e-6;
  const NewtonSummary again = newton.solve(u);
  ASSERT_TRUE(again.converged()) << again.report();
  EXPECT_EQ(again.factorizations, 0);
}

// The Krylov steps (GMRES on the current Jacobian, preconditioned by the LU kept from an
// earlier iterate) converge to the direct path's root in as many iterations, with one
// factorization; a second solve from near the root refactors nothing.
TEST(Newton, KrylovStepsWithAStaleLuReachTheDirectRoot) {
  BratuSystem s(2, 31, 1.0, 2.0);
  NewtonOptions direct = tight_options();
  NewtonOptions krylov = direct;
  krylov.linear_iteration = LinearIteration::kKrylov;
  krylov.krylov_refactor_iterations = 20;  // keep the first LU throughout
  NewtonSolver a(direct), b(krylov);
  a.bind(s);
  b.bind(s);
  Eigen::VectorXd ua = Eigen::VectorXd::Zero(s.size()), ub = ua;
  const NewtonSummary sa = a.solve(ua), sb = b.solve(ub);
  ASSERT_TRUE(sa.converged()) << sa.report();
  ASSERT_TRUE(sb.converged()) << sb.report();
  EXPECT_EQ(sb.iterations, sa.iterations) << sb.report();
  EXPECT_EQ(sb.factorizations, 1) << sb.report();
  EXPECT_EQ(sb.linear_solves, sb.iterations);
  EXPECT_EQ(sb.krylov_solves, sb.iterations - 1);
  EXPECT_GE(sb.krylov_iterations, sb.krylov_solves);
  EXPECT_EQ(sa.krylov_solves, 0);
  EXPECT_EQ(sa.linear_solves, sa.iterations);
  // Both roots are within the Newton tolerance of the discrete solution: the scaled residual
  // ~ 1/h^2 * du, so du ~ 1e-8 h^2 ~ 1e-11.
  EXPECT_LT((ua - ub).lpNorm<Eigen::Infinity>(), 1e-9);

  ub *= 1.0 + 1e-6;
  const NewtonSummary again = b.solve(ub);
  ASSERT_TRUE(again.converged()) << again.report();
  EXPECT_EQ(again.factorizations, 0) << again.report();
  EXPECT_GE(again.krylov_solves, 1);
}

// A GMRES solve that needs more than krylov_refactor_iterations refactors before the next
// step; with 0 allowed every Krylov step is followed by a direct one.
TEST(Newton, SlowKrylovSolvesRefactorTheNextStep) {
  BratuSystem s(2, 31, 1.0, 2.0);
  NewtonOptions o = tight_options();
  o.linear_iteration = LinearIteration::kKrylov;
  o.krylov_refactor_iterations = 0;
  NewtonSolver newton(o);
  newton.bind(s);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(s.size());
  const NewtonSummary sum = newton.solve(u);
  ASSERT_TRUE(sum.converged()) << sum.report();
  EXPECT_EQ(sum.factorizations + sum.krylov_solves, sum.iterations) << sum.report();
  EXPECT_GE(sum.factorizations, sum.krylov_solves) << sum.report();
}

// r(x) = atan(x): undamped Newton from |x0| > 1.39 diverges; the line search must rescue it.
class Arctan final : public NonlinearSystem {
 public:
  int size() const override { return 1; }
  void declare_pattern(SparsityPatternBuilder& p) const override { p.add(0, 0); }
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& r, CscMatrix* j) const override {
    r[0] = std::atan(x[0]) + offset;
    if (j) j->values[0] = 1.0 / (1.0 + x[0] * x[0]);
  }
  double offset = 0.0;
};

TEST(Newton, LineSearchRescuesADivergentStart) {
  Arctan f;
  NewtonOptions o = tight_options();
  o.residual_tolerance = 1e-12;
  NewtonSolver newton(o);
  newton.bind(f);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 10.0);
  const NewtonSummary sum = newton.solve(x);
  ASSERT_TRUE(sum.converged()) << sum.report();
  EXPECT_GT(sum.backtracks, 0);
  EXPECT_NEAR(x[0], 0.0, 1e-12);
}

TEST(Newton, StepCriterionStopsOnceTheUpdateIsNegligible) {
  Arctan f;
  NewtonOptions o;
  o.residual_tolerance = 1e-300;  // unreachable: only the step test can stop it
  o.step_tolerance = 1e-10;
  NewtonSolver newton(o);
  newton.bind(f);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.5);
  const NewtonSummary sum = newton.solve(x);
  ASSERT_TRUE(sum.converged()) << sum.report();
  EXPECT_EQ(sum.criterion, ConvergenceCriterion::kStep);
}

// r(x) = x^2 + 1 has no root and a singular Jacobian at 0.
class NoRoot final : public NonlinearSystem {
 public:
  int size() const override { return 1; }
  void declare_pattern(SparsityPatternBuilder& p) const override { p.add(0, 0); }
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& r, CscMatrix* j) const override {
    r[0] = x[0] * x[0] + 1.0;
    if (j) j->values[0] = 2.0 * x[0];
  }
};

TEST(Newton, SingularJacobianIsAStatusNotACrash) {
  NoRoot f;
  NewtonSolver newton;
  newton.bind(f);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  const NewtonSummary sum = newton.solve(x);
  EXPECT_EQ(sum.status, NewtonStatus::kLinearSolverFailure);
  EXPECT_NE(sum.message.find("singular"), std::string::npos) << sum.message;
}

TEST(Newton, NoRootEndsInALineSearchFailureOrTheIterationLimit) {
  NoRoot f;
  NewtonSolver newton;
  newton.bind(f);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.3);
  const NewtonSummary sum = newton.solve(x);
  EXPECT_FALSE(sum.converged());
  EXPECT_TRUE(sum.status == NewtonStatus::kLineSearchFailure ||
              sum.status == NewtonStatus::kMaxIterations)
      << sum.report();
}

// min_iterations: from a start already within a loose tolerance, min_iterations = 0 stops at
// once, and 1 takes one full Newton step, which lands much closer to the root (Newton's
// quadratic convergence from a point a little off it), on the direct and the Krylov path.
TEST(Newton, MinIterationsCorrectsAStartWithinTheTolerance) {
  BratuSystem s(2, 15, 1.0, 2.0);
  NewtonSolver exact(tight_options());
  exact.bind(s);
  Eigen::VectorXd root = Eigen::VectorXd::Zero(s.size());
  ASSERT_TRUE(exact.solve(root).converged());
  const Eigen::VectorXd start = root * (1.0 + 1e-4);
  for (LinearIteration li : {LinearIteration::kDirect, LinearIteration::kKrylov}) {
    NewtonOptions loose = tight_options();
    loose.linear_iteration = li;
    loose.residual_tolerance = 1.0;  // the start's scaled residual is about 1e-2
    NewtonSolver none(loose);
    loose.min_iterations = 1;
    NewtonSolver one(loose);
    none.bind(s);
    one.bind(s);
    Eigen::VectorXd u0 = start, u1 = start;
    const NewtonSummary s0 = none.solve(u0), s1 = one.solve(u1);
    ASSERT_TRUE(s0.converged()) << s0.report();
    ASSERT_TRUE(s1.converged()) << s1.report();
    EXPECT_EQ(s0.iterations, 0);
    EXPECT_EQ(s1.iterations, 1) << s1.report();
    EXPECT_EQ((u0 - start).lpNorm<Eigen::Infinity>(), 0.0);
    const double e0 = (start - root).lpNorm<Eigen::Infinity>();
    const double e1 = (u1 - root).lpNorm<Eigen::Infinity>();
    EXPECT_LT(e1, 1e-3 * e0) << "error " << e0 << " -> " << e1;
    EXPECT_LT(s1.final_residual_norm(), 1e-3 * s1.residual_norms.front()) << s1.report();
  }
  NewtonOptions bad;
  bad.min_iterations = bad.max_iterations + 1;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(NewtonOptions, RejectsInvalidValuesNamingTheField) {
  NewtonOptions o;
  o.backtrack_factor = 1.5;
  try {
    o.validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("backtrack_factor"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos);
  }
}

}  // namespace
}  // namespace opshock
