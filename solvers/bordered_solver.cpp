#include "solvers/bordered_solver.hpp"

#include "core/scoped_timer.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace opshock {

namespace {

// Steps of iterative refinement on the whole matrix after each block-elimination solve: the
// elimination loses accuracy where the border's scales differ from the leading block's by many
// orders of magnitude, and two steps recover it (the first corrects, the second confirms).
constexpr int kRefinementSteps = 2;
// A pivot of the equilibrated Schur complement (rows and columns scaled to unit largest
// entries) below this, times the border size, counts as zero: near the round-off of a k x k LU
// with O(1) entries.
constexpr double kSingularPivotPerBorderUnknown = 1e-14;
// Refinement stops when a residual exceeds this multiple of the previous one: the correction
// diverges (the factorization is too inaccurate to refine) instead of converging.
constexpr double kRefinementDivergenceRatio = 4.0;

}  // namespace

BorderedSolver::BorderedSolver(std::unique_ptr<SparseLinearSolver> inner, int border_size)
    : inner_(std::move(inner)), k_(border_size) {
  if (!inner_ || k_ < 1) throw std::invalid_argument("BorderedSolver: needs a backend and k >= 1");
}

void BorderedSolver::split_pattern(const CscMatrix& a) {
  const int m = a.rows - k_;
  pattern_.rows = a.rows;
  pattern_.cols = a.cols;
  pattern_.col_ptr = a.col_ptr;
  pattern_.row_index = a.row_index;
  pattern_.values.assign(a.row_index.size(), 0.0);
  a11_ = CscMatrix{};
  a11_.rows = a11_.cols = m;
  a11_.col_ptr.assign(static_cast<std::size_t>(m) + 1, 0);
  a11_source_.clear();
  for (int c = 0; c < m; ++c) {
    for (int s = a.col_ptr[c]; s < a.col_ptr[c + 1]; ++s)
      if (a.row_index[s] < m) {
        a11_.row_index.push_back(a.row_index[s]);
        a11_source_.push_back(s);
      }
    a11_.col_ptr[c + 1] = static_cast<int>(a11_.row_index.size());
  }
  a11_.values.assign(a11_.row_index.size(), 0.0);
}

FactorizationStatus BorderedSolver::factorize(const CscMatrix& a) {
  last_error_.clear();
  factorized_ = false;
  if (a.rows != a.cols || a.rows <= k_) {
    last_error_ = "bordered solver: the matrix must be square and larger than its border";
    return FactorizationStatus::kFailure;
  }
  if (!a.same_pattern(pattern_)) split_pattern(a);
  const int m = a.rows - k_;
  pattern_.values = a.values;  // kept for the refinement's residuals
  for (std::size_t i = 0; i < a11_source_.size(); ++i)
    a11_.values[i] = a.values[static_cast<std::size_t>(a11_source_[i])];

  const LinearSolverStats before = inner_->stats();
  const FactorizationStatus status = inner_->factorize(a11_);
  const LinearSolverStats& after = inner_->stats();
  stats_.analyses += after.analyses - before.analyses;
  stats_.analysis_time_s += after.analysis_time_s - before.analysis_time_s;
  if (status != FactorizationStatus::kSuccess) {
    last_error_ = "bordered solver, leading block: " + inner_->last_error();
    ++stats_.factorizations;
    stats_.factorization_time_s += after.factorization_time_s - before.factorization_time_s;
    return status;
  }
  ScopedTimer timer(stats_.factorization_time_s);
  stats_.factorization_time_s += after.factorization_time_s - before.factorization_time_s;
  ++stats_.factorizations;
  // The border blocks, dense.
  a12_.setZero(m, k_);
  a21_.setZero(k_, m);
  a22_.setZero(k_, k_);
  for (int c = 0; c < a.cols; ++c)
    for (int s = a.col_ptr[c]; s < a.col_ptr[c + 1]; ++s) {
      const int r = a.row_index[s];
      const double v = a.values[static_cast<std::size_t>(s)];
      if (r >= m && c >= m) a22_(r - m, c - m) = v;
      else if (r >= m) a21_(r - m, c) = v;
      else if (c >= m) a12_(r, c - m) = v;
    }
  x12_.resize(m, k_);
  for (int j = 0; j < k_; ++j) {
    Eigen::VectorXd col;
    if (!inner_->solve(a12_.col(j), col)) {
      last_error_ = "bordered solver, leading block solve: " + inner_->last_error();
      return FactorizationStatus::kFailure;
    }
    x12_.col(j) = col;
  }
  // Equilibrate the Schur complement (rows, then columns, to unit largest entries: the border
  // mixes units) and judge singularity by the pivots of the equilibrated matrix.
  Eigen::MatrixXd schur = a22_ - a21_ * x12_;
  schur_row_scale_ = schur.cwiseAbs().rowwise().maxCoeff().cwiseInverse();
  schur = schur_row_scale_.asDiagonal() * schur;
  schur_col_scale_ = schur.cwiseAbs().colwise().maxCoeff().transpose().cwiseInverse();
  schur = schur * schur_col_scale_.asDiagonal();
  if (!schur_row_scale_.allFinite() || !schur_col_scale_.allFinite()) {
    last_error_ = "bordered solver: the border's Schur complement has a zero row or column";
    return FactorizationStatus::kSingular;
  }
  schur_.compute(schur);
  const Eigen::VectorXd pivots = schur_.matrixLU().diagonal().cwiseAbs();
  if (pivots.minCoeff() <= kSingularPivotPerBorderUnknown * static_cast<double>(k_)) {
    last_error_ = "bordered solver: the border's Schur complement is singular";
    return FactorizationStatus::kSingular;
  }
  factorized_ = true;
  return FactorizationStatus::kSuccess;
}

bool BorderedSolver::ready_for(const Eigen::VectorXd& b, const char* what) {
  if (!factorized_) {
    last_error_ = std::string("bordered solver: ") + what + " without a successful factorization";
    return false;
  }
  if (b.size() != pattern_.rows) {
    last_error_ = "bordered solver: right-hand side has the wrong size";
    return false;
  }
  return true;
}

bool BorderedSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (!ready_for(b, "solve")) return false;
  ScopedTimer timer(stats_.solve_time_s);
  if (!solve_once(b, x)) return false;
  // Iterative refinement: x += A^-1 (b - A x).
  double previous = std::numeric_limits<double>::infinity();
  Eigen::VectorXd r(b.size()), d;
  for (int step = 0; step < kRefinementSteps; ++step) {
    r = b;
    for (int c = 0; c < pattern_.cols; ++c)
      for (int s = pattern_.col_ptr[c]; s < pattern_.col_ptr[c + 1]; ++s)
        r[pattern_.row_index[s]] -= pattern_.values[static_cast<std::size_t>(s)] * x[c];
    const double norm = r.lpNorm<Eigen::Infinity>();
    if (!(norm < kRefinementDivergenceRatio * previous) || norm == 0.0) break;
    previous = norm;
    if (!solve_once(r, d)) return false;
    x += d;
  }
  ++stats_.solves;
  return true;
}

bool BorderedSolver::precondition(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (!ready_for(b, "preconditioning")) return false;
  ScopedTimer timer(stats_.solve_time_s);
  if (!solve_once(b, x)) return false;
  ++stats_.preconditionings;
  return true;
}

bool BorderedSolver::solve_once(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  const int m = pattern_.rows - k_;
  Eigen::VectorXd y1;
  if (!inner_->solve(b.head(m), y1)) {
    last_error_ = "bordered solver, leading block solve: " + inner_->last_error();
    return false;
  }
  const Eigen::VectorXd x2 = schur_col_scale_.cwiseProduct(
      schur_.solve(schur_row_scale_.cwiseProduct(b.tail(k_) - a21_ * y1)));
  x.resize(b.size());
  x.head(m) = y1 - x12_ * x2;
  x.tail(k_) = x2;
  return true;
}

}  // namespace opshock
