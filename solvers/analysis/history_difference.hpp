#pragma once
// The difference of two shock runs' histories, for comparing couplings, tolerances or linear
// paths on the same case.

#include "solvers/analysis/shock_run.hpp"

#include <limits>
#include <vector>

namespace opshock {

// Largest |a - b| of the nominal fly height (m) over a's rows up to t_max_s, b interpolated
// linearly onto a's times (and held at its first and last rows outside them). Throws
// std::invalid_argument when b has no row.
double max_fly_height_difference_m(
    const std::vector<ShockHistoryRow>& a, const std::vector<ShockHistoryRow>& b,
    double t_max_s = std::numeric_limits<double>::infinity());

}  // namespace opshock
