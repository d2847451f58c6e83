#include "solvers/gmres.hpp"

#include "core/option_check.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace opshock {

namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  require_option(ok, "GmresOptions", field, value, rule);
}

}  // namespace

void GmresOptions::validate() const {
  require(restart >= 1, "restart", restart, ">= 1");
  require(max_iterations >= 1, "max_iterations", max_iterations, ">= 1");
  require(absolute_tolerance >= 0.0, "absolute_tolerance", absolute_tolerance, ">= 0");
  require(relative_tolerance >= 0.0 && relative_tolerance < 1.0, "relative_tolerance",
          relative_tolerance, "in [0, 1)");
}

std::string to_string(GmresStatus status) {
  switch (status) {
    case GmresStatus::kConverged: return "converged";
    case GmresStatus::kMaxIterations: return "maximum iterations reached";
    case GmresStatus::kPreconditionerFailure: return "preconditioner failure";
  }
  return "unknown";
}

GmresSummary gmres(const LinearOperator& a, const Preconditioner& m_inverse,
                   const Eigen::VectorXd& b, const Eigen::VectorXd& weights, Eigen::VectorXd& x,
                   const GmresOptions& options) {
  options.validate();
  const Eigen::Index n = b.size();
  if (x.size() != n || weights.size() != n)
    throw std::invalid_argument("gmres: x, b and weights must have the same size");
  const int m = options.restart;
  GmresSummary summary;

  // The weighted residual W (b - A x).
  Eigen::VectorXd ax(n);
  const auto weighted_residual = [&](Eigen::VectorXd& r) {
    a(x, ax);
    r = weights.cwiseProduct(b - ax);
  };
  Eigen::VectorXd r(n);
  weighted_residual(r);
  double beta = r.norm();
  summary.initial_residual_norm = beta;
  const double target =
      std::max(options.absolute_tolerance, options.relative_tolerance * beta);

  Eigen::MatrixXd v(n, m + 1), z(n, m);  // Arnoldi basis of W A M^-1 W^-1, z_j = M^-1 W^-1 v_j
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(m + 1, m);
  Eigen::VectorXd g(m + 1), cs(m), sn(m), w(n), zj(n), coeffs;
  const Eigen::VectorXd inverse_weights = weights.cwiseInverse();

  while (beta > target && summary.iterations < options.max_iterations) {
    if (summary.iterations > 0) ++summary.restarts;
    v.col(0) = r / beta;
    g.setZero();
    g[0] = beta;
    h.setZero();
    int j = 0;  // columns of this cycle
    for (; j < m && summary.iterations < options.max_iterations; ++j) {
      if (!m_inverse(inverse_weights.cwiseProduct(v.col(j)), zj)) {
        summary.status = GmresStatus::kPreconditionerFailure;
        return summary;
      }
      z.col(j) = zj;
      a(zj, w);
      w = weights.cwiseProduct(w);
      ++summary.iterations;
      // Classical Gram-Schmidt, twice ("twice is enough": Giraud et al. 2005).
      for (int pass = 0; pass < 2; ++pass) {
        coeffs = v.leftCols(j + 1).transpose() * w;
        w -= v.leftCols(j + 1) * coeffs;
        h.col(j).head(j + 1) += coeffs;
      }
      h(j + 1, j) = w.norm();
      const bool breakdown = !(h(j + 1, j) > 0.0);  // A M^-1 v_j lies in the basis: exact
      if (!breakdown) v.col(j + 1) = w / h(j + 1, j);
      // Apply the earlier rotations to the new column, then zero its subdiagonal.
      for (int i = 0; i < j; ++i) {
        const double t = cs[i] * h(i, j) + sn[i] * h(i + 1, j);
        h(i + 1, j) = -sn[i] * h(i, j) + cs[i] * h(i + 1, j);
        h(i, j) = t;
      }
      const double rho = std::hypot(h(j, j), h(j + 1, j));
      cs[j] = rho > 0.0 ? h(j, j) / rho : 1.0;
      sn[j] = rho > 0.0 ? h(j + 1, j) / rho : 0.0;
      h(j, j) = rho;
      h(j + 1, j) = 0.0;
      g[j + 1] = -sn[j] * g[j];
      g[j] *= cs[j];
      if (std::abs(g[j + 1]) <= target || breakdown) {
        ++j;
        break;
      }
    }
    // x += Z y with R y = g (the rotated Hessenberg's upper triangle).
    if (j > 0) {
      const Eigen::VectorXd y =
          h.topLeftCorner(j, j).triangularView<Eigen::Upper>().solve(g.head(j));
      x += z.leftCols(j) * y;
    }
    weighted_residual(r);  // the true residual, against the drift of the recurrence
    beta = r.norm();
  }
  summary.residual_norm = beta;
  summary.status = beta <= target ? GmresStatus::kConverged : GmresStatus::kMaxIterations;
  return summary;
}

}  // namespace opshock
