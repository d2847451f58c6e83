#include "solvers/analysis/shock_partition.hpp"

namespace opshock {

Partition air_bearing_structure_partition(const ShockSystem& system) {
  const ShockSystemLayout& l = system.layout();
  Partition p;
  p.first_name = "air-bearing";
  p.second_name = "structure";
  for (int i = l.pressure; i < l.pressure + system.reynolds().cells(); ++i) p.first.push_back(i);
  for (int i = l.loads; i < l.loads + 3; ++i) p.first.push_back(i);
  // The structural unknowns are the contiguous range from the suspension's modes to r (with
  // the suspension contacts' loads h between the disk's modes and the slider).
  for (int i = l.suspension_q; i < l.relative + 3; ++i) p.second.push_back(i);
  const double half_length_m = 0.5 * system.reynolds().slider().params().length_m;
  p.interface = {l.relative, l.relative + 1, l.relative + 2};
  p.interface_length_m = {1.0, half_length_m, half_length_m};
  return p;
}

}  // namespace opshock
