// The head-disk contact model (models/head_disk_contact): the Greenwood-Williamson pressure
// against an independent adaptive-Simpson evaluation of the original integral and against
// closed forms far below the summits, its slope against finite differences and its C1 onset
// at the glide height; the damping factor's slope; the loads on the slider against a direct sum
// over the contact patches, a force wherever the slider is inside the disk, and their Jacobians
// against finite differences, also inside the steady flying system; the Hunt-Crossley
// restitution of a point mass on a Hertzian contact at several speeds; the contact history;
// bad parameters; the real surface's lowest gap (closed form of a blended corner, through the
// shock system's outputs; a corner inside the disk between the element centres carries a
// force); the contact's energies and powers (Hertz's stored energy, finite differences, drops
// with and without damping).

#include "core/jacobian_check.hpp"
#include "models/head_disk_contact.hpp"
#include "models/shock_system.hpp"
#include "models/steady_air_bearing_system.hpp"
#include "solvers/analysis/air_bearing_case.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/steady_flying.hpp"
#include "solvers/analysis/structure_builders.hpp"
#include "tests/support/shock_case.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace opshock {
namespace {

// ---------------------------------------------------------------------------------------
// Independent reference: the GW integral of the header by adaptive Simpson in s.
// ---------------------------------------------------------------------------------------

double adaptive_simpson(const std::function<double(double)>& f, double a, double b, double fa,
                        double fm, double fb, double whole, double tol, int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  if (depth <= 0 || std::abs(left + right - whole) <= 15.0 * tol)
    return left + right + (left + right - whole) / 15.0;
  return adaptive_simpson(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1) +
         adaptive_simpson(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1);
}

// Integral of f over [a, b]: panels of at most `panel` (so the summit peak is never missed),
// adaptive Simpson on each to `tol` absolute.
double integrate(const std::function<double(double)>& f, double a, double b, double panel,
                 double tol) {
  if (b <= a) return 0.0;
  const int n = std::max(1, static_cast<int>(std::ceil((b - a) / panel)));
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double lo = a + (b - a) * k / n, hi = a + (b - a) * (k + 1) / n;
    const double flo = f(lo), fhi = f(hi), fm = f(0.5 * (lo + hi));
    sum += adaptive_simpson(f, lo, hi, flo, fm, fhi, (hi - lo) / 6.0 * (flo + 4.0 * fm + fhi),
                            tol / n, 50);
  }
  return sum;
}

// (4/3) eta E' sqrt(R) int_h^{h_g} (s - h)^{3/2} phi(s) ds with the truncated, renormalized
// normal phi of the header, over the whole range [h, h_g] (no 8-sigma clip).
double reference_asperity_pressure(const ContactParams& p, double h) {
  if (h >= p.glide_height_m) return 0.0;
  const double sigma = p.summit_height_std_m;
  const double norm = 0.5 * std::erfc(-p.glide_height_m / (sigma * std::sqrt(2.0)));
  const double k = (4.0 / 3.0) * p.summit_density_per_m2 * p.composite_modulus_Pa *
                   std::sqrt(p.summit_radius_m);
  auto f = [&](double s) {
    return std::pow(std::max(s - h, 0.0), 1.5) * std::exp(-0.5 * s * s / (sigma * sigma)) /
           (sigma * std::sqrt(2.0 * M_PI) * norm);
  };
  // Scale of the integral: (h_g - h)^{3/2}; tolerance 1e-14 of it.
  const double scale = std::pow(p.glide_height_m - h, 1.5);
  return k * integrate(f, h, p.glide_height_m, 0.25 * sigma, 1e-14 * scale);
}

// The GW quadrature against the reference: both converge far below this (the Gauss-Legendre
// rule on a smooth integrand to ~1e-13, the reference to 1e-14 of the scale).
constexpr double kQuadratureRelativeTolerance = 1e-9;

TEST(Contact, AsperityPressureMatchesAnIndependentEvaluation) {
  const ContactParams params = contact_params(default_config());  // sigma 1 nm, h_g 3 nm
  const ContactLaw law(params);
  const double gaps_nm[] = {4.0, 3.0, 2.999, 2.9, 2.0, 1.0, 0.0, -1.0, -3.0, -7.9, -8.1, -12.0, -30.0};
  for (double g : gaps_nm) {
    const double h = g * 1e-9;
    const double p = law.asperity(h).pressure_Pa;
    const double ref = reference_asperity_pressure(params, h);
    std::printf("gap %7.3f nm: GW pressure %.12e Pa, reference %.12e Pa, relative difference "
                "%.2e\n",
                g, p, ref, ref > 0.0 ? (p - ref) / ref : p);
    if (ref == 0.0) {
      EXPECT_EQ(p, 0.0) << g << " nm";
    } else {
      EXPECT_NEAR(p, ref, kQuadratureRelativeTolerance * ref) << g << " nm";
    }
  }
}

// Far below the summits (h << -sigma), expand (s - h)^{3/2} = (-h)^{3/2} (1 + s / (-h))^{3/2}
// in the binomial series: p = K (-h)^{3/2} sum_k C(3/2, k) m_k / (-h)^k, with m_k the moments
// of the normal truncated at b = h_g / sigma (r = phi(b) / Phi(b)):
//   m1 = -sigma r, m2 = sigma^2 (1 - b r), m3 = -sigma^3 (b^2 + 2) r,
//   m4 = sigma^4 (3 - (b^3 + 3 b) r).
// At h = -20 sigma the first omitted terms are ~ 1e-2 m5 / h^5 + 7e-3 m6 / h^6 ~ 2e-9.
TEST(Contact, AsperityPressureFarBelowTheSummitsMatchesTheClosedForm) {
  const ContactParams params = contact_params(default_config());
  const ContactLaw law(params);
  const double sigma = params.summit_height_std_m;
  const double b = params.glide_height_m / sigma;
  const double phi_b = std::exp(-0.5 * b * b) / std::sqrt(2.0 * M_PI);
  const double r = phi_b / (0.5 * std::erfc(-b / std::sqrt(2.0)));
  const double m[5] = {1.0, -sigma * r, sigma * sigma * (1.0 - b * r),
                       -std::pow(sigma, 3) * (b * b + 2.0) * r,
                       std::pow(sigma, 4) * (3.0 - (b * b * b + 3.0 * b) * r)};
  const double binomial[5] = {1.0, 1.5, 0.375, -0.0625, 3.0 / 128.0};
  const double k = (4.0 / 3.0) * params.summit_density_per_m2 * params.composite_modulus_Pa *
                   std::sqrt(params.summit_radius_m);
  constexpr double kSeriesTolerance = 1e-8;  // 5 x the first omitted terms at -20 sigma
  for (double depth : {20.0, 40.0}) {
    const double d = depth * sigma;  // -h
    double series = 0.0;
    for (int j = 0; j < 5; ++j) series += binomial[j] * m[j] / std::pow(d, j);
    const double closed = k * std::pow(d, 1.5) * series;
    const double p = law.asperity(-d).pressure_Pa;
    std::printf("gap -%g sigma: GW %.12e Pa, closed form %.12e Pa, relative %.2e\n", depth, p,
                closed, (p - closed) / closed);
    EXPECT_NEAR(p, closed, kSeriesTolerance * closed);
  }
  // Point-mass limit sigma -> 0: p -> (4/3) eta E' sqrt(R) (-h)^{3/2}, the next term
  // 3/8 (sigma / h)^2 = 3.75e-7 at sigma = 1 pm, h = -1 nm.
  ContactParams sharp = params;
  sharp.summit_height_std_m = 1e-12;
  const ContactLaw sharp_law(sharp);
  const double h = -1e-9;
  const double limit = k * std::pow(-h, 1.5);
  const double p = sharp_law.asperity(h).pressure_Pa;
  std::printf("sigma 1 pm, gap -1 nm: GW %.12e Pa, K (-h)^1.5 %.12e Pa, relative %.3e (3/8 "
              "(sigma/h)^2 = %.3e)\n",
              p, limit, (p - limit) / limit, 0.375 * 1e-6);
  EXPECT_NEAR(p, limit * (1.0 + 0.375 * 1e-6), 1e-9 * limit);
}

// Central difference of f at x with step dx.
double central(const std::function<double(double)>& f, double x, double dx) {
  return (f(x + dx) - f(x - dx)) / (2.0 * dx);
}

TEST(Contact, AsperitySlopeMatchesFiniteDifferencesAndIsC1AtTheGlideHeight) {
  const ContactParams params = contact_params(default_config());
  const ContactLaw law(params);
  // Step 1e-5 of the length p varies over, min(sigma, h_g - h): truncation ~(1e-5)^2
  // relative, round-off eps / 1e-5 ~ 2e-11.
  constexpr double kRelativeStep = 1e-5;
  constexpr double kSlopeTolerance = 1e-7;
  for (double g : {2.99, 2.5, 1.0, 0.0, -2.0, -7.99, -8.01, -15.0}) {
    const double h = g * 1e-9;
    const double step =
        kRelativeStep * std::min(params.summit_height_std_m, params.glide_height_m - h);
    const double analytic = law.asperity(h).dp_dgap_Pa_per_m;
    const double fd = central([&](double x) { return law.asperity(x).pressure_Pa; }, h, step);
    std::printf("gap %6.2f nm: dp/dh %.10e Pa/m, central difference %.10e, relative %.2e\n", g,
                analytic, fd, (analytic - fd) / fd);
    EXPECT_LT(analytic, 0.0);
    EXPECT_NEAR(analytic, fd, kSlopeTolerance * std::abs(fd)) << g << " nm";
  }
  // At h_g - d: p ~ K phi(h_g) (2/5) d^{5/2} / ... and dp/dh ~ d^{3/2}: both vanish at h_g
  // (C1), and quartering d divides them by 4^{5/2} = 32 and 4^{3/2} = 8.
  const double hg = params.glide_height_m;
  EXPECT_EQ(law.asperity(hg).pressure_Pa, 0.0);
  EXPECT_EQ(law.asperity(hg).dp_dgap_Pa_per_m, 0.0);
  const ContactLaw::Asperity a1 = law.asperity(hg - 4e-13), a2 = law.asperity(hg - 1e-13);
  std::printf("below h_g by 0.4 / 0.1 pm: p %.4e / %.4e Pa (ratio %.4f), dp/dh %.4e / %.4e Pa/m "
              "(ratio %.4f)\n",
              a1.pressure_Pa, a2.pressure_Pa, a1.pressure_Pa / a2.pressure_Pa, a1.dp_dgap_Pa_per_m,
              a2.dp_dgap_Pa_per_m, a1.dp_dgap_Pa_per_m / a2.dp_dgap_Pa_per_m);
  // The ratios hold up to the relative change of phi over d ~ h_g d / sigma^2 = 1.2e-3.
  EXPECT_NEAR(a1.pressure_Pa / a2.pressure_Pa, 32.0, 32.0 * 2e-3);
  EXPECT_NEAR(a1.dp_dgap_Pa_per_m / a2.dp_dgap_Pa_per_m, 8.0, 8.0 * 2e-3);
}

// Below the summits' mean plane the slider's asperity pressure saturates: C1 at h = 0 with
// Greenwood-Williamson, bounded by p0 + |s0| sigma, its slope matching finite differences.
TEST(Contact, AsperityPressureOnTheSliderSaturatesBelowTheMeanPlane) {
  const ContactParams params = contact_params(default_config());
  const ContactLaw law(params);
  const ContactLaw::Asperity at0 = law.asperity(0.0);
  const ContactLaw::Asperity below = law.asperity_on_slider(-1e-18), above = law.asperity_on_slider(1e-18);
  // Continuous: the two sides 2e-18 m apart differ by the slope times that, no more.
  EXPECT_NEAR(below.pressure_Pa, above.pressure_Pa,
              2e-18 * std::abs(at0.dp_dgap_Pa_per_m) + 1e-12 * at0.pressure_Pa);
  EXPECT_NEAR(below.dp_dgap_Pa_per_m, above.dp_dgap_Pa_per_m, 1e-8 * std::abs(at0.dp_dgap_Pa_per_m));
  const double bound = at0.pressure_Pa - at0.dp_dgap_Pa_per_m * params.summit_height_std_m;
  for (double h : {-0.3e-9, -2e-9, -50e-9, -1e-6}) {
    const ContactLaw::Asperity p = law.asperity_on_slider(h);
    EXPECT_GT(p.pressure_Pa, at0.pressure_Pa);
    EXPECT_LE(p.pressure_Pa, bound);
    const double fd = central([&](double x) { return law.asperity_on_slider(x).pressure_Pa; }, h, 1e-13);
    EXPECT_NEAR(p.dp_dgap_Pa_per_m, fd, 1e-6 * std::abs(at0.dp_dgap_Pa_per_m)) << h;
  }
  EXPECT_EQ(law.asperity_on_slider(1e-9).pressure_Pa, law.asperity(1e-9).pressure_Pa);
}

TEST(Contact, DampingFactorSlopeMatchesFiniteDifferencesAndNeverPulls) {
  const ContactParams params = contact_params(default_config());
  const ContactLaw law(params);
  const double v0 = 0.05;  // recorded impact speed [m/s]
  const double c = law.damping_coefficient();
  // Zero rate: factor 1, whatever the impact speed.
  EXPECT_EQ(law.damping(0.0, v0).factor, 1.0);
  // Approaching (dh/dt < 0) stiffens, separating softens, down to the clip's zero.
  EXPECT_GT(law.damping(-0.01, v0).factor, 1.0);
  EXPECT_LT(law.damping(0.01, v0).factor, 1.0);
  EXPECT_EQ(law.damping(2.0 * v0 / c, v0).factor, params.damping_floor);
  constexpr double kSlopeTolerance = 1e-7;
  for (double hd : {-0.03, 0.0, 0.02, v0 / c, 1.02 * v0 / c}) {
    const ContactLaw::Damping d = law.damping(hd, v0);
    const double fd = central([&](double x) { return law.damping(x, v0).factor; }, hd, 1e-8);
    EXPECT_NEAR(d.dfactor_drate, fd, kSlopeTolerance * c / v0) << hd;
    EXPECT_GE(d.factor, params.damping_floor) << "the damping must not pull";
  }
}

// ---------------------------------------------------------------------------------------
// Loads on the slider: the default ABS on a coarse grid, tilted onto its trailing edge.
// ---------------------------------------------------------------------------------------

Config coarse_default() {
  Config c = default_config();
  c.grid.nx = 32;
  c.grid.ny = 28;
  return c;
}

// An attitude in which the trailing pad is partly in asperity contact and partly penetrates:
// nominal gap 0.4 nm at a flying pitch, a little roll.
Attitude touching_attitude(const ReynoldsModel& r) {
  return attitude_from_nominal(r, 0.4e-9, 130e-6, 8e-6);
}

TEST(Contact, LoadsAreTheSumsOverThePatchesWithTheSignsOfTheAirBearing) {
  const Config config = coarse_default();
  const AirBearingCase c(air_bearing_params(config));
  const ContactParams params = contact_params(config);
  const HeadDiskContact contact(params, c.reynolds);

  // Flying at the default's ~10 nm: no contact at all.
  const HeadDiskContact::Loads flying =
      contact.loads(attitude_from_nominal(c.reynolds, 10e-9, 130e-6, 4e-6));
  EXPECT_EQ(flying.patches, 0);
  EXPECT_FALSE(flying.in_contact());
  EXPECT_EQ(flying.total().norm(), 0.0);

  const Attitude a = touching_attitude(c.reynolds);
  const HeadDiskContact::Loads l = contact.loads(a);
  std::printf("touching attitude: %d patches, %d elements pressed (%d plastic); asperity %.6e N, "
              "impact %.6e N, max pressures %.4e / %.4e Pa, penetration %.3f nm at (%.4f, %.4f) "
              "mm, area %.4e m^2\n",
              l.patches, l.elements_in_contact, l.plastic_elements, l.asperity_force_N,
              l.impact_force_N, l.max_asperity_pressure_Pa, l.max_impact_pressure_Pa,
              l.max_penetration_m * 1e9, l.penetration_point_m.x() * 1e3,
              l.penetration_point_m.y() * 1e3, l.contact_area_m2);
  ASSERT_GT(l.elements_in_contact, 0);
  EXPECT_TRUE(l.converged);

  // Direct sum: an independent elastic solve on each of the model's impact patches, the
  // asperity law on each screening cell.
  const Eigen::Vector2d centre = c.slider.center_m();
  Eigen::Vector3d asperity = Eigen::Vector3d::Zero(), impact = Eigen::Vector3d::Zero();
  double area = 0.0, deepest = 0.0;
  const ContactSurface& surface = contact.surface();
  const auto gaps = [&](const ContactPatchGeometry& g) {
    Eigen::VectorXd h(g.grid.size());
    for (int e = 0; e < g.grid.size(); ++e) {
      const Eigen::Vector2d x = g.element_center_m(e);
      h[e] = surface.surface_gap_m(x.x(), x.y()) + a.z_m - a.pitch_rad * (x.x() - centre.x()) +
             a.roll_rad * (x.y() - centre.y());
    }
    return h;
  };
  const auto lever = [&](const Eigen::Vector2d& x) {
    return Eigen::Vector3d(1.0, -(x.x() - centre.x()), x.y() - centre.y());
  };
  // The asperity pressure: the midpoint rule over every screening cell of the slider (clipped
  // to it), screened or not.
  const double cell = surface.screening_cell_m();
  const double slider_length = c.slider.params().length_m, slider_width = c.slider.params().width_m;
  for (int j = 0; j < surface.screening_ny(); ++j)
    for (int i = 0; i < surface.screening_nx(); ++i) {
      const double x0 = i * cell, x1 = std::min((i + 1) * cell, slider_length);
      const double y0 = j * cell, y1 = std::min((j + 1) * cell, slider_width);
      const Eigen::Vector2d x(0.5 * (x0 + x1), 0.5 * (y0 + y1));
      const double h = surface.surface_gap_m(x.x(), x.y()) + a.z_m -
                       a.pitch_rad * (x.x() - centre.x()) + a.roll_rad * (x.y() - centre.y());
      asperity += (x1 - x0) * (y1 - y0) * contact.law().asperity_on_slider(h).pressure_Pa * lever(x);
    }
  // The impact on the boxes the model refined to, each solved afresh; every interpenetrating
  // point of the surface (sampled on a 0.5 um raster over the trailing pad) lies in one.
  ASSERT_FALSE(l.impact_boxes_m.empty());
  for (const Eigen::Vector4d& b : l.impact_boxes_m) {
    const ContactPatchGeometry g = surface.patch(ScreeningCluster{}, b[0], b[1], b[2], b[3]);
    const Eigen::VectorXd h = gaps(g);
    deepest = std::max(deepest, -h.minCoeff());
    const ElasticPatchSolver solver(g.grid, {params.composite_modulus_Pa, params.hardness_Pa});
    const Eigen::VectorXd p = solver.solve(h).pressure_Pa;
    for (int e = 0; e < g.grid.size(); ++e) {
      impact += g.grid.element_area_m2() * p[e] * lever(g.element_center_m(e));
      if (p[e] > 0.0) area += g.grid.element_area_m2();
    }
  }
  const double length = c.slider.params().length_m, width = c.slider.params().width_m;
  for (double x = 0.8 * length; x <= length; x += 0.5e-6)
    for (double y = 0.0; y <= width; y += 0.5e-6) {
      const double h = surface.surface_gap_m(x, y) + a.z_m - a.pitch_rad * (x - centre.x()) +
                       a.roll_rad * (y - centre.y());
      if (h >= 0.0) continue;
      bool inside = false;
      for (const Eigen::Vector4d& b : l.impact_boxes_m)
        inside = inside || (x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3]);
      EXPECT_TRUE(inside) << "interpenetrating at (" << x << ", " << y << ") outside the patches";
    }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(l.asperity[k], asperity[k], 1e-9 * std::abs(asperity[k]));
    EXPECT_NEAR(l.impact[k], impact[k], 1e-9 * std::abs(impact[k]));
  }
  EXPECT_NEAR(l.contact_area_m2, area, 1e-12 * area);
  EXPECT_DOUBLE_EQ(l.max_penetration_m, deepest);
  EXPECT_EQ(l.asperity_force_N, l.asperity[0]);
  EXPECT_EQ(l.impact_force_N, l.impact[0]);
  // Contact at the trailing edge pushes the slider up and pitches the leading edge down.
  EXPECT_GT(l.asperity_force_N, 0.0);
  EXPECT_GT(l.impact_force_N, 0.0);
  EXPECT_LT(l.asperity[1], 0.0);
  EXPECT_LT(l.impact[1], 0.0);
  EXPECT_GT(l.penetration_point_m.x(), 0.9 * c.slider.params().length_m);

  // The dynamic loads at zero rate are the static ones.
  const HeadDiskContact::Loads d = contact.loads(a, Attitude{}, ContactHistory{}, nullptr, nullptr);
  EXPECT_EQ((d.total() - l.total()).norm(), 0.0);
}

// Whatever the attitude, a slider whose contact surface is more than 1 nm inside the disk
// carries an elastic contact force, and the lowest gap reported is the surface's.
// A nearly flat slider coming down onto the summits (the attitude where a -800 G run on 64 x 56
// cells stalled: the asperity force jumped by 14 % between two steps 17 ps apart when a cell
// joined the cluster and its patch's elements moved): the asperity load is continuously
// differentiable along the approach, each increment the trapezoid of its slopes.
TEST(Contact, AsperityForceIsSmoothAsClustersGrow) {
  const Config config = coarse_default();
  const AirBearingCase c(air_bearing_params(config));
  const HeadDiskContact contact(contact_params(config), c.reynolds);
  const Attitude top = attitude_from_nominal(c.reynolds, 9.0e-9, 50.5e-6, -1.95e-6);
  const double dz = 0.005e-9;
  double largest = 0.0, worst = 0.0, previous_force = 0.0, previous_slope = 0.0;
  int clusters_seen = -1, cluster_changes = 0;
  for (int k = 0; k <= 400; ++k) {
    Attitude a = top;
    a.z_m -= k * dz;
    Eigen::Matrix3d d;
    const HeadDiskContact::Loads l = contact.loads(a, &d);
    ASSERT_EQ(l.impact_force_N, 0.0) << "the scan reached interpenetration at step " << k;
    const double slope = d(0, 0);  // d force / d z
    if (k > 0) {
      const double trapezoid = 0.5 * (slope + previous_slope) * (-dz);
      worst = std::max(worst, std::abs(l.asperity_force_N - previous_force - trapezoid));
    }
    if (clusters_seen >= 0 && l.patches != clusters_seen) ++cluster_changes;
    clusters_seen = l.patches;
    largest = std::max(largest, l.asperity_force_N);
    previous_force = l.asperity_force_N;
    previous_slope = slope;
  }
  std::printf("asperity force up to %.4e N, %d changes of the cluster count, worst increment "
              "error %.3e N\n", largest, cluster_changes, worst);
  ASSERT_GT(largest, 1e-3);  // a load worth the name: about the gram load's tenth
  EXPECT_LT(worst, 1e-5 * largest);
}

TEST(Contact, ASliderInsideTheDiskAlwaysFeelsAForce) {
  const Config config = coarse_default();
  const AirBearingCase c(air_bearing_params(config));
  const HeadDiskContact contact(contact_params(config), c.reynolds);
  int inside = 0;
  for (double pitch : {-300e-6, -40e-6, 0.0, 60e-6, 250e-6})
    for (double roll : {-80e-6, 30e-6})
      for (double z : {-200e-9, -3e-9, 0.0, 3e-9}) {
        const Attitude a{z, pitch, roll};
        const HeadDiskContact::Loads l = contact.loads(a);
        const double lowest = contact.surface().lowest_bound_m(a);
        if (l.min_gap_m < -1e-9) {
          ++inside;
          EXPECT_GT(l.impact_force_N, 0.0) << z << " " << pitch << " " << roll;
          EXPECT_GT(l.contact_area_m2, 0.0);
        }
        // The screening bound is below every sampled gap, and some patch exists whenever it
        // is below the asperity onset.
        if (l.patches > 0) {
          EXPECT_LE(lowest, l.min_gap_m + 1e-15);
        }
        EXPECT_EQ(l.patches > 0, lowest < contact.law().asperity_onset_gap_m());
      }
  EXPECT_GT(inside, 10);
}

TEST(Contact, LoadJacobiansMatchFiniteDifferences) {
  const Config config = coarse_default();
  const AirBearingCase c(air_bearing_params(config));
  const HeadDiskContact contact(contact_params(config), c.reynolds);
  const Attitude a = touching_attitude(c.reynolds);
  // Approaching and pitching: the damping acts.
  const Attitude rate{-0.02, 30.0, -5.0};
  const ContactHistory history = contact.accepted_history(a, {-0.05, 0.0, 0.0}, ContactHistory{});

  Eigen::Matrix3d j_att, j_rate;
  const HeadDiskContact::Loads l0 = contact.loads(a, rate, history, &j_att, &j_rate);
  ASSERT_GT(l0.elements_in_contact, 0);
  auto total = [&](const Attitude& at, const Attitude& rt) {
    return contact.loads(at, rt, history, nullptr, nullptr).total();
  };
  auto shifted = [](Attitude x, int k, double d) {
    (k == 0 ? x.z_m : k == 1 ? x.pitch_rad : x.roll_rad) += d;
    return x;
  };
  // Steps move the trailing-edge gaps by ~1e-15 m: the refined patch's elements lie ~4e-13 m
  // apart in gap, so hardly one enters or leaves the contact across a step (a kink of the
  // loads); round-off ~1e-11 of the entries.
  const double att_steps[3] = {1e-15, 1e-15 / 4e-4, 1e-15 / 3.5e-4};
  const double rate_steps[3] = {1e-6, 1e-6 / 4e-4, 1e-6 / 3.5e-4};
  constexpr double kJacobianTolerance = 1e-5;  // of each row's scale
  Eigen::Matrix3d fd_att, fd_rate;
  for (int k = 0; k < 3; ++k) {
    fd_att.col(k) = (total(shifted(a, k, att_steps[k]), rate) -
                     total(shifted(a, k, -att_steps[k]), rate)) / (2.0 * att_steps[k]);
    fd_rate.col(k) = (total(a, shifted(rate, k, rate_steps[k])) -
                      total(a, shifted(rate, k, -rate_steps[k]))) / (2.0 * rate_steps[k]);
  }
  // Row scale: the largest load change of the row per column unit (lever ~ 4e-4 m).
  const Eigen::Vector3d lever(1.0, 4e-4, 3.5e-4);
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) {
      const double s_att =
          j_att.row(row).cwiseAbs().cwiseProduct(lever.transpose().cwiseInverse()).maxCoeff() *
          lever[col];
      const double s_rate =
          j_rate.row(row).cwiseAbs().cwiseProduct(lever.transpose().cwiseInverse()).maxCoeff() *
          lever[col];
      std::printf("d/d attitude (%d, %d): %.8e vs %.8e (%.1e of row scale); d/d rate: %.8e vs "
                  "%.8e (%.1e)\n",
                  row, col, j_att(row, col), fd_att(row, col),
                  (j_att(row, col) - fd_att(row, col)) / s_att, j_rate(row, col),
                  fd_rate(row, col), (j_rate(row, col) - fd_rate(row, col)) / s_rate);
      EXPECT_NEAR(j_att(row, col), fd_att(row, col), kJacobianTolerance * s_att);
      EXPECT_NEAR(j_rate(row, col), fd_rate(row, col), kJacobianTolerance * s_rate);
    }
  // The static loads' Jacobian is the dynamic one at zero rate (on the same, fresh patches:
  // a history without kept boxes).
  Eigen::Matrix3d j_static, j_zero;
  contact.loads(a, &j_static);
  ContactHistory speed_only;
  speed_only.impact_speed_m_per_s = history.impact_speed_m_per_s;
  contact.loads(a, Attitude{}, speed_only, &j_zero, nullptr);
  EXPECT_LT((j_static - j_zero).norm(), 1e-14 * j_zero.norm());
}

// The flying rows of the steady system with the contact's static loads: the whole Jacobian
// (pressures and attitude) against central differences at the touching attitude, where the
// contact's attitude derivatives dominate the force row.
TEST(Contact, SteadyFlyingSystemWithContactJacobianMatchesFiniteDifferences) {
  const Config config = coarse_default();
  const AirBearingCase c(air_bearing_params(config));
  const HeadDiskContact contact(contact_params(config), c.reynolds);
  SteadyAirBearingSystem system(c.reynolds, AttitudeMode::kFlying, {}, suspension_statics(config),
                                &contact);
  const Attitude a = touching_attitude(c.reynolds);
  Eigen::VectorXd x = system.initial_guess(a);
  for (int k = 0; k < c.reynolds.cells(); ++k) x[k] = 1.0 + 0.8 * std::sin(0.37 * k) * std::cos(0.11 * k);
  ASSERT_GT(contact.loads(a).elements_in_contact, 0);
  JacobianCheckOptions o;
  o.relative_tolerance = 1e-5;  // as the flying rows' check in test_reynolds
  // The elastic contact's loads are piecewise smooth (a kink where an element enters or leaves
  // the contact, elements ~1e-11 m apart in gap): steps moving the gaps by ~1e-14 m stay on
  // one piece, while the flow rows' round-off (~eps / step) stays below their tolerance.
  o.relative_step = 2e-7;
  const JacobianCheckResult res = check_jacobian(system, x, o);
  EXPECT_TRUE(res.passed()) << res.report();
  // The contact is in the rows: the force residual differs from the contact-free one by it.
  SteadyAirBearingSystem bare(c.reynolds, AttitudeMode::kFlying, {}, suspension_statics(config));
  Eigen::VectorXd r(system.size()), r_bare(system.size());
  system.evaluate(x, r, nullptr);
  bare.evaluate(x, r_bare, nullptr);
  const Eigen::Vector3d loads = contact.loads(a).total();
  const int n = c.reynolds.cells();
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(r[n + k] - r_bare[n + k], loads[k], 1e-12 * std::abs(loads[k]) + 1e-15);
}

TEST(Contact, ImpactSpeedMemoryRecordsTheApproachSpeedAsTheSliderComesNear) {
  const Config config = coarse_default();
  const AirBearingCase c(air_bearing_params(config));
  const HeadDiskContact contact(contact_params(config), c.reynolds);
  const Attitude a = touching_attitude(c.reynolds);
  const double floor = contact.law().params().min_impact_speed_m_per_s;

  ContactHistory h = contact.accepted_history(a, {-0.04, 0.0, 0.0}, {});  // approaching at 4 cm/s
  // The speed, and the impact patches' boxes with their contacts' speeds.
  ASSERT_FALSE(h.boxes.empty());
  EXPECT_DOUBLE_EQ(h.impact_speed_m_per_s, 0.04);
  for (const ContactHistory::KeptBox& b : h.boxes) EXPECT_DOUBLE_EQ(b.impact_speed_m_per_s, 0.04);
  // Still near a step later, now separating: the recorded speeds stay.
  h = contact.accepted_history(a, {0.01, 0.0, 0.0}, h);
  EXPECT_DOUBLE_EQ(h.impact_speed_m_per_s, 0.04);
  ASSERT_FALSE(h.boxes.empty());
  for (const ContactHistory::KeptBox& b : h.boxes) EXPECT_DOUBLE_EQ(b.impact_speed_m_per_s, 0.04);
  // Approaching faster than recorded: each contact keeps the fastest approach it has shown.
  h = contact.accepted_history(a, {-0.07, 0.0, 0.0}, h);
  EXPECT_DOUBLE_EQ(h.impact_speed_m_per_s, 0.04);
  for (const ContactHistory::KeptBox& b : h.boxes) EXPECT_DOUBLE_EQ(b.impact_speed_m_per_s, 0.07);
  // Lifted clear: cleared; back in while separating: nothing recorded (the loads then take the
  // current approach speed); approaching slower than the floor: the floor.
  Attitude up = a;
  up.z_m += 20e-9;
  h = contact.accepted_history(up, {0.01, 0.0, 0.0}, h);
  EXPECT_EQ(h.impact_speed_m_per_s, 0.0);
  h = contact.accepted_history(a, {0.01, 0.0, 0.0}, h);
  EXPECT_EQ(h.impact_speed_m_per_s, 0.0);
  h = contact.accepted_history(a, {-0.1 * floor, 0.0, 0.0}, h);
  EXPECT_EQ(h.impact_speed_m_per_s, floor);
  // Out of the disk but near it (no cell can interpenetrate, within the asperity onset) and
  // leaving: the impact is over; still approaching there: kept.
  Attitude near = a;
  near.z_m -= contact.surface().lowest_bound_m(a) - 0.5 * contact.law().asperity_onset_gap_m();
  ASSERT_GT(contact.surface().lowest_bound_m(near), 0.0);
  h = contact.accepted_history(near, {-0.02, 0.0, 0.0}, h);
  EXPECT_EQ(h.impact_speed_m_per_s, floor);
  h = contact.accepted_history(near, {0.02, 0.0, 0.0}, h);
  EXPECT_EQ(h.impact_speed_m_per_s, 0.0);
}

// The stepper keeps the history as plain numbers: to_memory and from_memory are inverses.
TEST(Contact, HistoryRoundTripsThroughTheSteppersMemory) {
  ContactHistory h;
  h.impact_speed_m_per_s = 0.25;
  h.boxes.push_back({1e-4, 2e-4, 3e-4, 4e-4, 0.5});
  h.boxes.push_back({5e-4, 6e-4, 7e-4, 8e-4, 0.75});
  const std::vector<double> memory = h.to_memory();
  ASSERT_EQ(memory.size(), 11u);
  EXPECT_EQ(memory[0], 0.25);
  const ContactHistory back = ContactHistory::from_memory(memory);
  EXPECT_EQ(back.impact_speed_m_per_s, h.impact_speed_m_per_s);
  ASSERT_EQ(back.boxes.size(), 2u);
  for (std::size_t b = 0; b < 2; ++b) {
    EXPECT_EQ(back.boxes[b].x0_m, h.boxes[b].x0_m);
    EXPECT_EQ(back.boxes[b].y0_m, h.boxes[b].y0_m);
    EXPECT_EQ(back.boxes[b].x1_m, h.boxes[b].x1_m);
    EXPECT_EQ(back.boxes[b].y1_m, h.boxes[b].y1_m);
    EXPECT_EQ(back.boxes[b].impact_speed_m_per_s, h.boxes[b].impact_speed_m_per_s);
  }
  EXPECT_EQ(ContactHistory{}.to_memory(), std::vector<double>{0.0});
  EXPECT_THROW(ContactHistory::from_memory({}), std::invalid_argument);
  EXPECT_THROW(ContactHistory::from_memory(std::vector<double>(3, 0.0)), std::invalid_argument);
}

// A slider that touched slowly (the recorded speed at the floor) and now swings about its
// lowest point (near the middle of the trailing edge), so the rest of its line contact comes
// down at up to ~3.5 cm/s (a roll rate of 100 rad/s over the 0.35 mm half width): the
// Hunt-Crossley factor 1 + c (approach / v_impact) must stay at most 1 + c on
// every element, so the impact force is at most (1 + c) times the undamped one. With one
// slider-wide speed (the lowest point's: still, so the recorded floor) the factor on the far
// elements was up to about 1 + 35 c.
TEST(Contact, AContactComingDownFasterThanItsLowestPointIsDampedAtMostOnePlusC) {
  const Config config = coarse_default();
  const AirBearingCase c(air_bearing_params(config));
  const HeadDiskContact contact(contact_params(config), c.reynolds);
  // Unrolled, 1 nm into the disk at the trailing edge: a line contact along the edge.
  const Attitude a = attitude_from_nominal(c.reynolds, -1e-9, 130e-6, 0.0);
  const double undamped = contact.loads(a).impact_force_N;
  ASSERT_GT(undamped, 0.0);
  const double one_plus_c = 1.0 + contact.law().damping_coefficient();
  const ContactSurface::LowestCell low = contact.surface().lowest_cell(a);
  ContactHistory history;
  history.impact_speed_m_per_s = contact.law().params().min_impact_speed_m_per_s;
  double largest = 0.0;
  for (const double roll_rate : {-100.0, 100.0}) {
    // gap rate z - pitch_rate arm_x + roll_rate arm_y, zero at the lowest point.
    const Attitude rate{-roll_rate * low.arm_y_m, 0.0, roll_rate};
    const double damped = contact.loads(a, rate, history, nullptr, nullptr).impact_force_N;
    std::printf("roll rate %+.0f rad/s: impact %.6e N, undamped %.6e N (ratio %.4f, 1 + c = %.4f)\n",
                roll_rate, damped, undamped, damped / undamped, one_plus_c);
    EXPECT_LE(damped, one_plus_c * undamped * (1.0 + 1e-12));
    largest = std::max(largest, damped);
  }
  EXPECT_GT(largest, undamped);  // the approaching part is damped up
}

// ---------------------------------------------------------------------------------------
// Restitution.
// ---------------------------------------------------------------------------------------

// The dimensionless impact X'' = -X g(1 + c X'), X(0) = 0, X'(0) = 1, integrated by RK4 (the
// header's clip g written out here again), and its rebound speed -X' when X returns to 0
// (linear interpolation in the last step: its error is O(dt^2 X'') at the crossing, where
// X'' = 0).
double dimensionless_rebound(double c, double b, double f) {
  auto g = [b, f](double q) {
    const double s = q - f;
    return s >= b ? q : s <= -b ? f : f + (s + b) * (s + b) / (4.0 * b);
  };
  auto acc = [&](double x, double v) { return -x * g(1.0 + c * v); };
  const double dt = 1e-4 / std::sqrt(1.0 + c);
  double x = 0.0, v = 1.0;
  for (long step = 0; step < 100'000'000; ++step) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * dt * k1v, k2v = acc(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v);
    const double k3x = v + 0.5 * dt * k2v, k3v = acc(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v);
    const double k4x = v + dt * k3v, k4v = acc(x + dt * k3x, v + dt * k3v);
    const double xn = x + dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double vn = v + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (xn < 0.0) {
      const double frac = x / (x - xn);
      return -(v + frac * (vn - v));
    }
    x = xn;
    v = vn;
  }
  ADD_FAILURE() << "no rebound at c = " << c;
  return 0.0;
}

TEST(Contact, HuntCrossleyCalibrationSolvesTheDimensionlessImpact) {
  constexpr double kClip = ContactParams{}.damping_clip_width;
  constexpr double kFloor = ContactParams{}.damping_floor;
  // Undamped: e = 1, c = 0. Weak damping: e = 1 - 2c/3 + 4c^2/9 + O(c^3) (the series of
  // F(c, e) = 0 of the header), at c = 1e-3 within ~c^3.
  EXPECT_EQ(hunt_crossley_restitution(0.0, kClip, kFloor), 1.0);
  EXPECT_EQ(hunt_crossley_damping_for_restitution(1.0, kClip, kFloor), 0.0);
  const double c = 1e-3;
  const double weak = hunt_crossley_restitution(c, kClip, kFloor);
  std::printf("c = 1e-3: e = %.15f, 1 - 2c/3 + 4c^2/9 = %.15f\n", weak,
              1.0 - 2.0 * c / 3.0 + 4.0 * c * c / 9.0);
  EXPECT_NEAR(weak, 1.0 - 2.0 * c / 3.0 + 4.0 * c * c / 9.0, c * c * c);
  // The calibrated c against the ODE integrated here (RK4 at dt = 1e-4: ~1e-12; the
  // interpolated crossing ~1e-9 at most).
  constexpr double kOdeTolerance = 1e-8;
  for (double e : {0.95, 0.9, 0.5, 0.2, 0.05}) {
    const double ce = hunt_crossley_damping_for_restitution(e, kClip, kFloor);
    const double back = hunt_crossley_restitution(ce, kClip, kFloor);
    const double ode = dimensionless_rebound(ce, kClip, kFloor);
    std::printf("e = %.2f: c(e) = %.12f, e(c(e)) - e = %.2e, ODE rebound - e = %.2e\n", e, ce,
                back - e, ode - e);
    EXPECT_NEAR(back, e, 1e-13);
    EXPECT_NEAR(ode, e, kOdeTolerance);
  }
}

// A point mass m on a Hertzian contact K(x) = k x^(3/2) with the Hunt-Crossley factor of the
// law: m x'' = -K(x) g(1 + alpha x'), x the penetration, entering at speed v (the recorded
// impact speed), integrated with RK4 until it leaves again. Returns the rebound speed.
struct Bounce {
  double rebound_speed_m_per_s;
  double max_penetration_m;
};
Bounce point_mass_bounce(const ContactLaw& law, double mass_kg, double k, double v) {
  // Hertz contact time ~ 3.2 (m^2 / (k^2 v))^(1/5).
  const double t_contact = 3.2 * std::pow(mass_kg * mass_kg / (k * k * v), 0.2);
  const double dt = t_contact / 40000.0;
  auto accel = [&](double x, double xd) {
    if (x <= 0.0) return 0.0;
    return -k * std::pow(x, 1.5) * law.damping(-xd, v).factor / mass_kg;
  };
  double x = 0.0, xd = v, deepest = 0.0;
  for (long step = 0; step < 10'000'000; ++step) {
    const double k1x = xd, k1v = accel(x, xd);
    const double k2x = xd + 0.5 * dt * k1v, k2v = accel(x + 0.5 * dt * k1x, xd + 0.5 * dt * k1v);
    const double k3x = xd + 0.5 * dt * k2v, k3v = accel(x + 0.5 * dt * k2x, xd + 0.5 * dt * k2v);
    const double k4x = xd + dt * k3v, k4v = accel(x + dt * k3x, xd + dt * k3v);
    x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    xd += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    deepest = std::max(deepest, x);
    if (x <= 0.0 && xd < 0.0) return {-xd, deepest};
  }
  ADD_FAILURE() << "no rebound";
  return {0.0, 0.0};
}

TEST(Contact, PointMassReboundsWithTheCoefficientOfRestitutionAtAnySpeed) {
  // A femto slider's mass on a blended corner (R = 5 um, E' = 94 GPa: k = (4/3) E' sqrt(R));
  // impacts at 3, 10, 30 cm/s. The rebound ratio is e for any speed and any force law
  // (header), so what is left is RK4's error at 40000 steps over the contact, with the kink of
  // x^(3/2) at entry and the clip's blend: 1e-6 bounds it.
  constexpr double kMass_kg = 5.8e-7;
  const double k = (4.0 / 3.0) * 94e9 * std::sqrt(5e-6);
  constexpr double kRestitutionTolerance = 1e-6;
  for (double e : {0.9, 0.5, 0.2}) {
    ContactParams params = contact_params(default_config());
    params.coefficient_of_restitution = e;
    const ContactLaw law(params);
    for (double v : {0.03, 0.1, 0.3}) {
      const Bounce b = point_mass_bounce(law, kMass_kg, k, v);
      const double ratio = b.rebound_speed_m_per_s / v;
      std::printf("e = %.2f (c = %.6f), impact %.2f m/s: penetration %.3f nm, rebound %.6f m/s, "
                  "ratio %.6f (%.1e from e)\n",
                  e, law.damping_coefficient(), v, b.max_penetration_m * 1e9,
                  b.rebound_speed_m_per_s, ratio, ratio - e);
      EXPECT_NEAR(ratio, e, kRestitutionTolerance) << "e " << e << ", " << v << " m/s";
    }
  }
}

// ---------------------------------------------------------------------------------------
// Bad parameters.
// ---------------------------------------------------------------------------------------

TEST(Contact, BadParametersAreRejectedNamingTheField) {
  auto expect_rejected = [](const char* field, const std::function<void(ContactParams&)>& bad) {
    ContactParams p = contact_params(default_config());
    bad(p);
    try {
      p.validate();
      ADD_FAILURE() << field << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
    EXPECT_THROW(ContactLaw{p}, std::invalid_argument) << field;
  };
  expect_rejected("summit_height_std_m", [](ContactParams& p) { p.summit_height_std_m = 0.0; });
  expect_rejected("summit_density_per_m2", [](ContactParams& p) { p.summit_density_per_m2 = -1.0; });
  expect_rejected("summit_radius_m", [](ContactParams& p) { p.summit_radius_m = NAN; });
  expect_rejected("composite_modulus_Pa", [](ContactParams& p) { p.composite_modulus_Pa = 0.0; });
  expect_rejected("glide_height_m", [](ContactParams& p) { p.glide_height_m = -1e-9; });
  expect_rejected("coefficient_of_restitution",
                  [](ContactParams& p) { p.coefficient_of_restitution = 0.0; });
  expect_rejected("coefficient_of_restitution",
                  [](ContactParams& p) { p.coefficient_of_restitution = 1.5; });
  expect_rejected("hardness_Pa", [](ContactParams& p) { p.hardness_Pa = INFINITY; });
  expect_rejected("edge_blend_radius_m", [](ContactParams& p) { p.edge_blend_radius_m = -1e-6; });
  expect_rejected("patch_elements", [](ContactParams& p) { p.patch_elements = 2; });
  expect_rejected("screening_cells", [](ContactParams& p) { p.screening_cells = 5000; });
  expect_rejected("damping_clip_width", [](ContactParams& p) { p.damping_clip_width = 1.0; });
  expect_rejected("damping_floor", [](ContactParams& p) { p.damping_floor = 0.0; });
  expect_rejected("min_impact_speed_m_per_s",
                  [](ContactParams& p) { p.min_impact_speed_m_per_s = 0.0; });
  expect_rejected("quadrature_points", [](ContactParams& p) { p.quadrature_points = 2; });
  EXPECT_NO_THROW(contact_params(default_config()).validate());

  // A configuration's [contact] table reaches the model.
  Config config = default_config();
  config.contact.coefficient_of_restitution = 0.7;
  config.contact.glide_height_m = 5e-9;
  const ContactParams p = contact_params(config);
  EXPECT_EQ(p.coefficient_of_restitution, 0.7);
  EXPECT_EQ(p.glide_height_m, 5e-9);
  EXPECT_EQ(p.summit_density_per_m2, config.contact.summit_density_per_m2);
}

}  // namespace
}  // namespace opshock

namespace opshock {
namespace {

// The screening skips the blocks of cells whose bound is above the threshold: its clusters,
// cells below and lowest cell are those of every cell's bound evaluated (an 8-connected flood
// fill here), at attitudes flying clear, grazing and inside the disk, at thresholds that open
// none, some and all of the blocks.
TEST(ContactSurface, BlockScreeningGivesWhatEveryCellGives) {
  const SliderGeometry slider(slider_geometry_params(default_config()));
  // 256 cells along the length: whole blocks along x; 250 and 37: partial blocks at both edges.
  for (int screening : {256, 250, 37}) {
    const ContactSurface surface(slider, 0.5e-6, screening, 8);
    const int nx = surface.screening_nx(), ny = surface.screening_ny(), n = nx * ny;
    int opened_some = 0;
    for (const Attitude a : {Attitude{60e-9, 131e-6, 0.0}, Attitude{58e-9, 160e-6, 4e-6},
                             Attitude{-20e-9, -300e-6, 30e-6}, Attitude{-1e-6, 0.0, -2e-3}}) {
      std::vector<double> bound(static_cast<std::size_t>(n));
      for (int c = 0; c < n; ++c) bound[static_cast<std::size_t>(c)] = surface.cell_bound_m(c, a);
      const auto least = std::min_element(bound.begin(), bound.end());
      const ContactSurface::LowestCell low = surface.lowest_cell(a);
      EXPECT_EQ(low.bound_m, *least);
      const int at = static_cast<int>(least - bound.begin());
      EXPECT_EQ(low.arm_x_m, (at % nx + 0.5) * surface.screening_cell_m() - slider.center_m().x());
      EXPECT_EQ(low.arm_y_m, (at / nx + 0.5) * surface.screening_cell_m() - slider.center_m().y());
      for (double above : {-1e-9, 0.0, 2e-9, 20e-9, 0.3e-6, 10e-6}) {
        const double threshold = *least + above;
        std::vector<int> below, cells;
        for (int c = 0; c < n; ++c)
          if (bound[static_cast<std::size_t>(c)] < threshold) below.push_back(c);
        surface.cells_below(a, threshold, cells);
        EXPECT_EQ(cells, below);
        if (!below.empty() && static_cast<int>(below.size()) < n / 4) ++opened_some;
        // The clusters by a flood fill over every cell.
        std::vector<ScreeningCluster> expected;
        std::vector<char> seen(static_cast<std::size_t>(n), 0);
        for (int c : below) {
          if (seen[static_cast<std::size_t>(c)]) continue;
          ScreeningCluster k{c % nx, c % nx, c / nx, c / nx, bound[static_cast<std::size_t>(c)]};
          std::vector<int> stack{c};
          seen[static_cast<std::size_t>(c)] = 1;
          while (!stack.empty()) {
            const int e = stack.back();
            stack.pop_back();
            const int i = e % nx, j = e / nx;
            k = {std::min(k.i0, i), std::max(k.i1, i), std::min(k.j0, j), std::max(k.j1, j),
                 std::min(k.lowest_bound_m, bound[static_cast<std::size_t>(e)])};
            for (int jj = std::max(j - 1, 0); jj <= std::min(j + 1, ny - 1); ++jj)
              for (int ii = std::max(i - 1, 0); ii <= std::min(i + 1, nx - 1); ++ii) {
                const int f = ii + nx * jj;
                const auto u = static_cast<std::size_t>(f);
                if (seen[u] || !(bound[u] < threshold)) continue;
                seen[static_cast<std::size_t>(f)] = 1;
                stack.push_back(f);
              }
          }
          expected.push_back(k);
        }
        const std::vector<ScreeningCluster> got = surface.clusters(a, threshold);
        ASSERT_EQ(got.size(), expected.size()) << above;
        for (std::size_t q = 0; q < got.size(); ++q) {
          EXPECT_EQ(got[q].i0, expected[q].i0);
          EXPECT_EQ(got[q].i1, expected[q].i1);
          EXPECT_EQ(got[q].j0, expected[q].j0);
          EXPECT_EQ(got[q].j1, expected[q].j1);
          EXPECT_EQ(got[q].lowest_bound_m, expected[q].lowest_bound_m);
        }
      }
    }
    EXPECT_GT(opened_some, 4) << screening;  // a few blocks open: where skipping matters
    // A non-finite attitude (a diverged Newton trial) finds no cell below any threshold, as the
    // evaluation of every cell does.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const Attitude bad : {Attitude{nan, 0.0, 0.0}, Attitude{60e-9, nan, 0.0},
                               Attitude{60e-9, 131e-6, nan}}) {
      EXPECT_EQ(surface.lowest_cell(bad).bound_m, std::numeric_limits<double>::infinity());
      EXPECT_TRUE(surface.clusters(bad, 1.0).empty());
      std::vector<int> none;
      surface.cells_below(bad, 1.0, none);
      EXPECT_TRUE(none.empty());
    }
  }
}

// The smooth-face bound (ContactSurface::smooth_cell_bound_m) on a ramp, a walled pad and a
// taper with crown, camber and twist, blended with R = 5 um: at four attitudes every cell that
// has it lies below the real surface's gap over the cell (sampled on 13 x 13 points, the
// corners among them), and above the sharp bound's cell_bound_m on most of them (it is the
// tighter one); the cells near an edge or the outline have none.
TEST(ContactSurface, SmoothFaceBoundsHoldBelowTheRealSurface) {
  SliderGeometryParams p = slider_geometry_params(default_config());
  p.twist_m = 2e-9;
  RecessLayer ramp;
  ramp.depth_m = 0.3e-6;
  ramp.depth_slope_x = -0.4e-3;
  ramp.polygons = {{{0.0, 0.1e-3}, {0.4e-3, 0.05e-3}, {0.4e-3, 0.65e-3}, {0.0, 0.6e-3}}};
  p.layers.push_back(ramp);
  const Polygon pad{{0.45e-3, 0.2e-3}, {0.6e-3, 0.2e-3}, {0.6e-3, 0.5e-3}, {0.45e-3, 0.5e-3}};
  p.layers.push_back({0.0, {pad}});
  const WallShape wall{{0.0, 15e-6}, {0.0, 2.3e-6}};
  for (RecessLayer& l : wall_layers(pad, 0.0, {&wall, &wall, &wall, &wall}, p.length_m, p.width_m))
    p.layers.push_back(std::move(l));
  p.layers.push_back(taper_layer(p.length_m, p.width_m, 40e-6, 0.02));
  const SliderGeometry slider(p);
  const double r = 5e-6;
  const ContactSurface surface(slider, r, 64, 8);
  const double cell = surface.screening_cell_m();
  const Eigen::Vector2d center = slider.center_m();
  int smooth = 0, tighter = 0, near_outline_with_bound = 0;
  for (const Attitude& a : {Attitude{10e-9, 150e-6, 3e-6}, Attitude{0.0, -2e-3, 1e-3},
                            Attitude{5e-9, 0.0, 0.0}, Attitude{0.0, 0.1, -0.05}}) {
    double worst_m = -std::numeric_limits<double>::infinity();
    for (int c = 0; c < surface.screening_nx() * surface.screening_ny(); ++c) {
      const double bound = surface.smooth_cell_bound_m(c, a);
      if (!std::isfinite(bound)) continue;
      ++smooth;
      const double x0 = (c % surface.screening_nx()) * cell, y0 = (c / surface.screening_nx()) * cell;
      if (x0 < r || y0 < r || x0 + cell > p.length_m - r || y0 + cell > p.width_m - r)
        ++near_outline_with_bound;
      double sampled = std::numeric_limits<double>::infinity();
      constexpr int kSamples = 12;
      for (int b = 0; b <= kSamples; ++b)
        for (int q = 0; q <= kSamples; ++q) {
          const double x = x0 + cell * q / kSamples, y = y0 + cell * b / kSamples;
          sampled = std::min(sampled, gap_m(surface.surface_gap_m(x, y), a, x - center.x(),
                                            y - center.y()));
        }
      worst_m = std::max(worst_m, bound - sampled);
      if (bound > surface.cell_bound_m(c, a)) ++tighter;
    }
    std::printf("pitch %.0f urad, roll %.0f urad: smooth-face bound minus the sampled least "
                "gap at most %.3e m\n",
                a.pitch_rad * 1e6, a.roll_rad * 1e6, worst_m);
    EXPECT_LE(worst_m, 0.0);
  }
  std::printf("%d cell bounds on smooth faces, %d tighter than the sharp bound\n", smooth,
              tighter);
  EXPECT_GT(smooth, 0);
  EXPECT_GT(tighter, smooth / 2);
  EXPECT_EQ(near_outline_with_bound, 0);
}

TEST(ContactSurface, ScreeningBoundsHoldOnRampsTapersAndWalls) {
  // A ramp, a taper and a walled pad: each screening cell's lowest depth
  // (SliderGeometry::min_geometric_gap_m) is below the sharp surface everywhere in the cell
  // (sampled on 25 x 25 points) and attained there up to the sampling (the planes' minima are
  // at corners of the pieces); at an attitude the screening's lowest bound is below the
  // surface's lowest gap (sampled on 401 x 401 points) and within the attitude's slack of it.
  SliderGeometryParams p = slider_geometry_params(default_config());
  p.crown_m = p.camber_m = 0.0;
  RecessLayer ramp;
  ramp.depth_m = 0.3e-6;
  ramp.depth_slope_x = -0.4e-3;  // 0.3 um at x = 0 to 0.14 um at 0.4 mm
  ramp.polygons = {{{0.0, 0.1e-3}, {0.4e-3, 0.05e-3}, {0.4e-3, 0.65e-3}, {0.0, 0.6e-3}}};
  p.layers.push_back(ramp);
  const Polygon pad{{0.45e-3, 0.2e-3}, {0.6e-3, 0.2e-3}, {0.6e-3, 0.5e-3}, {0.45e-3, 0.5e-3}};
  p.layers.push_back({0.0, {pad}});
  const WallShape wall{{0.0, 15e-6}, {0.0, 2.3e-6}};
  for (RecessLayer& l : wall_layers(pad, 0.0, {&wall, &wall, &wall, &wall}, p.length_m, p.width_m))
    p.layers.push_back(std::move(l));
  p.layers.push_back(taper_layer(p.length_m, p.width_m, 40e-6, 0.02));
  const SliderGeometry slider(p);
  const ContactSurface surface(slider, 0.0, 32, 8);
  const double cell = surface.screening_cell_m();
  double worst_gap = 0.0;
  for (int j = 0; j < surface.screening_ny(); ++j) {
    for (int i = 0; i < surface.screening_nx(); ++i) {
      const double x0 = i * cell, x1 = std::min((i + 1) * cell, p.length_m);
      const double y0 = j * cell, y1 = std::min((j + 1) * cell, p.width_m);
      const double bound = slider.min_geometric_gap_m(x0, x1, y0, y1);
      double sampled = std::numeric_limits<double>::infinity();
      constexpr int kSamples = 24;
      for (int b = 0; b <= kSamples; ++b)
        for (int c = 0; c <= kSamples; ++c)
          sampled = std::min(sampled, slider.geometric_gap_m(x0 + (x1 - x0) * c / kSamples,
                                                             y0 + (y1 - y0) * b / kSamples));
      EXPECT_LE(bound, sampled + 1e-18) << i << ", " << j;
      worst_gap = std::max(worst_gap, sampled - bound);
    }
  }
  // Sampling misses a corner by at most a sample spacing: the steepest slope here is the
  // wall's, 2.3 um over 15 um, over 1/24 of a cell.
  EXPECT_LT(worst_gap, 2.3e-6 / 15e-6 * cell / 24.0 * 1.5);
  const Eigen::Vector2d center = slider.center_m();
  for (const Attitude a : {Attitude{0.0, 0.0, 0.0}, Attitude{5e-9, 120e-6, 3e-6},
                           Attitude{-2e-9, -80e-6, -10e-6}}) {
    double lowest = std::numeric_limits<double>::infinity();
    for (int b = 0; b <= 400; ++b)
      for (int c = 0; c <= 400; ++c) {
        const double x = p.length_m * c / 400.0, y = p.width_m * b / 400.0;
        lowest = std::min(lowest, gap_m(slider.geometric_gap_m(x, y), a, x - center.x(),
                                        y - center.y()));
      }
    const double bound = surface.lowest_bound_m(a);
    EXPECT_LE(bound, lowest);
    EXPECT_GE(bound, lowest - (std::abs(a.pitch_rad) + std::abs(a.roll_rad)) * cell -
                         2.3e-6 / 15e-6 * p.length_m / 400.0);
  }
}

}  // namespace
}  // namespace opshock

namespace opshock {
namespace {

// The lowest gap of the real surface against the closed form on the default slider's box
// without recesses or crown, blended with radius R: tilted by pitch and roll towards the corner
// (L, W), the lowest point lies on the corner's sphere of radius R about the outline's inset
// corner c = (L - R, W - R) (at height R), where the linear gap l(x, y) = z - pitch (x - x_c) +
// roll (y - y_c) with slope t = |grad l| plus the sphere R - sqrt(R^2 - rho^2) is least:
// rho = R t / sqrt(1 + t^2), gap = l(c) + R (1 - sqrt(1 + t^2)). The sharp corner's gap
// (what the cell centres and the Reynolds nodes see) lies R (pitch + |roll|) lower.
TEST(Contact, LowestSurfaceGapMatchesTheBlendedCornerInClosedForm) {
  SliderGeometryParams plain = slider_geometry_params(default_config());
  plain.layers.clear();
  plain.crown_m = plain.camber_m = plain.twist_m = 0.0;
  const SliderGeometry slider(plain);
  const ContactParams params = contact_params(default_config());
  const HeadDiskContact contact(params, slider);
  const double r = params.edge_blend_radius_m, length = plain.length_m, width = plain.width_m;
  const Eigen::Vector2d center = slider.center_m();
  ASSERT_GT(r, 0.0);
  // The pattern search's resolution on the sphere: spacing^2 / (2 R) (header).
  const double kGapTolerance_m =
      HeadDiskContact::kSurfaceGapResolution_m * HeadDiskContact::kSurfaceGapResolution_m /
      (2.0 * r);
  struct Tilt {
    double z_m, pitch_rad, roll_rad;
  };
  for (const Tilt& tilt : {Tilt{5e-9, 1e-3, -0.8e-3}, Tilt{-2e-9, 2e-4, -1e-6},
                           Tilt{10e-9, 131e-6, -3e-6}}) {
    const Attitude a{tilt.z_m, tilt.pitch_rad, tilt.roll_rad};
    const double xc = length - r, yc = width - r;
    const double t = std::hypot(tilt.pitch_rad, tilt.roll_rad);
    const double exact = gap_m(0.0, a, xc - center.x(), yc - center.y()) +
                         r * (1.0 - std::sqrt(1.0 + t * t));
    const double sharp = gap_m(0.0, a, length - center.x(), width - center.y());
    const HeadDiskContact::SurfaceGap g = contact.lowest_surface_gap(a);
    std::printf("pitch %.0f urad, roll %.0f urad: lowest surface gap %.6f nm at (%.4f, %.4f) mm, "
                "closed form %.6f nm (%.1e m), sharp corner %.3f nm\n",
                tilt.pitch_rad * 1e6, tilt.roll_rad * 1e6, g.gap_m * 1e9, g.point_m.x() * 1e3,
                g.point_m.y() * 1e3, exact * 1e9, g.gap_m - exact, sharp * 1e9);
    EXPECT_NEAR(g.gap_m, exact, kGapTolerance_m);
    // Where: within the sphere's tangent point of the inset corner.
    const double rho = r * t / std::sqrt(1.0 + t * t);
    EXPECT_NEAR((g.point_m - Eigen::Vector2d(xc, yc)).norm(), rho,
                2.0 * HeadDiskContact::kSurfaceGapResolution_m + std::sqrt(2.0 * r * kGapTolerance_m));
    EXPECT_GT(g.gap_m - sharp, 0.9 * r * (tilt.pitch_rad + std::abs(tilt.roll_rad)));
  }
}

// The lowest surface gap is continuous along a descent that crosses into the disk: no row
// jumps by more than the attitude moved it, and wherever it is negative the contact carries
// an impact force.
TEST(Contact, LowestSurfaceGapIsContinuousAndANegativeGapCarriesAForce) {
  const Config config = coarse_default();
  const AirBearingCase c(air_bearing_params(config));
  const HeadDiskContact contact(contact_params(config), c.reynolds);
  const Attitude top = attitude_from_nominal(c.reynolds, 3e-9, 130e-6, 4e-6);
  const double dz = 0.25e-9;
  double previous = NAN;
  int negative = 0;
  for (int k = 0; k <= 24; ++k) {
    Attitude a = top;
    a.z_m -= k * dz;
    const double g = contact.lowest_surface_gap(a).gap_m;
    if (k > 0) {
      EXPECT_NEAR(previous - g, dz, 1e-12) << "step " << k;
    }
    previous = g;
    const HeadDiskContact::Loads l = contact.loads(a);
    if (g < 0.0) {
      ++negative;
      EXPECT_GT(l.impact_force_N, 0.0) << "gap " << g << " m at step " << k;
    }
  }
  EXPECT_GT(negative, 5);
}

// The default slider's box without recesses, crown, camber or twist, blended with radius R.
SliderGeometryParams plain_box_slider() {
  SliderGeometryParams plain = slider_geometry_params(default_config());
  plain.layers.clear();
  plain.crown_m = plain.camber_m = plain.twist_m = 0.0;
  return plain;
}

// The closed form of the blended corner (LowestSurfaceGapMatchesTheBlendedCornerInClosedForm):
// the lowest gap at attitude a on the corner (L, W).
double blended_corner_gap_m(const Attitude& a, const SliderGeometryParams& p, double r,
                            const Eigen::Vector2d& center) {
  const double t = std::hypot(a.pitch_rad, a.roll_rad);
  return gap_m(0.0, a, p.length_m - r - center.x(), p.width_m - r - center.y()) +
         r * (1.0 - std::sqrt(1.0 + t * t));
}

// What history.csv's min_fly_height_m is made of (ShockSystem::outputs at a state) on the
// tilted blended box: the corner's closed form, where it lies, never above the nominal point's
// real-surface gap; and the sharp surface's figures beside it (the Reynolds nodes and the
// nominal point on the trailing edge lie R (pitch + |roll|) and R pitch lower).
TEST(Contact, ShockSystemOutputsGiveTheBlendedCornersLowestGap) {
  Config config = test_support::small_shock_case(24, 20);
  AirBearingParams abp = air_bearing_params(config);
  abp.slider = plain_box_slider();
  const AirBearingCase air(abp);
  const ContactParams params = contact_params(config);
  const HeadDiskContact contact(params, air.reynolds);
  const ModalStructure suspension = suspension_modal_structure(suspension_model_params(config));
  const ModalStructure disk = disk_modal_structure(disk_structure_params(config));
  const ShockPulse pulse(ShockShape::kHalfSine, 300.0, 0.5e-3);
  const double r = params.edge_blend_radius_m;
  const Eigen::Vector2d center = air.slider.center_m();
  const double kGapTolerance_m =
      HeadDiskContact::kSurfaceGapResolution_m * HeadDiskContact::kSurfaceGapResolution_m /
          (2.0 * r) +
      HeadDiskContact::kSurfaceGapPruning_m;
  for (const Attitude& a : {Attitude{20e-9, 1e-3, -0.8e-3}, Attitude{8e-9, 150e-6, -3e-6}}) {
    const ShockSystem system(air.reynolds, suspension, disk, pulse,
                             Eigen::VectorXd::Ones(air.reynolds.cells()), a, &contact);
    const ShockSystemOutputs o = system.outputs(system.initial_memory(), system.initial_state());
    const double exact = blended_corner_gap_m(a, abp.slider, r, center);
    std::printf("pitch %.0f urad, roll %.0f urad: min_fly_height %.6f nm at (%.4f, %.4f) mm, "
                "closed form %.6f nm; nominal %.3f nm (sharp), %.3f nm (real); Reynolds nodes "
                "%.3f nm\n",
                a.pitch_rad * 1e6, a.roll_rad * 1e6, o.min_gap.gap_m * 1e9, o.min_gap.x_m * 1e3,
                o.min_gap.y_m * 1e3, exact * 1e9, o.nominal_fly_height_m * 1e9,
                o.nominal_surface_gap_m * 1e9, o.min_node_gap.gap_m * 1e9);
    EXPECT_NEAR(o.min_gap.gap_m, exact, kGapTolerance_m);
    const double t = std::hypot(a.pitch_rad, a.roll_rad);
    EXPECT_NEAR(std::hypot(o.min_gap.x_m - (abp.slider.length_m - r),
                           o.min_gap.y_m - (abp.slider.width_m - r)),
                r * t / std::sqrt(1.0 + t * t), 1e-6);
    EXPECT_LE(o.min_gap.gap_m, o.nominal_surface_gap_m);
    EXPECT_GT(o.min_gap.gap_m - o.min_node_gap.gap_m,
              0.9 * r * (a.pitch_rad + std::abs(a.roll_rad)));
    // The nominal point on the trailing edge: the real surface's gap where the face meets the
    // blend, R inside it, is R pitch above the sharp edge's.
    const Eigen::Vector2d np = abp.slider.nominal_point_m;
    ASSERT_EQ(np.x(), abp.slider.length_m);
    EXPECT_NEAR(o.nominal_surface_gap_m - o.nominal_fly_height_m, r * a.pitch_rad, 1e-15);
  }
}

// A corner's sphere 0.2 nm inside the disk between the element centres of its cluster's patch
// (every centre clear of the disk, so a patch refined only at an interpenetrating element would
// carry nothing): the onset patch about the lowest point carries an impact force, with the
// lowest point's penetration.
TEST(Contact, ACornerInsideTheDiskBetweenTheElementCentresCarriesAForce) {
  const SliderGeometry slider(plain_box_slider());
  const ContactParams params = contact_params(default_config());
  const HeadDiskContact contact(params, slider);
  Attitude a{0.0, 1e-3, -0.8e-3};
  a.z_m = -0.2e-9 - blended_corner_gap_m(a, slider.params(), params.edge_blend_radius_m,
                                          slider.center_m());
  const HeadDiskContact::SurfaceGap low = contact.lowest_surface_gap(a);
  ASSERT_NEAR(low.gap_m, -0.2e-9, 1e-12);
  double cluster_centres_m = std::numeric_limits<double>::infinity();
  for (const ScreeningCluster& k : contact.surface().clusters(a, 0.0)) {
    const ContactPatchGeometry g = contact.surface().patch(k);
    for (int e = 0; e < g.grid.size(); ++e) {
      const std::size_t u = static_cast<std::size_t>(e);
      cluster_centres_m =
          std::min(cluster_centres_m, gap_m(g.surface_gap_m[u], a, g.arm_x_m[u], g.arm_y_m[u]));
    }
  }
  const HeadDiskContact::Loads l = contact.loads(a);
  std::printf("lowest surface gap %.4f nm; lowest element centre of the clusters' patches "
              "%.4f nm; impact %.4e N, penetration %.4f nm, %d elements pressed\n",
              low.gap_m * 1e9, cluster_centres_m * 1e9, l.impact_force_N,
              l.max_penetration_m * 1e9, l.elements_in_contact);
  ASSERT_GT(cluster_centres_m, 0.0);
  EXPECT_GT(l.impact_force_N, 0.0);
  EXPECT_GT(l.elements_in_contact, 0);
  // No element deeper than the lowest point (to the search's resolution), and the refined
  // patch's nearest centre to it within a few percent of its depth.
  EXPECT_LE(l.max_penetration_m, -low.gap_m + 1e-11);
  EXPECT_GT(l.max_penetration_m, 0.9 * -low.gap_m);
}

// A corner's sphere of radius R, tilted so that its lowest point lies 1 um from the inset
// corner (well inside the sphere's part of the surface for contacts of ~0.2 um), pressed by
// delta into the elastic half-space.
struct SphereCase {
  SliderGeometry slider{plain_box_slider()};
  ContactParams params;
  Attitude tilt{0.0, 0.15, -0.15};
  explicit SphereCase(double hardness_Pa) : params(contact_params(default_config())) {
    params.hardness_Pa = hardness_Pa;
    params.summit_density_per_m2 = 1e-30;  // no asperity loads
  }
  Attitude at_depth(double delta_m) const {
    Attitude a = tilt;
    a.z_m = -delta_m - blended_corner_gap_m(a, slider.params(), params.edge_blend_radius_m,
                                            slider.center_m());
    return a;
  }
};

// Hertz: a rigid sphere pressed delta into the half-space stores U = (8/15) E' sqrt(R)
// delta^(5/2) (the work of F = (4/3) E' sqrt(R) delta^(3/2)); the patch's elastic energy
// (A/2) p'Kp matches it to the patch's discretization (the force's own error, ~1 %).
TEST(Contact, ElasticEnergyOfASphereIsHertzs) {
  const SphereCase c(1e20);
  const HeadDiskContact contact(c.params, c.slider);
  const double r = c.params.edge_blend_radius_m, e_modulus = c.params.composite_modulus_Pa;
  constexpr double kDiscretizationTolerance = 0.03;
  for (double delta : {2e-9, 5e-9}) {
    HeadDiskContact::Energy energy;
    const HeadDiskContact::Loads l =
        contact.loads(c.at_depth(delta), Attitude{}, ContactHistory{}, nullptr, nullptr, &energy);
    const double hertz_force = (4.0 / 3.0) * e_modulus * std::sqrt(r) * std::pow(delta, 1.5);
    const double hertz_energy = (8.0 / 15.0) * e_modulus * std::sqrt(r) * std::pow(delta, 2.5);
    std::printf("delta %.1f nm: force %.5e N (Hertz %.5e), elastic energy %.5e J (Hertz %.5e), "
                "plastic %.1e J\n",
                delta * 1e9, l.impact_force_N, hertz_force, energy.elastic_J, hertz_energy,
                energy.plastic_J);
    EXPECT_NEAR(l.impact_force_N / hertz_force, 1.0, kDiscretizationTolerance);
    EXPECT_NEAR(energy.elastic_J / hertz_energy, 1.0, kDiscretizationTolerance);
    EXPECT_EQ(energy.plastic_J, 0.0);
  }
}

// The powers are the rates of the energies: at a fixed patch (the same active elements for
// +/- a tiny step) -dU_el/dt and -dU_pl/dt by central differences along the rate, elastic and
// plastic (the hardness capping the middle of the contact); and the three impact powers sum to
// the impact loads' power.
TEST(Contact, ContactPowersAreTheRatesOfItsEnergies) {
  const Attitude rate{-0.02, 0.3, 0.2};  // m/s, rad/s
  for (double hardness : {1e20, 1e9}) {
    const SphereCase c(hardness);
    const HeadDiskContact contact(c.params, c.slider);
    const Attitude a = c.at_depth(5e-9);
    ContactHistory history;
    history.impact_speed_m_per_s = 0.05;
    HeadDiskContact::Energy e;
    const HeadDiskContact::Loads l = contact.loads(a, rate, history, nullptr, nullptr, &e);
    ASSERT_GT(l.elements_in_contact, 0);
    const double dt = 1e-9 / 0.02 * 1e-3;  // the gap moves by ~1e-12 m
    const auto energy_at = [&](double s) {
      const Attitude b{a.z_m + s * rate.z_m, a.pitch_rad + s * rate.pitch_rad,
                       a.roll_rad + s * rate.roll_rad};
      HeadDiskContact::Energy out;
      contact.loads(b, rate, history, nullptr, nullptr, &out);
      return out;
    };
    const HeadDiskContact::Energy ahead = energy_at(dt), behind = energy_at(-dt);
    const double elastic_rate = (ahead.elastic_J - behind.elastic_J) / (2.0 * dt);
    const double plastic_rate = (ahead.plastic_J - behind.plastic_J) / (2.0 * dt);
    const Eigen::Vector3d w(rate.z_m, rate.pitch_rad, rate.roll_rad);
    std::printf("hardness %.0e Pa: %d elements pressed, %d plastic; elastic power %.6e W "
                "(-dU/dt %.6e), plastic %.6e W (-dU/dt %.6e), damping %.6e W; impact . rate "
                "%.6e W\n",
                hardness, l.elements_in_contact, l.plastic_elements, e.elastic_power_W,
                -elastic_rate, e.plastic_power_W, -plastic_rate, e.damping_power_W,
                l.impact.dot(w));
    const double scale = std::abs(e.elastic_power_W) + std::abs(e.plastic_power_W);
    EXPECT_NEAR(e.elastic_power_W, -elastic_rate, 1e-5 * scale);
    EXPECT_NEAR(e.plastic_power_W, -plastic_rate, 1e-5 * scale);
    EXPECT_LT(e.damping_power_W, 0.0);  // approaching: the damping takes energy
    EXPECT_NEAR(e.elastic_power_W + e.plastic_power_W + e.damping_power_W, l.impact.dot(w),
                1e-12 * (scale + std::abs(e.damping_power_W)));
    if (hardness < 1e12) {
      EXPECT_GT(l.plastic_elements, 0);
      EXPECT_GT(e.plastic_J, 0.0);
    }
  }
}

// A point mass dropped on the corner's sphere along z (the tilt fixed), under the contact's
// impact loads with its approach speed recorded (as accepted_history records it), by RK4 with
// the energies' works integrated beside it: every element approaches at the same rate, so the
// patch's force is its law of the depth times one damping factor and the rebound ratio is e
// (the calibration, header). With e = 1 the damping's work is exactly zero and the kinetic
// energy comes back; with e = 0.5 the damping dissipates (1 - e^2) of the entry energy; the
// elastic and plastic works return to zero with U_el and U_pl after the release. What is left
// is RK4's error at 600 steps with the patch's force law kinked where its refinement changes.
TEST(Contact, DropsDissipateOneMinusESquaredOfTheEntryEnergyInTheDamping) {
  constexpr double kMass_kg = 5.8e-7, kSpeed_m_per_s = 0.01;
  constexpr double kEnergyTolerance = 2e-3;  // of the entry energy
  for (double restitution : {1.0, 0.5}) {
    SphereCase c(1e20);
    c.params.coefficient_of_restitution = restitution;
    c.params.patch_elements = 8;
    const HeadDiskContact contact(c.params, c.slider);
    ContactHistory history;
    history.impact_speed_m_per_s = kSpeed_m_per_s;
    // State: z, dz/dt, and the works of the elastic, plastic and damping powers.
    using State = Eigen::Matrix<double, 5, 1>;
    const double z_touch = c.at_depth(0.0).z_m;
    const auto derivative = [&](const State& s) {
      Attitude a = c.tilt;
      a.z_m = s[0];
      HeadDiskContact::Energy e;
      const HeadDiskContact::Loads l =
          contact.loads(a, Attitude{s[1], 0.0, 0.0}, history, nullptr, nullptr, &e);
      State d;
      d << s[1], l.impact_force_N / kMass_kg, e.elastic_power_W, e.plastic_power_W,
          e.damping_power_W;
      return d;
    };
    // Hertz's contact time, 3.2 (m^2 / (E'^2 R v))^(1/5), sets the step.
    const double k = (4.0 / 3.0) * c.params.composite_modulus_Pa *
                     std::sqrt(c.params.edge_blend_radius_m);
    const double duration =
        3.22 * std::pow(kMass_kg * kMass_kg / (k * k * kSpeed_m_per_s), 0.2);
    const double dt = duration / 600.0;
    State s;
    s << z_touch + 0.5 * dt * kSpeed_m_per_s, -kSpeed_m_per_s, 0.0, 0.0, 0.0;
    State at_deepest = s;  // the last approaching state
    int steps = 0;
    for (; steps < 20000 && !(s[1] > 0.0 && s[0] > z_touch); ++steps) {
      const State k1 = derivative(s), k2 = derivative(s + 0.5 * dt * k1),
                  k3 = derivative(s + 0.5 * dt * k2), k4 = derivative(s + dt * k3);
      s += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      if (s[1] < 0.0) at_deepest = s;
    }
    Attitude at_exit = c.tilt;
    at_exit.z_m = s[0];
    HeadDiskContact::Energy exit;
    contact.loads(at_exit, Attitude{s[1], 0.0, 0.0}, history, nullptr, nullptr, &exit);
    const double entry_J = 0.5 * kMass_kg * kSpeed_m_per_s * kSpeed_m_per_s;
    const double exit_J = 0.5 * kMass_kg * s[1] * s[1];
    const double dissipated_J = -s[4];
    // At the deepest point the entry energy is in the works: stored (-W_el - W_pl, with the
    // speed ~0 there) and dissipated.
    const double deepest_J = -(at_deepest[2] + at_deepest[3] + at_deepest[4]) +
                             0.5 * kMass_kg * at_deepest[1] * at_deepest[1];
    std::printf("e = %.1f: %d steps, rebound %.6f m/s, kinetic energy lost %.6e of the entry's, "
                "damping's %.6e (1 - e^2 = %.3f); elastic work %.2e J, plastic %.2e J at the "
                "exit; works and kinetic energy at the deepest point %.6e of the entry's\n",
                restitution, steps, s[1], (entry_J - exit_J) / entry_J, dissipated_J / entry_J,
                1.0 - restitution * restitution, s[2], s[3], deepest_J / entry_J);
    EXPECT_NEAR(dissipated_J / entry_J, 1.0 - restitution * restitution, kEnergyTolerance);
    EXPECT_NEAR((entry_J - exit_J) / entry_J, 1.0 - restitution * restitution, kEnergyTolerance);
    EXPECT_NEAR((s[2] + s[3]) / entry_J, 0.0, kEnergyTolerance);
    EXPECT_NEAR(deepest_J / entry_J, 1.0, kEnergyTolerance);
    EXPECT_EQ(exit.elastic_J, 0.0);
    EXPECT_EQ(exit.plastic_J, 0.0);
    if (restitution == 1.0) {
      EXPECT_EQ(s[4], 0.0);
    }
  }
}

}  // namespace
}  // namespace opshock
