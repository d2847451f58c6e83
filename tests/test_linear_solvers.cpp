// UMFPACK and CHOLMOD behind the one SparseLinearSolver interface: accuracy against dense
// solves, symbolic analysis reuse, and numerical failure reported as a status. GMRES
// preconditioned by the LU of a perturbed matrix against a direct solve.

#include "core/sparsity_pattern.hpp"
#include "solvers/gmres.hpp"
#include "solvers/linear_solver.hpp"
#include "solvers/memory_limit.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>

namespace opshock {
namespace {

// Relative accuracy expected of a direct solve of a well-conditioned matrix of size < 1000:
// a few hundred units of round-off.
constexpr double kDirectSolveTolerance = 1e-11;

// 2-D 5-point Laplacian on an m x m grid plus `shift` on the diagonal; with `skew` != 0 an
// unsymmetric convection term skew * (u_east - u_west) is added (an upwind-free Reynolds-like
// operator).
CscMatrix grid_matrix(int m, double shift, double skew) {
  const int n = m * m;
  SparsityPatternBuilder b(n, n);
  for (int k = 0; k < n; ++k) {
    const int i = k % m, j = k / m;
    b.add(k, k);
    if (i > 0) b.add(k, k - 1);
    if (i < m - 1) b.add(k, k + 1);
    if (j > 0) b.add(k, k - m);
    if (j < m - 1) b.add(k, k + m);
  }
  CscMatrix a = b.build();
  for (int k = 0; k < n; ++k) {
    const int i = k % m, j = k / m;
    a.values[a.slot(k, k)] = 4.0 + shift;
    if (i > 0) a.values[a.slot(k, k - 1)] = -1.0 - skew;
    if (i < m - 1) a.values[a.slot(k, k + 1)] = -1.0 + skew;
    if (j > 0) a.values[a.slot(k, k - m)] = -1.0;
    if (j < m - 1) a.values[a.slot(k, k + m)] = -1.0;
  }
  return a;
}

Eigen::VectorXd random_vector(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(gen);
  return v;
}

double relative_error(const Eigen::VectorXd& x, const Eigen::VectorXd& ref) {
  return (x - ref).norm() / ref.norm();
}

TEST(Umfpack, MatchesDenseLuOnAnUnsymmetricMatrix) {
  const CscMatrix a = grid_matrix(12, 0.1, 0.4);
  const Eigen::VectorXd b = random_vector(a.rows, 1);
  auto solver = make_linear_solver(LinearSolverKind::kUmfpack);
  ASSERT_EQ(solver->factorize(a), FactorizationStatus::kSuccess);
  Eigen::VectorXd x;
  ASSERT_TRUE(solver->solve(b, x));
  const Eigen::VectorXd ref = a.to_dense().partialPivLu().solve(b);
  EXPECT_LT(relative_error(x, ref), kDirectSolveTolerance);
}

// The solve sweeps the factors UMFPACK gives (P R A Q = L U) itself: a matrix with a zero
// diagonal (the grid matrix's rows shifted by two, off its stencil, so every pivot is off the
// diagonal) and rows scaled from 1e-8 to 1e8 (UMFPACK's row scaling R) is solved exactly.
TEST(Umfpack, SolvesWithOffDiagonalPivotsAndScaledRows) {
  const CscMatrix g = grid_matrix(10, 0.1, 0.4);
  const int n = g.rows;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixXd gd = g.to_dense();
  for (int i = 0; i < n; ++i) {
    const double scale = std::pow(10.0, -8.0 + 16.0 * i / (n - 1));
    dense.row(i) = scale * gd.row((i + 2) % n);
  }
  ASSERT_TRUE(dense.diagonal().isZero());
  CscMatrix a;
  a.rows = a.cols = n;
  a.col_ptr.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int c = 0; c < n; ++c) {
    for (int r = 0; r < n; ++r)
      if (dense(r, c) != 0.0) {
        a.row_index.push_back(r);
        a.values.push_back(dense(r, c));
      }
    a.col_ptr[static_cast<std::size_t>(c) + 1] = static_cast<int>(a.row_index.size());
  }
  // b = A x_true: its entries span the rows' scales, and a solver that undoes the row scaling
  // exactly recovers x_true to the conditioning of the equilibrated matrix.
  const Eigen::VectorXd x_true = random_vector(n, 3);
  const Eigen::VectorXd b = dense * x_true;
  auto solver = make_linear_solver(LinearSolverKind::kUmfpack);
  ASSERT_EQ(solver->factorize(a), FactorizationStatus::kSuccess);
  Eigen::VectorXd x;
  ASSERT_TRUE(solver->solve(b, x));
  EXPECT_LT(relative_error(x, x_true), kDirectSolveTolerance);
}

TEST(Cholmod, MatchesDenseCholeskyOnAnSpdMatrix) {
  const CscMatrix a = grid_matrix(15, 0.05, 0.0);
  const Eigen::VectorXd b = random_vector(a.rows, 2);
  auto solver = make_linear_solver(LinearSolverKind::kCholmod);
  ASSERT_EQ(solver->factorize(a), FactorizationStatus::kSuccess);
  Eigen::VectorXd x;
  ASSERT_TRUE(solver->solve(b, x));
  const Eigen::VectorXd ref = a.to_dense().llt().solve(b);
  EXPECT_LT(relative_error(x, ref), kDirectSolveTolerance);
}

class BothBackends : public ::testing::TestWithParam<LinearSolverKind> {};

TEST_P(BothBackends, AnalysesOncePerPatternAndRedoesItWhenThePatternChanges) {
  auto solver = make_linear_solver(GetParam());
  CscMatrix a = grid_matrix(10, 0.2, 0.0);
  const Eigen::VectorXd b = random_vector(a.rows, 3);
  Eigen::VectorXd x;
  constexpr int kFactorizations = 20;
  for (int k = 0; k < kFactorizations; ++k) {
    for (double& v : a.values) v *= 1.01;  // new values, same pattern
    ASSERT_EQ(solver->factorize(a), FactorizationStatus::kSuccess);
    ASSERT_TRUE(solver->solve(b, x));
    EXPECT_LT(relative_error(a.multiply(x), b), kDirectSolveTolerance);
  }
  EXPECT_EQ(solver->stats().analyses, 1);
  EXPECT_EQ(solver->stats().factorizations, kFactorizations);
  EXPECT_EQ(solver->stats().solves, kFactorizations);
  EXPECT_GE(solver->stats().factorization_time_s, 0.0);

  const CscMatrix bigger = grid_matrix(11, 0.2, 0.0);  // another pattern
  ASSERT_EQ(solver->factorize(bigger), FactorizationStatus::kSuccess);
  EXPECT_EQ(solver->stats().analyses, 2);
  ASSERT_EQ(solver->factorize(a), FactorizationStatus::kSuccess);  // and back
  EXPECT_EQ(solver->stats().analyses, 3);
}

TEST_P(BothBackends, RefusesToSolveWithoutAFactorization) {
  auto solver = make_linear_solver(GetParam());
  Eigen::VectorXd x;
  EXPECT_FALSE(solver->solve(Eigen::VectorXd::Ones(4), x));
  EXPECT_FALSE(solver->last_error().empty());
}

INSTANTIATE_TEST_SUITE_P(Backends, BothBackends,
                         ::testing::Values(LinearSolverKind::kUmfpack, LinearSolverKind::kCholmod),
                         [](const auto& param_info) { return to_string(param_info.param); });

// The memory estimate made from the symbolic analysis, before the numeric factorization, bounds
// what UMFPACK reports using at its peak, and not by much (else a grid that fits is refused),
// on Reynolds-like grid matrices from 2 500 to 90 000 unknowns.
TEST(Umfpack, MemoryEstimateBoundsTheFactorizationsPeak) {
  for (int m : {50, 100, 200, 300}) {
    const std::unique_ptr<SparseLinearSolver> solver =
        make_linear_solver(LinearSolverKind::kUmfpack);
    ASSERT_EQ(solver->factorize(grid_matrix(m, 0.1, 0.3)), FactorizationStatus::kSuccess);
    const double estimate = solver->stats().memory_estimate_bytes;
    const double peak = solver->stats().memory_peak_bytes;
    EXPECT_GT(peak, 0.0) << m;
    EXPECT_GE(estimate, peak) << m << " x " << m;
    EXPECT_LE(estimate, 2.5 * peak) << m << " x " << m;
  }
}

// The prediction made before a grid is built: exact (the grid's own symbolic analysis) up to
// 250 000 cells; beyond, extrapolated from two smaller grids, it stays within 10 % of the
// symbolic analysis of the grid itself (here 1000 x 900 cells, four times the analysed size).
TEST(Umfpack, GridMemoryPredictionMatchesTheSymbolicAnalysis) {
  const std::unique_ptr<SparseLinearSolver> solver = make_linear_solver(LinearSolverKind::kUmfpack);
  ASSERT_EQ(solver->factorize(grid_matrix(100, 0.1, 0.3)), FactorizationStatus::kSuccess);
  EXPECT_NEAR(predicted_grid_lu_bytes(100, 100), solver->stats().memory_estimate_bytes,
              0.01 * solver->stats().memory_estimate_bytes);
  const double predicted = predicted_grid_lu_bytes(1000, 900);  // > 250 000 cells: extrapolated
  const double analysed = grid_lu_bytes(1000, 900);
  EXPECT_NEAR(predicted, analysed, 0.1 * analysed);
}

// The limit is the machine's (the refusal itself is exercised by the CLI test memory-limit,
// through OPSHOCK_MEMORY_LIMIT_MB): a small matrix's estimate lies below it, and the refusal's
// message names the estimate and the limit's source.
TEST(Umfpack, MemoryLimitExceededNamesTheEstimateAndTheLimitsSource) {
  const std::unique_ptr<SparseLinearSolver> solver = make_linear_solver(LinearSolverKind::kUmfpack);
  ASSERT_EQ(solver->factorize(grid_matrix(20, 0.1, 0.3)), FactorizationStatus::kSuccess);
  EXPECT_LT(solver->stats().memory_estimate_bytes, memory_limit().bytes);
  EXPECT_GT(memory_limit().bytes, 0.0);
  const MemoryLimitExceeded refusal(3.0 * memory_limit().bytes, 123, "a test");
  EXPECT_NE(std::string(refusal.what()).find("123-unknown system needs about"), std::string::npos)
      << refusal.what();
  EXPECT_NE(std::string(refusal.what()).find(memory_limit().source), std::string::npos);
}

TEST(Umfpack, ReportsASingularMatrixAsAStatus) {
  CscMatrix a = grid_matrix(6, 0.0, 0.0);
  // Make two columns identical: column 0 := column 1 is not possible with the pattern, so zero
  // a whole column instead.
  for (int k = a.col_ptr[7]; k < a.col_ptr[8]; ++k) a.values[k] = 0.0;
  auto solver = make_linear_solver(LinearSolverKind::kUmfpack);
  EXPECT_EQ(solver->factorize(a), FactorizationStatus::kSingular);
  Eigen::VectorXd x;
  EXPECT_FALSE(solver->solve(Eigen::VectorXd::Ones(a.rows), x));
  // The solver stays usable.
  const CscMatrix good = grid_matrix(6, 0.1, 0.0);
  EXPECT_EQ(solver->factorize(good), FactorizationStatus::kSuccess);
  EXPECT_EQ(solver->stats().analyses, 1);
}

// An infinite entry (a model's evaluation gone wrong) gives no usable factorization: a status
// (UMFPACK itself reports NaN and Inf pivots as singular; the copy of the factors checks its
// pivots again), not a solve that returns NaN.
TEST(Umfpack, ReportsANonFiniteMatrixAsAStatus) {
  CscMatrix a = grid_matrix(6, 0.1, 0.0);
  a.values[static_cast<std::size_t>(a.slot(7, 7))] = std::numeric_limits<double>::infinity();
  auto solver = make_linear_solver(LinearSolverKind::kUmfpack);
  EXPECT_EQ(solver->factorize(a), FactorizationStatus::kSingular);
  EXPECT_FALSE(solver->last_error().empty());
  Eigen::VectorXd x;
  EXPECT_FALSE(solver->solve(Eigen::VectorXd::Ones(a.rows), x));
  EXPECT_EQ(solver->factorize(grid_matrix(6, 0.1, 0.0)), FactorizationStatus::kSuccess);
}

TEST(Cholmod, ReportsAnIndefiniteMatrixAsAStatus) {
  const CscMatrix a = grid_matrix(6, -6.0, 0.0);  // diagonal -2: negative definite
  auto solver = make_linear_solver(LinearSolverKind::kCholmod);
  EXPECT_EQ(solver->factorize(a), FactorizationStatus::kNotPositiveDefinite);
  Eigen::VectorXd x;
  EXPECT_FALSE(solver->solve(Eigen::VectorXd::Ones(a.rows), x));
}

// grid_matrix with k border unknowns appended, each coupled to every grid unknown (the slider
// attitude of a flying air bearing).
CscMatrix bordered_matrix(int m, int k, double border_diagonal) {
  const CscMatrix g = grid_matrix(m, 0.1, 0.3);
  const int n = g.rows + k;
  SparsityPatternBuilder b(n, n);
  for (int c = 0; c < g.cols; ++c)
    for (int s = g.col_ptr[c]; s < g.col_ptr[c + 1]; ++s) b.add(g.row_index[s], c);
  b.add_block(g.rows, k, 0, n);
  b.add_block(0, n, g.rows, k);
  CscMatrix a = b.build();
  for (int c = 0; c < g.cols; ++c)
    for (int s = g.col_ptr[c]; s < g.col_ptr[c + 1]; ++s)
      a.values[a.slot(g.row_index[s], c)] = g.values[s];
  for (int i = 0; i < n; ++i)
    for (int j = g.rows; j < n; ++j) {
      a.values[a.slot(i, j)] = 0.01 * std::sin(1.0 + i + 3.0 * j);
      a.values[a.slot(j, i)] = 0.02 * std::cos(2.0 + i * j);
    }
  for (int j = g.rows; j < n; ++j) a.values[a.slot(j, j)] = border_diagonal;
  return a;
}

TEST(BorderedSolver, MatchesADenseSolveAndKeepsItsAnalysis) {
  constexpr int kBorder = 3;
  CscMatrix a = bordered_matrix(9, kBorder, 2.0);
  auto solver = make_linear_solver(LinearSolverKind::kUmfpack, kBorder);
  const Eigen::VectorXd b = random_vector(a.rows, 4);
  Eigen::VectorXd x;
  for (int k = 0; k < 5; ++k) {
    for (double& v : a.values) v *= 1.1;
    ASSERT_EQ(solver->factorize(a), FactorizationStatus::kSuccess) << solver->last_error();
    ASSERT_TRUE(solver->solve(b, x));
    const Eigen::VectorXd ref = a.to_dense().partialPivLu().solve(b);
    EXPECT_LT(relative_error(x, ref), kDirectSolveTolerance);
  }
  EXPECT_EQ(solver->stats().analyses, 1);
  EXPECT_EQ(solver->stats().factorizations, 5);
}

TEST(BorderedSolver, ReportsASingularSchurComplement) {
  // A border row equal to zero: the whole matrix is singular though its leading block is not.
  CscMatrix a = bordered_matrix(6, 2, 1.0);
  const int last = a.rows - 1;
  for (int c = 0; c < a.cols; ++c) a.values[a.slot(last, c)] = 0.0;
  auto solver = make_linear_solver(LinearSolverKind::kUmfpack, 2);
  EXPECT_EQ(solver->factorize(a), FactorizationStatus::kSingular) << solver->last_error();
}

// GMRES on A (nonsymmetric, with a dense border) right-preconditioned by the bordered LU of a
// perturbed copy of A (every value scaled by 1 + 0.1 u, u uniform in [-1, 1]: a stale
// Jacobian), with badly scaled rows (weights over six decades), against a direct solve of A.
// Restarted every 10 iterations, so the restart is exercised.
TEST(Gmres, PreconditionedByAPerturbedLuMatchesADirectSolve) {
  constexpr int kBorder = 3;
  constexpr double kPerturbation = 0.1;
  const CscMatrix a = bordered_matrix(20, kBorder, 2.0);
  CscMatrix stale = a;
  const Eigen::VectorXd u = random_vector(a.nnz(), 11);
  for (int s = 0; s < a.nnz(); ++s) stale.values[s] *= 1.0 + kPerturbation * u[s];
  auto lu = make_linear_solver(LinearSolverKind::kUmfpack, kBorder);
  ASSERT_EQ(lu->factorize(stale), FactorizationStatus::kSuccess) << lu->last_error();

  const Eigen::VectorXd b = random_vector(a.rows, 12);
  Eigen::VectorXd weights(a.rows);
  for (int i = 0; i < a.rows; ++i) weights[i] = std::pow(10.0, 6.0 * i / (a.rows - 1) - 3.0);
  GmresOptions o;
  o.restart = 10;
  o.max_iterations = 60;
  o.relative_tolerance = 1e-12;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(a.rows);
  const auto multiply = [&](const Eigen::VectorXd& in, Eigen::VectorXd& out) {
    out = a.multiply(in);
  };
  const auto precondition = [&](const Eigen::VectorXd& in, Eigen::VectorXd& out) {
    return lu->precondition(in, out);
  };
  const GmresSummary s = gmres(multiply, precondition, b, weights, x, o);
  ASSERT_TRUE(s.converged()) << to_string(s.status) << " after " << s.iterations;
  std::printf("GMRES, 10 %% perturbed LU: %d iterations, %d restarts\n", s.iterations, s.restarts);
  // 18 iterations measured (a contraction of about 0.2 per iteration, 1e-12 in all); the
  // bound leaves room for round-off in another BLAS, not for a broken recurrence.
  EXPECT_LE(s.iterations, 25);
  EXPECT_GE(s.restarts, 1);
  EXPECT_EQ(lu->stats().preconditionings, s.iterations);
  EXPECT_EQ(lu->stats().solves, 0);
  // The returned residual norm is the true weighted residual, below the requested tolerance.
  const double true_norm = weights.cwiseProduct(b - a.multiply(x)).norm();
  EXPECT_NEAR(s.residual_norm, true_norm, 1e-12 * s.initial_residual_norm);
  EXPECT_LE(s.residual_norm, o.relative_tolerance * s.initial_residual_norm);
  // The solution: A's condition number (~1e2) times the weighted residual's relative size.
  const Eigen::VectorXd ref = a.to_dense().partialPivLu().solve(b);
  EXPECT_LT(relative_error(x, ref), 1e-8);

  // With the LU of A itself the preconditioned operator is the identity: one iteration.
  ASSERT_EQ(lu->factorize(a), FactorizationStatus::kSuccess);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(a.rows);
  o.relative_tolerance = 1e-8;
  const GmresSummary exact = gmres(multiply, precondition, b, weights, y, o);
  EXPECT_TRUE(exact.converged());
  EXPECT_LE(exact.iterations, 2);
}

TEST(Gmres, ReportsTheIterationLimitAndABadOption) {
  const CscMatrix a = grid_matrix(15, 0.0, 0.4);
  const Eigen::VectorXd b = random_vector(a.rows, 13), w = Eigen::VectorXd::Ones(a.rows);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(a.rows);
  GmresOptions o;
  o.restart = 3;
  o.max_iterations = 5;
  // No preconditioner (the identity): five iterations cannot solve a 225-unknown Laplacian.
  const GmresSummary s = gmres(
      [&](const Eigen::VectorXd& in, Eigen::VectorXd& out) { out = a.multiply(in); },
      [](const Eigen::VectorXd& in, Eigen::VectorXd& out) {
        out = in;
        return true;
      },
      b, w, x, o);
  EXPECT_EQ(s.status, GmresStatus::kMaxIterations);
  EXPECT_EQ(s.iterations, 5);
  EXPECT_EQ(s.restarts, 1);
  EXPECT_LT(s.residual_norm, s.initial_residual_norm);  // GMRES never increases it
  o.restart = 0;
  try {
    o.validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("restart"), std::string::npos) << e.what();
  }
}

TEST(LinearSolverFactory, MakesTheBackendItIsAskedFor) {
  for (auto t : {LinearSolverKind::kUmfpack, LinearSolverKind::kCholmod})
    EXPECT_EQ(make_linear_solver(t)->type(), t);
}

}  // namespace
}  // namespace opshock
