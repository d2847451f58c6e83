#pragma once
// The disk surface velocity seen by the slider: rigid rotation of the disk at `rpm`, the slider
// centre at `radius_m` from the spindle axis, its x axis turned by the skew angle from the
// disk's tangential direction (positive skew turns x toward the outer diameter). The disk
// turns so that at zero skew its surface moves from the leading edge (x = 0) to the trailing
// edge (x = L) at speed omega * r, and y points toward the outer diameter (DESIGN.md 1).

#include <Eigen/Core>

#include <cmath>

namespace opshock {

// Configuration keys ([operating]): the values come from case_setup (disk_motion).
struct DiskMotion {
  double rpm = 0.0;
  double radius_m = 0.0;
  double skew_rad = 0.0;

  double omega_rad_per_s() const { return rpm * 2.0 * M_PI / 60.0; }

  // Surface velocity (U_x, U_y) [m/s] in the slider frame at slider-frame point p [m], the
  // slider centre being at `center` [m].
  Eigen::Vector2d velocity_m_per_s(const Eigen::Vector2d& p, const Eigen::Vector2d& center) const {
    // (t, r) frame at the slider centre: t tangential, r radially outward, spindle at (0, -r).
    const double c = std::cos(skew_rad), s = std::sin(skew_rad);
    const Eigen::Vector2d ex(c, s), ey(-s, c);  // slider axes in the (t, r) frame
    const Eigen::Vector2d d = p - center;
    const Eigen::Vector2d pos = Eigen::Vector2d(0.0, radius_m) + d.x() * ex + d.y() * ey;
    // The rotation that moves the surface along +t at the slider: v = omega (r, -t).
    const Eigen::Vector2d v = omega_rad_per_s() * Eigen::Vector2d(pos.y(), -pos.x());
    return {v.dot(ex), v.dot(ey)};
  }
};

}  // namespace opshock
