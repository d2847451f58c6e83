#pragma once
// Restarted right-preconditioned GMRES in its flexible form (FGMRES, Saad 1993, SIAM J. Sci.
// Comput. 14(2)) for A x = b with an approximate inverse M^-1 of A. Right preconditioning
// minimizes the true residual b - A x, here in the weighted norm ||W (b - A x)||_2 with a
// positive diagonal W (e.g. Newton's residual scales, so the Krylov residual is measured as
// Newton's is). The flexible form keeps the preconditioned vectors z_j = M^-1 v_j, so M^-1 may
// vary slightly between applications (an inner iterative refinement). Arnoldi is orthogonalized
// by classical Gram-Schmidt applied twice, the least-squares problem by Givens rotations.

#include <Eigen/Core>

#include <functional>
#include <string>

namespace opshock {

struct GmresOptions {
  int restart = 10;         // Krylov vectors per cycle (m)
  int max_iterations = 30;  // preconditioned matrix-vector products over all cycles
  // Converged when ||W r||_2 <= max(absolute_tolerance, relative_tolerance ||W r_0||_2),
  // r = b - A x, r_0 at the initial guess.
  double absolute_tolerance = 0.0;
  double relative_tolerance = 1e-10;

  void validate() const;  // throws std::invalid_argument naming the bad field and value
};

enum class GmresStatus {
  kConverged,
  kMaxIterations,          // the tolerance was not reached in max_iterations
  kPreconditionerFailure,  // M^-1 reported a failure
};
std::string to_string(GmresStatus status);

struct GmresSummary {
  GmresStatus status = GmresStatus::kMaxIterations;
  int iterations = 0;                   // products A z_j (= applications of M^-1)
  int restarts = 0;                     // cycles begun after the first
  double initial_residual_norm = 0.0;   // ||W (b - A x_0)||_2
  double residual_norm = 0.0;           // ||W (b - A x)||_2 of the returned x, recomputed
  bool converged() const { return status == GmresStatus::kConverged; }
};

// out = A in.
using LinearOperator = std::function<void(const Eigen::VectorXd& in, Eigen::VectorXd& out)>;
// out ~ A^-1 in; false on failure.
using Preconditioner = std::function<bool(const Eigen::VectorXd& in, Eigen::VectorXd& out)>;

// Solves A x = b from the initial guess x (updated in place; sized like b). `weights` is the
// diagonal of W (positive, sized like b).
GmresSummary gmres(const LinearOperator& a, const Preconditioner& m_inverse,
                   const Eigen::VectorXd& b, const Eigen::VectorXd& weights, Eigen::VectorXd& x,
                   const GmresOptions& options);

}  // namespace opshock
