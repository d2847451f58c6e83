#pragma once
// The plane inclined slider solved by the 2-D finite-volume Reynolds model, for comparison
// with the infinitely wide references of plane_slider.hpp: a flat slider of length 1 mm whose
// inclination comes from the pitch (gap 200 nm at the leading edge, 100 nm at the trailing
// edge, H = h / 100 nm), far from the spindle so that the disk velocity is uniform, at a
// chosen bearing number, and the pressures of its centre row.

#include "models/reynolds.hpp"
#include "models/slider_geometry.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/steady_flying.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace opshock::test_support {

inline constexpr double kPlaneLength = 1e-3;      // slider length L [m]
inline constexpr double kPlaneHref = 100e-9;      // reference gap [m]: H = h / 100 nm
inline constexpr double kPlaneInletGap = 200e-9;  // H1 = 2
inline constexpr double kPlaneOutletGap = 100e-9; // H2 = 1
inline constexpr double kPlaneRadius = 1000.0;    // far from the spindle: uniform disk velocity
// Stretching b of the x grid: x = L (s + b s (1 - s)), widths from 1 + b at the leading edge
// to 1 - b at the trailing edge (relative to the mean), as an ABS grid clusters there.
inline constexpr double kPlaneStretch = 0.75;

// A flat slider without recesses, kPlaneLength long and `width_m` wide.
inline SliderGeometry flat_slider(double width_m) {
  SliderGeometryParams p;
  p.length_m = kPlaneLength;
  p.width_m = width_m;
  p.thickness_m = 0.3e-3;
  p.density_kg_per_m3 = 4250.0;
  return SliderGeometry(p);
}

// Disk speed giving bearing number Lambda = 6 mu U L / (p_a h_ref^2) at the slider.
inline DiskMotion motion_for_bearing_number(double lambda, const AirProperties& air) {
  const double u = lambda * air.ambient_pressure_Pa * kPlaneHref * kPlaneHref /
                   (6.0 * air.viscosity_Pa_s * kPlaneLength);
  DiskMotion d = disk_motion(default_config());
  d.radius_m = kPlaneRadius;
  d.rpm = u / kPlaneRadius * 60.0 / (2.0 * M_PI);
  return d;
}

// The plane-slider attitude: gap kPlaneInletGap at x = 0 and kPlaneOutletGap at x = L.
inline Attitude plane_attitude() {
  const double pitch = (kPlaneInletGap - kPlaneOutletGap) / kPlaneLength;
  return {0.5 * (kPlaneInletGap + kPlaneOutletGap), pitch, 0.0};
}

// Face k of nx of the stretched x grid, as X = x / L. One smooth map for every nx, so the
// grids form a refinement family.
inline double plane_face(int k, int nx) {
  const double s = static_cast<double>(k) / nx;
  return s + kPlaneStretch * s * (1.0 - s);
}

// Inverse Knudsen number per unit P H at the reference gap, D0 = sqrt(pi) h_ref / (2 lambda).
inline double plane_inverse_knudsen_per_PH() {
  return std::sqrt(M_PI) * kPlaneHref / (2.0 * air_properties(default_config()).mean_free_path_m);
}

// Cell pressures of the centre row and the cell centres X = x / L, from a fixed-attitude
// solve on nx stretched cells along x and the cells of `y` across (an odd count: a cell row
// centred on y = W / 2).
struct CentreRow {
  bool converged = false;
  std::string message;
  std::vector<double> x;
  std::vector<double> p;
};

inline CentreRow solve_plane_centre_row(double lambda, SlipModel slip, int nx, const Grid1D& y,
                                        double residual_tolerance = 1e-12) {
  AirProperties air = air_properties(default_config());
  air.slip_model = slip;
  ReynoldsOptions options = reynolds_options(default_config());
  options.reference_gap_m = kPlaneHref;
  std::vector<double> faces;
  for (int i = 0; i <= nx; ++i) faces.push_back(kPlaneLength * plane_face(i, nx));
  const TensorGrid grid{grid_from_faces(faces), y};
  const ReynoldsModel model(flat_slider(y.length()), grid, air,
                            motion_for_bearing_number(lambda, air), options);
  SteadyOptions so;
  so.newton.residual_tolerance = residual_tolerance;
  const SteadySolution s = solve_fixed_attitude(model, plane_attitude(), so);
  CentreRow row;
  row.converged = s.converged;
  row.message = s.message;
  const int j = grid.ny() / 2;
  for (int i = 0; i < nx; ++i) {
    row.x.push_back(grid.x.centers[i] / kPlaneLength);
    row.p.push_back(s.pressure[grid.index(i, j)]);
  }
  return row;
}

// Linear interpolation in a reference sampled at equally spaced X = 0 .. 1.
inline double sample(const std::vector<double>& ref, double x) {
  const double pos = x * (static_cast<double>(ref.size()) - 1.0);
  const auto k = static_cast<std::size_t>(pos);
  const double t = pos - static_cast<double>(k);
  return ref[k] * (1.0 - t) + ref[std::min(k + 1, ref.size() - 1)] * t;
}

// Largest |P_row - P_ref| over a centre row.
inline double max_error(const CentreRow& row, const std::vector<double>& ref) {
  double err = 0.0;
  for (std::size_t i = 0; i < row.x.size(); ++i)
    err = std::max(err, std::abs(row.p[i] - sample(ref, row.x[i])));
  return err;
}

}  // namespace opshock::test_support
