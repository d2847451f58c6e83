#pragma once
// The rounding level of a system's scaled residual at a state, for tests that follow Newton
// down to it (its convergence rates mean nothing below it).

#include "core/csc_matrix.hpp"
#include "core/nonlinear_system.hpp"

#include <Eigen/Core>

#include <cmath>
#include <limits>

namespace opshock::test_support {

// Each row's residual is a sum of terms of size ~ sum_j |J_ij x_j| (the cavity rows' Poiseuille
// terms, with H^3 ~ 1e6 times the pad's, cancel to far below their size), so rounding leaves
// eps * max_i sum_j |J_ij x_j| / scale_i.
inline double residual_rounding_level(NonlinearSystem& system, const Eigen::VectorXd& x) {
  CscMatrix j = build_jacobian_pattern(system);
  Eigen::VectorXd r(system.size());
  system.evaluate(x, r, &j);
  Eigen::VectorXd terms = Eigen::VectorXd::Zero(system.size());
  for (int col = 0; col < j.cols; ++col)
    for (int k = j.col_ptr[col]; k < j.col_ptr[col + 1]; ++k)
      terms[j.row_index[k]] += std::abs(j.values[k] * x[col]);
  return std::numeric_limits<double>::epsilon() *
         terms.cwiseQuotient(system.residual_scale()).maxCoeff();
}

}  // namespace opshock::test_support
