#pragma once
// One interface for the sparse direct solvers: factorize(A) then solve(b). The symbolic
// analysis (fill-reducing ordering, elimination tree) is done once per sparsity pattern and
// reused while the pattern is unchanged; a new pattern triggers a new analysis.

#include "core/config_enums.hpp"  // LinearSolverKind: the config key solver.linear_solver
#include "core/csc_matrix.hpp"

#include <Eigen/Core>

#include <memory>
#include <string>

namespace opshock {

// Expected numerical outcomes of a factorization: the caller handles them (cut a step, ...).
enum class FactorizationStatus {
  kSuccess,
  kSingular,             // LU found a zero pivot (UMFPACK warning singular matrix)
  kNotPositiveDefinite,  // Cholesky failed: the matrix is not SPD
  kFailure,              // any other backend error (out of memory, invalid matrix)
};
std::string to_string(FactorizationStatus status);

struct LinearSolverStats {
  int analyses = 0;
  int factorizations = 0;
  int solves = 0;
  int preconditionings = 0;  // precondition() calls
  double analysis_time_s = 0.0;
  double factorization_time_s = 0.0;
  double solve_time_s = 0.0;
  // UMFPACK: the memory its last symbolic analysis said the factorization needs (checked
  // against memory_limit() before the numeric factorization), and the largest it reported
  // using (bytes; 0 for the other backends).
  double memory_estimate_bytes = 0.0;
  double memory_peak_bytes = 0.0;
};

class SparseLinearSolver {
 public:
  virtual ~SparseLinearSolver() = default;

  // Factorizes A (square). The symbolic analysis is redone only when A's pattern differs from
  // the one last analysed. A non-success status leaves no usable factorization.
  virtual FactorizationStatus factorize(const CscMatrix& a) = 0;

  // Solves A x = b with the last successful factorization. Returns false if there is none or
  // the backend reports an error.
  virtual bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;

  // x ~ A^-1 b with the last successful factorization, as a Krylov method's preconditioner: a
  // backend may skip work that only sharpens x (BorderedSolver skips its refinement steps).
  // Counted in stats().preconditionings, timed in solve_time_s.
  virtual bool precondition(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    const int solves = stats_.solves;
    const bool ok = solve(b, x);
    stats_.solves = solves;
    ++stats_.preconditionings;
    return ok;
  }

  virtual LinearSolverKind type() const = 0;
  // Backend's message of the last failure ("" after success).
  const std::string& last_error() const { return last_error_; }
  const LinearSolverStats& stats() const { return stats_; }

 protected:
  LinearSolverStats stats_;
  std::string last_error_;
};

// CHOLMOD reads only the upper triangle (stype = 1) of the full symmetric matrix it is given.
// With border_size k > 0 the backend factorizes the leading block and the last k unknowns are
// eliminated densely (BorderedSolver): for systems whose last unknowns couple to all others.
std::unique_ptr<SparseLinearSolver> make_linear_solver(LinearSolverKind type, int border_size = 0);

}  // namespace opshock
