#include "solvers/analysis/history_difference.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace opshock {

double max_fly_height_difference_m(const std::vector<ShockHistoryRow>& a,
                                   const std::vector<ShockHistoryRow>& b, double t_max_s) {
  if (b.empty())
    throw std::invalid_argument("max_fly_height_difference_m: the second history has no row");
  double worst = 0.0;
  std::size_t j = 1;
  for (const ShockHistoryRow& row : a) {
    if (row.time_s > t_max_s) break;
    double fh = b.front().nominal_fly_height_m;
    if (b.size() > 1) {
      while (j + 1 < b.size() && b[j].time_s < row.time_s) ++j;
      const ShockHistoryRow &b0 = b[j - 1], &b1 = b[j];
      const double w = std::clamp((row.time_s - b0.time_s) / (b1.time_s - b0.time_s), 0.0, 1.0);
      fh = (1.0 - w) * b0.nominal_fly_height_m + w * b1.nominal_fly_height_m;
    }
    worst = std::max(worst, std::abs(row.nominal_fly_height_m - fh));
  }
  return worst;
}

}  // namespace opshock
