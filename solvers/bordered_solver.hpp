#pragma once
// A sparse system with a dense border, solved by exact block elimination:
//   [A11 A12] [x1]   [b1]      A11: n - k leading unknowns, sparse (the Reynolds stencil);
//   [A21 A22] [x2] = [b2]      k border unknowns coupled to all of them (slider attitude,
//                               structural coordinates), k small.
// A11 is factorized by a sparse backend (its symbolic analysis reused while the pattern stays),
// then X = A11^-1 A12 (k solves) and the Schur complement S = A22 - A21 X (dense k x k).
// Factorizing the whole matrix instead lets the border's dense rows and columns fill the
// factors: on the 129 x 129 flying-attitude Jacobian UMFPACK needs ~40x the flops of A11
// alone. The border's unknowns may differ from the rest by many orders of magnitude (loads in
// N beside pressures and attitudes in m): S is equilibrated (rows, then columns, to unit
// largest entries) and factorized by LU with full pivoting, singular when a pivot of the
// equilibrated S is below round-off; every solve is followed by up to two steps of iterative
// refinement on the whole matrix, which recover the accuracy the elimination loses.

#include "solvers/linear_solver.hpp"

#include <Eigen/Dense>

#include <memory>
#include <vector>

namespace opshock {

class BorderedSolver final : public SparseLinearSolver {
 public:
  BorderedSolver(std::unique_ptr<SparseLinearSolver> inner, int border_size);

  FactorizationStatus factorize(const CscMatrix& a) override;
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  // The block elimination without refinement.
  bool precondition(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  LinearSolverKind type() const override { return inner_->type(); }
  int border_size() const { return k_; }

 private:
  void split_pattern(const CscMatrix& a);

  std::unique_ptr<SparseLinearSolver> inner_;
  int k_;
  CscMatrix pattern_;            // the full pattern last split (values unused)
  CscMatrix a11_;                // leading block; its values refreshed on each factorize
  std::vector<int> a11_source_;  // a11_.values[i] = a.values[a11_source_[i]]
  Eigen::MatrixXd a12_, a21_, a22_, x12_;
  Eigen::FullPivLU<Eigen::MatrixXd> schur_;  // of the equilibrated Schur complement
  Eigen::VectorXd schur_row_scale_, schur_col_scale_;
  // False (with last_error_) without a factorization or for a right-hand side of the wrong
  // size; `what` names the operation in the message.
  bool ready_for(const Eigen::VectorXd& b, const char* what);
  bool solve_once(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  bool factorized_ = false;
};

}  // namespace opshock
