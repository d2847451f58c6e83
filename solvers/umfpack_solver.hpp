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
// unsymmetric pattern), UMFPACK's default, or METIS nested dissection (of A + A' or A' A).
enum class UmfpackOrdering { kAmd, kMetis };

class UmfpackSolver final : public SparseLinearSolver {
 public:
  explicit UmfpackSolver(UmfpackOrdering ordering = UmfpackOrdering::kAmd);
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
