#include "solvers/umfpack_solver.hpp"

#include "core/scoped_timer.hpp"
#include "solvers/memory_limit.hpp"

#include <umfpack.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

namespace opshock {

namespace {

// sum over e in [begin, end) of value[e] y[index[e]], in four independent partial sums: one sum
// is a chain of dependent additions, latency-bound, and a row of L or U holds tens of entries.
inline double sparse_dot(int begin, int end, const int* index, const double* value,
                         const double* y) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int e = begin;
  for (; e + 4 <= end; e += 4) {
    s0 += value[e] * y[index[e]];
    s1 += value[e + 1] * y[index[e + 1]];
    s2 += value[e + 2] * y[index[e + 2]];
    s3 += value[e + 3] * y[index[e + 3]];
  }
  for (; e < end; ++e) s0 += value[e] * y[index[e]];
  return (s0 + s1) + (s2 + s3);
}

}  // namespace

UmfpackSolver::UmfpackSolver(UmfpackOrdering ordering)
    : ordering_(ordering), control_(UMFPACK_CONTROL) {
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
  lu_.ready = false;
}

UmfpackSolver::Extraction UmfpackSolver::extract_factors() {
  int lnz = 0, unz = 0, n_row = 0, n_col = 0, nz_udiag = 0;
  if (umfpack_di_get_lunz(&lnz, &unz, &n_row, &n_col, &nz_udiag, numeric_) != UMFPACK_OK ||
      n_row != n_col)
    return Extraction::kRefused;
  const auto n = static_cast<std::size_t>(n_row);
  lu_.l_ptr.resize(n + 1);
  lu_.l_col.resize(static_cast<std::size_t>(lnz));
  lu_.l_val.resize(static_cast<std::size_t>(lnz));
  raw_u_ptr_.resize(n + 1);
  raw_u_row_.resize(static_cast<std::size_t>(unz));
  raw_u_val_.resize(static_cast<std::size_t>(unz));
  lu_.p.resize(n);
  lu_.q.resize(n);
  lu_.rs.resize(n);
  lu_.u_inverse_diagonal.resize(n);
  int recip = 0;
  if (umfpack_di_get_numeric(lu_.l_ptr.data(), lu_.l_col.data(), lu_.l_val.data(),
                             raw_u_ptr_.data(), raw_u_row_.data(), raw_u_val_.data(),
                             lu_.p.data(), lu_.q.data(), lu_.u_inverse_diagonal.data(), &recip,
                             lu_.rs.data(), numeric_) != UMFPACK_OK)
    return Extraction::kRefused;
  lu_.recip = recip != 0;
  // L by rows as UMFPACK gives it, each row's diagonal (one) its last entry: the sweep stops
  // before it.
  for (std::size_t i = 0; i < n; ++i) {
    const int last = lu_.l_ptr[i + 1] - 1;
    if (last < lu_.l_ptr[i] || lu_.l_col[static_cast<std::size_t>(last)] != static_cast<int>(i))
      return Extraction::kRefused;
  }
  // U by rows (the transpose of its column form), without the diagonal.
  lu_.u_ptr.assign(n + 1, 0);
  for (std::size_t j = 0; j < n; ++j)
    for (int e = raw_u_ptr_[j]; e < raw_u_ptr_[j + 1]; ++e) {
      const int i = raw_u_row_[static_cast<std::size_t>(e)];
      if (static_cast<std::size_t>(i) != j) ++lu_.u_ptr[static_cast<std::size_t>(i) + 1];
    }
  for (std::size_t i = 0; i < n; ++i) lu_.u_ptr[i + 1] += lu_.u_ptr[i];
  lu_.u_row.resize(static_cast<std::size_t>(lu_.u_ptr[n]));
  lu_.u_val.resize(static_cast<std::size_t>(lu_.u_ptr[n]));
  next_slot_.assign(lu_.u_ptr.begin(), lu_.u_ptr.end() - 1);
  for (std::size_t j = 0; j < n; ++j)
    for (int e = raw_u_ptr_[j]; e < raw_u_ptr_[j + 1]; ++e) {
      const auto i = static_cast<std::size_t>(raw_u_row_[static_cast<std::size_t>(e)]);
      if (i == j) continue;
      const auto slot = static_cast<std::size_t>(next_slot_[i]++);
      lu_.u_row[slot] = static_cast<int>(j);
      lu_.u_val[slot] = raw_u_val_[static_cast<std::size_t>(e)];
    }
  for (std::size_t k = 0; k < n; ++k) {
    const double d = lu_.u_inverse_diagonal[k];
    if (!(d != 0.0) || !std::isfinite(d)) return Extraction::kBadPivot;
    lu_.u_inverse_diagonal[k] = 1.0 / d;
  }
  lu_.ready = true;
  return Extraction::kCopied;
}

double UmfpackSolver::factor_entries() const {
  if (!lu_.ready) return 0.0;
  return static_cast<double>(lu_.l_val.size() + lu_.u_val.size() + lu_.u_inverse_diagonal.size());
}

double UmfpackSolver::copy_bytes() const {
  const auto bytes = [](const auto& v) {
    using Value = typename std::decay_t<decltype(v)>::value_type;
    return static_cast<double>(v.capacity() * sizeof(Value));
  };
  return bytes(lu_.l_ptr) + bytes(lu_.l_col) + bytes(lu_.l_val) + bytes(lu_.u_ptr) +
         bytes(lu_.u_row) + bytes(lu_.u_val) + bytes(lu_.u_inverse_diagonal) + bytes(lu_.p) +
         bytes(lu_.q) + bytes(lu_.rs) + bytes(raw_u_ptr_) + bytes(raw_u_row_) +
         bytes(raw_u_val_) + bytes(next_slot_);
}

// The factorization's memory from the symbolic analysis, before the numeric factorization
// allocates it. With the symmetric strategy (UMFPACK's choice for the structurally symmetric
// Reynolds Jacobian) the factors hold Info[UMFPACK_SYMMETRIC_LUNZ] entries (AMD on A + A');
// lu_bytes_of_entries counts UMFPACK's factors, its frontal work space and the copies solved
// with (UMFPACK reported 9-11 bytes an entry at its own peak on 64 x 56 to 512 x 448 cells).
// Its own peak estimate assumes unsymmetric pivoting and was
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
    const bool metis = ordering_ == UmfpackOrdering::kMetis ||
                       (ordering_ == UmfpackOrdering::kBySize && a.rows >= kMetisMinimumRows);
    control_[UMFPACK_ORDERING] = metis ? UMFPACK_ORDERING_METIS : UMFPACK_ORDERING_AMD;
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
  const double unit_bytes = info[UMFPACK_SIZE_OF_UNIT];
  stats_.memory_peak_bytes =
      std::max(stats_.memory_peak_bytes, info[UMFPACK_PEAK_MEMORY] * unit_bytes);
  const double numeric_bytes = info[UMFPACK_NUMERIC_SIZE] * unit_bytes;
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
  {
    ScopedTimer timer(stats_.factorization_time_s);
    const Extraction extraction = extract_factors();
    // UMFPACK's factors and their copies are held together until it frees its own.
    if (extraction == Extraction::kCopied)
      stats_.memory_peak_bytes =
          std::max(stats_.memory_peak_bytes, numeric_bytes + copy_bytes());
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    numeric_ = nullptr;
    if (extraction == Extraction::kBadPivot) {
      lu_.ready = false;
      last_error_ = "UMFPACK: a pivot of U is zero or not finite (a matrix with NaN or Inf?)";
      return FactorizationStatus::kSingular;
    }
    if (extraction == Extraction::kRefused) {
      lu_.ready = false;
      last_error_ = "UMFPACK: the factors could not be copied out of the Numeric object";
      return FactorizationStatus::kFailure;
    }
  }
  return FactorizationStatus::kSuccess;
}

bool UmfpackSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (!lu_.ready) {
    last_error_ = "UMFPACK: solve without a successful factorization";
    return false;
  }
  const auto n = static_cast<Eigen::Index>(lu_.p.size());
  if (b.size() != n) {
    last_error_ = "UMFPACK: right-hand side has the wrong size";
    return false;
  }
  ScopedTimer timer(stats_.solve_time_s);
  // y = P R b, then L y' = y forward (by rows), then U z = y' backward (by columns), x = Q z.
  work_.resize(static_cast<std::size_t>(n));
  double* y = work_.data();
  const int* p = lu_.p.data();
  const double* rs = lu_.rs.data();
  if (lu_.recip)
    for (Eigen::Index k = 0; k < n; ++k) y[k] = b[p[k]] * rs[p[k]];
  else
    for (Eigen::Index k = 0; k < n; ++k) y[k] = b[p[k]] / rs[p[k]];
  const int* lp = lu_.l_ptr.data();
  const int* lj = lu_.l_col.data();
  const double* lx = lu_.l_val.data();
  for (Eigen::Index i = 0; i < n; ++i) y[i] -= sparse_dot(lp[i], lp[i + 1] - 1, lj, lx, y);
  const int* up = lu_.u_ptr.data();
  const int* ui = lu_.u_row.data();
  const double* ux = lu_.u_val.data();
  const double* inverse_diagonal = lu_.u_inverse_diagonal.data();
  for (Eigen::Index i = n - 1; i >= 0; --i)
    y[i] = (y[i] - sparse_dot(up[i], up[i + 1], ui, ux, y)) * inverse_diagonal[i];
  x.resize(n);
  const int* q = lu_.q.data();
  for (Eigen::Index k = 0; k < n; ++k) x[q[k]] = y[k];
  ++stats_.solves;
  return true;
}

}  // namespace opshock
