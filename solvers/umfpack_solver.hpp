#pragma once
// UMFPACK (unsymmetric multifrontal LU) behind SparseLinearSolver. The factors are copied out
// of UMFPACK's Numeric object after each factorization (P R A Q = L U, both by rows) and the
// solves are two plain sparse triangular sweeps over them, row by row: UMFPACK's own solve
// walks its frontal-matrix storage and took about 2.7 ns an entry of L and U on the shock
// step's Jacobian, the sweeps about a third of that on a quiet machine (bench_linear_solvers,
// BM_Solve; docs/performance.md). The Numeric object is freed once its factors are copied.

#include "solvers/linear_solver.hpp"

#include <vector>

namespace opshock {

// UMFPACK's fill-reducing column ordering (Control[UMFPACK_ORDERING]): AMD (COLAMD for an
// unsymmetric pattern), UMFPACK's default, or METIS nested dissection (of A + A' or A' A);
// kBySize: AMD below kMetisMinimumRows rows, METIS from it.
enum class UmfpackOrdering { kBySize, kAmd, kMetis };

// From this many rows kBySize orders with METIS. The bordered flying-attitude Jacobian's
// leading block (bench_steady_flying, BM_BorderedOrdering; docs/performance.md, "Orderings"):
// on 128 x 112 cells (14 336 rows) METIS's factors hold 7 % fewer entries but its
// factorization and solves are no faster and its analysis is 6 times slower (and the default
// run keeps its history); on 256 x 224 (57 344 rows) and 512 x 448 its factors hold 14 % and
// 24 % fewer entries and its solves take 12-15 % less time. 2^15 lies between.
inline constexpr int kMetisMinimumRows = 32768;

class UmfpackSolver final : public SparseLinearSolver {
 public:
  explicit UmfpackSolver(UmfpackOrdering ordering = UmfpackOrdering::kBySize);
  ~UmfpackSolver() override;
  UmfpackSolver(const UmfpackSolver&) = delete;
  UmfpackSolver& operator=(const UmfpackSolver&) = delete;

  FactorizationStatus factorize(const CscMatrix& a) override;
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  LinearSolverKind type() const override { return LinearSolverKind::kUmfpack; }
  // Entries of the last factorization's L and U (diagonals included); 0 without one.
  double factor_entries() const;

 private:
  void free_symbolic();
  // Throws MemoryLimitExceeded when the factorization analysed (`info` of the symbolic
  // analysis) would need more than memory_limit().
  void check_memory(const CscMatrix& a, const double* info);
  void free_numeric();
  // Copies the factors of numeric_ into lu_ (factorize() frees numeric_ after it).
  enum class Extraction {
    kCopied,
    kBadPivot,  // a diagonal entry of U is zero or not finite
    kRefused,   // UMFPACK's get_lunz or get_numeric failed, or L's rows are not as documented
  };
  Extraction extract_factors();
  double copy_bytes() const;  // held by the copies of the factors and their work arrays

  // P R A Q = L U: L unit lower triangular by rows, each row's diagonal its last entry, and U
  // upper triangular by rows without its diagonal (kept inverted apart); row p[k] of A the k-th
  // pivot row, column q[k] the k-th pivot column, R the row scaling (multiply by rs, or divide
  // when !recip).
  struct Factors {
    std::vector<int> l_ptr, l_col, u_ptr, u_row, p, q;
    std::vector<double> l_val, u_val, u_inverse_diagonal, rs;
    bool recip = false;
    bool ready = false;
  };

  UmfpackOrdering ordering_;
  std::vector<double> control_;
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  CscMatrix analysed_pattern_;  // pattern of the symbolic analysis (values unused)
  Factors lu_;
  std::vector<int> raw_u_ptr_, raw_u_row_;  // U by columns, as get_numeric gives it
  std::vector<double> raw_u_val_;
  std::vector<int> next_slot_;  // transposing U
  std::vector<double> work_;
};

}  // namespace opshock
