#pragma once
// The gap at a point of the air-bearing surface (DESIGN.md 1), the one home of the formula:
//   h = h_geom + z - pitch (x - x_c) + roll (y - y_c),
// with h_geom the ABS's recess, crown, camber and twist there and (arm_x, arm_y) = (x - x_c,
// y - y_c) its arms from the slider centre. dh / d(z, pitch, roll) = (1, -arm_x, arm_y), and
// the gap's rate at an attitude rate is the same combination of the rates.

#include <Eigen/Core>

namespace opshock {

// The relative attitude (slider minus disk plane) that sets the gap.
struct Attitude {
  double z_m = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
};

inline double gap_m(double geometric_gap_m, double z_m, double pitch_rad, double roll_rad,
                    double arm_x_m, double arm_y_m) {
  return geometric_gap_m + z_m - pitch_rad * arm_x_m + roll_rad * arm_y_m;
}

inline double gap_m(double geometric_gap_m, const Attitude& a, double arm_x_m, double arm_y_m) {
  return gap_m(geometric_gap_m, a.z_m, a.pitch_rad, a.roll_rad, arm_x_m, arm_y_m);
}

// dh/dt at an attitude rate (z in m/s, pitch and roll in rad/s).
inline double gap_rate_m_per_s(const Attitude& rate, double arm_x_m, double arm_y_m) {
  return rate.z_m - rate.pitch_rad * arm_x_m + rate.roll_rad * arm_y_m;
}

// dh / d(z, pitch, roll).
inline Eigen::Vector3d gap_attitude_gradient(double arm_x_m, double arm_y_m) {
  return {1.0, -arm_x_m, arm_y_m};
}

}  // namespace opshock
