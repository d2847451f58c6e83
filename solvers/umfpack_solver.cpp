#include "solvers/umfpack_solver.hpp"

#include "core/scoped_timer.hpp"
#include "solvers/memory_limit.hpp"

#include <umfpack.h>

#include <algorithm>
#include <string>

namespace opshock {

UmfpackSolver::UmfpackSolver() : control_(UMFPACK_CONTROL) {
  umfpack_di_defaults(control_.data());
  // No iterative refinement: Newton corrects the linear error itself, and refinement would
  // need the matrix to outlive factorize().
  control_[UMFPACK_IRSTEP] = 0;
}

UmfpackSolver::~UmfpackSolver() {
  free_numeric();
  free_symbolic();
}

void UmfpackSolver::free_symbolic() {
  if (symbolic_) umfpack_di_free_symbolic(&symbolic_);
  symbolic_ = nullptr;
}

void UmfpackSolver::free_numeric() {
  if (numeric_) umfpack_di_free_numeric(&numeric_);
  numeric_ = nullptr;
}

// The factorization's memory from the symbolic analysis, before the numeric factorization
// allocates it. With the symmetric strategy (UMFPACK's choice for the structurally symmetric
// Reynolds Jacobian) the factors hold Info[UMFPACK_SYMMETRIC_LUNZ] entries (AMD on A + A'); 12
// bytes an entry (a value and a row index) and half as much again for the frontal work space
// bound what UMFPACK reports after the factorization (measured on 64 x 56 to 512 x 448 cells:
// 9-11 bytes an entry at its peak). Its own peak estimate assumes unsymmetric pivoting and was
// 10-30 times the actual peak there, so it is used only with the unsymmetric strategy.
void UmfpackSolver::check_memory(const CscMatrix& a, const double* info) {
  const bool symmetric = info[UMFPACK_STRATEGY_USED] == UMFPACK_STRATEGY_SYMMETRIC;
  const double lu_entries = info[UMFPACK_SYMMETRIC_LUNZ];
  const double estimate =
      symmetric && lu_entries > 0.0
          ? lu_bytes_of_entries(lu_entries, static_cast<double>(a.rows))
          : info[UMFPACK_PEAK_MEMORY_ESTIMATE] * info[UMFPACK_SIZE_OF_UNIT];
  stats_.memory_estimate_bytes = estimate;
  if (estimate > memory_limit().bytes) {
    free_symbolic();
    throw MemoryLimitExceeded(estimate, a.rows,
                              symmetric ? "UMFPACK's symbolic analysis: " +
                                              std::to_string(static_cast<long long>(lu_entries)) +
                                              " entries in L and U"
                                        : "UMFPACK's symbolic analysis, unsymmetric pivoting");
  }
}

FactorizationStatus UmfpackSolver::factorize(const CscMatrix& a) {
  last_error_.clear();
  free_numeric();
  if (a.rows != a.cols) {
    last_error_ = "UMFPACK: matrix is not square";
    return FactorizationStatus::kFailure;
  }
  double info[UMFPACK_INFO];
  if (!symbolic_ || !a.same_pattern(analysed_pattern_)) {
    free_symbolic();
    ScopedTimer timer(stats_.analysis_time_s);
    const int status = umfpack_di_symbolic(a.rows, a.cols, a.col_ptr.data(), a.row_index.data(),
                                           a.values.data(), &symbolic_, control_.data(), info);
    ++stats_.analyses;
    if (status != UMFPACK_OK) {
      symbolic_ = nullptr;
      last_error_ = "UMFPACK symbolic analysis failed, status " + std::to_string(status);
      return FactorizationStatus::kFailure;
    }
    check_memory(a, info);
    analysed_pattern_.rows = a.rows;
    analysed_pattern_.cols = a.cols;
    analysed_pattern_.col_ptr = a.col_ptr;
    analysed_pattern_.row_index = a.row_index;
  }
  int status;
  {
    ScopedTimer timer(stats_.factorization_time_s);
    status = umfpack_di_numeric(a.col_ptr.data(), a.row_index.data(), a.values.data(), symbolic_,
                                &numeric_, control_.data(), info);
    ++stats_.factorizations;
  }
  stats_.memory_peak_bytes =
      std::max(stats_.memory_peak_bytes, info[UMFPACK_PEAK_MEMORY] * info[UMFPACK_SIZE_OF_UNIT]);
  if (status == UMFPACK_WARNING_singular_matrix) {
    free_numeric();
    last_error_ = "UMFPACK: matrix is singular";
    return FactorizationStatus::kSingular;
  }
  if (status != UMFPACK_OK) {
    free_numeric();
    last_error_ = "UMFPACK numeric factorization failed, status " + std::to_string(status);
    return FactorizationStatus::kFailure;
  }
  return FactorizationStatus::kSuccess;
}

bool UmfpackSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (!numeric_) {
    last_error_ = "UMFPACK: solve without a successful factorization";
    return false;
  }
  if (b.size() != analysed_pattern_.rows) {
    last_error_ = "UMFPACK: right-hand side has the wrong size";
    return false;
  }
  x.resize(b.size());
  ScopedTimer timer(stats_.solve_time_s);
  double info[UMFPACK_INFO];
  // With IRSTEP = 0 UMFPACK does not read the matrix values; it still wants the arrays.
  static_assert(sizeof(int) == 4, "UMFPACK di interface expects 32-bit int");
  const int status =
      umfpack_di_solve(UMFPACK_A, analysed_pattern_.col_ptr.data(),
                       analysed_pattern_.row_index.data(), nullptr, x.data(), b.data(), numeric_,
                       control_.data(), info);
  ++stats_.solves;
  if (status != UMFPACK_OK) {
    last_error_ = "UMFPACK solve failed, status " + std::to_string(status);
    return false;
  }
  return true;
}

}  // namespace opshock
