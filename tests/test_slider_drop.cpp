// A free rigid slider dropped on the disk at 0.1 m/s, flat, on an edge and on a corner, under
// the head-disk contact alone (no air, no suspension): it rebounds with the configured
// coefficient of restitution (the normal speed of its lowest point out over in), and its peak
// contact force changes by at most 3 % when the contact's resolution (patch elements and
// screening cells) is halved. The slider is the default's box and blend without its recesses
// or crown, so that the three contacts are a flat punch, a blended edge and a blended corner;
// the asperity summits are made sparse (eta = 1e3 / m^2) so that the impact alone acts.
#include "models/head_disk_contact.hpp"
#include "models/slider_geometry.hpp"
#include "solvers/analysis/case_setup.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace opshock {
namespace {

struct Drop {
  double in_speed_m_per_s = 0.0;   // normal speed of the first contact point, approaching
  double out_speed_m_per_s = 0.0;  // the same point's, leaving
  double peak_force_N = 0.0;
  double max_penetration_m = 0.0;
  int patches = 0;
};

SliderGeometryParams plain_slider() {
  SliderGeometryParams p = slider_geometry_params(default_config());
  p.layers.clear();
  p.crown_m = p.camber_m = p.twist_m = 0.0;
  return p;
}

// RK4 on the attitude and its rate, M a'' = loads(a, a'), M = diag(m, I_pitch, I_roll),
// starting with the lowest point 1 nm above the disk and approaching at 0.1 m/s (the attitude's
// angles fixed, its rate a translation); the contact history is updated after each step.
// Ends when the lowest point is 1 nm clear again, moving away.
Drop drop(const SliderGeometry& slider, const ContactParams& params, double pitch_rad,
          double roll_rad) {
  const HeadDiskContact contact(params, slider);
  const Eigen::Vector3d mass(slider.mass_kg(), slider.pitch_inertia_kg_m2(),
                             slider.roll_inertia_kg_m2());
  Attitude a{0.0, pitch_rad, roll_rad};
  // The lowest point of the surface at this tilt, from a fine search over the contact surface.
  const Eigen::Vector2d c = slider.center_m();
  const double length = slider.params().length_m, width = slider.params().width_m;
  double lowest = INFINITY;
  Eigen::Vector2d arm(0.0, 0.0);
  for (int j = 0; j <= 700; ++j)
    for (int i = 0; i <= 850; ++i) {
      const double x = length * i / 850.0, y = width * j / 700.0;
      const double h = gap_m(contact.surface().surface_gap_m(x, y), a, x - c.x(), y - c.y());
      if (h < lowest) {
        lowest = h;
        arm = {x - c.x(), y - c.y()};
      }
    }
  a.z_m = 1e-9 - lowest;
  const double v = 0.1;
  Eigen::Matrix<double, 6, 1> s;
  s << a.z_m, a.pitch_rad, a.roll_rad, -v, 0.0, 0.0;
  ContactHistory history;
  Drop d;
  d.in_speed_m_per_s = v;
  const auto attitude = [](const Eigen::Matrix<double, 6, 1>& x, int k) {
    return Attitude{x[k], x[k + 1], x[k + 2]};
  };
  const auto rhs = [&](const Eigen::Matrix<double, 6, 1>& x) {
    const HeadDiskContact::Loads l =
        contact.loads(attitude(x, 0), attitude(x, 3), history, nullptr, nullptr);
    Eigen::Matrix<double, 6, 1> f;
    f.head<3>() = x.tail<3>();
    f.tail<3>() = l.total().cwiseQuotient(mass);
    return f;
  };
  const auto normal_rate = [&](const Eigen::Matrix<double, 6, 1>& x) {
    return gap_rate_m_per_s(attitude(x, 3), arm.x(), arm.y());
  };
  // About 400 steps over an impact of ~0.3 us.
  const double dt = 1e-9;
  for (int step = 0; step < 20000; ++step) {
    const Eigen::Matrix<double, 6, 1> k1 = rhs(s), k2 = rhs(s + 0.5 * dt * k1),
                                      k3 = rhs(s + 0.5 * dt * k2), k4 = rhs(s + dt * k3);
    s += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    const HeadDiskContact::Loads l = contact.loads(attitude(s, 0), attitude(s, 3), history, nullptr, nullptr);
    d.peak_force_N = std::max(d.peak_force_N, l.impact_force_N);
    d.max_penetration_m = std::max(d.max_penetration_m, l.max_penetration_m);
    d.patches = std::max(d.patches, l.patches);
    history = contact.accepted_history(attitude(s, 0), attitude(s, 3), history);
    const double h = gap_m(contact.surface().surface_gap_m(arm.x() + c.x(), arm.y() + c.y()),
                           attitude(s, 0), arm.x(), arm.y());
    if (d.peak_force_N > 0.0 && h > 1e-9 && normal_rate(s) > 0.0) {
      d.out_speed_m_per_s = normal_rate(s);
      return d;
    }
  }
  ADD_FAILURE() << "no rebound";
  return d;
}

// Drops the slider at the tilt and checks the rebound and the peak force's convergence.
void expect_rebound_and_convergence(const char* name, double pitch_rad, double roll_rad) {
  const SliderGeometry slider(plain_slider());
  ContactParams fine = contact_params(default_config());
  fine.summit_density_per_m2 = 1e3;  // no asperity contact to speak of
  ContactParams coarse = fine;
  coarse.patch_elements = fine.patch_elements / 2;
  coarse.screening_cells = fine.screening_cells / 2;
  // The restitution is the Hunt-Crossley calibration's for a point moving along the normal;
  // a tilted rigid slider's contact point moves a little over the impact (rotation), so 1 %.
  constexpr double kRestitutionTolerance = 0.01;
  constexpr double kResolutionTolerance = 0.03;
  const Drop f = drop(slider, fine, pitch_rad, roll_rad);
  const Drop g = drop(slider, coarse, pitch_rad, roll_rad);
  const double e = f.out_speed_m_per_s / f.in_speed_m_per_s;
  std::printf("%s: rebound %.4f (e %.2f), peak force %.4f N (halved resolution %.4f N, %+.2f "
              "%%), penetration %.3f nm, %d patches\n",
              name, e, fine.coefficient_of_restitution, f.peak_force_N, g.peak_force_N,
              100.0 * (g.peak_force_N / f.peak_force_N - 1.0), f.max_penetration_m * 1e9,
              f.patches);
  EXPECT_NEAR(e, fine.coefficient_of_restitution, kRestitutionTolerance) << name;
  EXPECT_NEAR(g.peak_force_N / f.peak_force_N, 1.0, kResolutionTolerance) << name;
}

// Flat: the whole face at once, a flat punch with rounded edges.
TEST(SliderDrop, FlatReboundsWithTheRestitution) { expect_rebound_and_convergence("flat", 0.0, 0.0); }

// On the trailing edge (pitch 1 mrad): the blended edge and the face behind it.
TEST(SliderDrop, OnTheTrailingEdgeReboundsWithTheRestitution) {
  expect_rebound_and_convergence("trailing edge", 1e-3, 0.0);
}

// On the corner (x = L, y = W), tilted steeply enough (10 and 8 mrad) that only the corner's
// sphere of the blend radius touches.
TEST(SliderDrop, OnACornerReboundsWithTheRestitution) {
  expect_rebound_and_convergence("corner", 10e-3, -8e-3);
}

}  // namespace
}  // namespace opshock
