#pragma once
// UMFPACK (unsymmetric multifrontal LU) behind SparseLinearSolver.

#include "solvers/linear_solver.hpp"

#include <vector>

namespace opshock {

class UmfpackSolver final : public SparseLinearSolver {
 public:
  UmfpackSolver();
  ~UmfpackSolver() override;
  UmfpackSolver(const UmfpackSolver&) = delete;
  UmfpackSolver& operator=(const UmfpackSolver&) = delete;

  FactorizationStatus factorize(const CscMatrix& a) override;
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  LinearSolverKind type() const override { return LinearSolverKind::kUmfpack; }

 private:
  void free_symbolic();
  // Throws MemoryLimitExceeded when the factorization analysed (`info` of the symbolic
  // analysis) would need more than memory_limit().
  void check_memory(const CscMatrix& a, const double* info);
  void free_numeric();

  std::vector<double> control_;
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  CscMatrix analysed_pattern_;  // pattern of the symbolic analysis (values unused)
};

}  // namespace opshock
