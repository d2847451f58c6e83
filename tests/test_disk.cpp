// The disk (DESIGN.md 2.4): the annular plate's matrices against the energy of an exactly
// representable shape and the spinning annulus's prestress against its equilibrium; its
// frequencies against the exact clamped-free Bessel solution with the measured mesh-convergence
// order; the default 1-inch disk's modes at rest and spinning (centrifugal stiffening,
// travelling-wave split); base-excitation participation (effective-mass completeness); the
// disk plane under the slider against the mode's own surface; mass normalization; the
// outer-diameter response to a 200 G half-sine spinning and at rest.

#include "core/config.hpp"
#include "models/annular_plate.hpp"
#include "models/disk_plane.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/disk_modes.hpp"
#include "support/annular_plate_exact.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace opshock {
namespace {

constexpr double kStandardGravity_m_per_s2 = 9.80665;

AnnularPlateParams default_params() { return annular_plate_params(default_config()); }

double rpm_to_rad_per_s(double rpm) { return rpm * 2.0 * M_PI / 60.0; }

// Composite Gauss-Legendre (16 points on each of `panels` panels) of f on [a, b]: a reference
// integrator independent of the plate's own quadrature.
double integrate(const std::function<double(double)>& f, double a, double b, int panels = 400) {
  static const double x[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                              0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                              0.9445750230732326, 0.9894009349916499};
  static const double w[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                              0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                              0.0622535239386479, 0.0271524594117541};
  double sum = 0.0;
  const double h = (b - a) / panels;
  for (int p = 0; p < panels; ++p) {
    const double mid = a + (p + 0.5) * h;
    for (int i = 0; i < 8; ++i)
      sum += w[i] * 0.5 * h * (f(mid - 0.5 * h * x[i]) + f(mid + 0.5 * h * x[i]));
  }
  return sum;
}

// ---------------------------------------------------------------------------------------------
// Parameters and matrices.

TEST(AnnularPlate, RejectsBadParametersNamingTheField) {
  struct Bad {
    const char* field;
    std::function<void(AnnularPlateParams&)> set;
  };
  const std::vector<Bad> bad = {
      {"clamp_radius_m", [](AnnularPlateParams& p) { p.clamp_radius_m = -1e-3; }},
      {"outer_radius_m", [](AnnularPlateParams& p) { p.outer_radius_m = p.clamp_radius_m; }},
      {"thickness_m", [](AnnularPlateParams& p) { p.thickness_m = 0.0; }},
      {"youngs_modulus_Pa", [](AnnularPlateParams& p) { p.youngs_modulus_Pa = NAN; }},
      {"poisson_ratio", [](AnnularPlateParams& p) { p.poisson_ratio = 0.5; }},
      {"density_kg_per_m3", [](AnnularPlateParams& p) { p.density_kg_per_m3 = -2700.0; }},
      {"elements", [](AnnularPlateParams& p) { p.elements = 0; }},
  };
  for (const Bad& b : bad) {
    AnnularPlateParams p = default_params();
    b.set(p);
    try {
      AnnularPlate plate(p);
      ADD_FAILURE() << b.field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(b.field), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(AnnularPlate(AnnularPlateParams{}), std::invalid_argument);
  const AnnularPlate plate(default_params());
  EXPECT_THROW(plate.stiffness(-1), std::invalid_argument);
  EXPECT_THROW(plate.value_at(Eigen::VectorXd::Zero(plate.dofs()), 1e-3), std::invalid_argument);
  EXPECT_THROW(plate.value_at(Eigen::VectorXd::Zero(3), 5e-3), std::invalid_argument);
}

// A cubic with W(r_i) = W'(r_i) = 0 lies in the Hermite space exactly, so the FE quadratic
// forms must equal the continuous energies (bending, membrane, kinetic) up to quadrature
// round-off, and value_at / slope_at must reproduce W and W'.
TEST(AnnularPlate, MatricesReproduceTheEnergiesOfAnExactlyRepresentableShape) {
  const AnnularPlateParams p = default_params();
  const AnnularPlate plate(p);
  const double ri = p.clamp_radius_m, ro = p.outer_radius_m, alpha = -40.0;  // 1/m
  auto w = [&](double r) { return (r - ri) * (r - ri) * (1.0 + alpha * (r - ri)); };
  auto w1 = [&](double r) { return 2.0 * (r - ri) + 3.0 * alpha * (r - ri) * (r - ri); };
  auto w2 = [&](double r) { return 2.0 + 6.0 * alpha * (r - ri); };
  Eigen::VectorXd q(plate.dofs());
  for (int i = 1; i <= plate.elements(); ++i) {
    const double r = plate.node_radii()[static_cast<size_t>(i)];
    q[2 * (i - 1)] = w(r);
    q[2 * (i - 1) + 1] = w1(r);
  }
  for (double r : {ri, 4.1e-3, 7.77e-3, 10e-3, ro}) {
    EXPECT_NEAR(plate.value_at(q, r), w(r), 1e-13 * std::abs(w(ro))) << "r = " << r;
    EXPECT_NEAR(plate.slope_at(q, r), w1(r), 1e-12 * std::abs(w1(ro))) << "r = " << r;
  }
  const double d = plate.flexural_rigidity_Nm(), nu = p.poisson_ratio, h = p.thickness_m;
  // Both quadratures are exact to rounding here; q' K q sums terms that cancel by about
  // (r_o / h_e)^4 ~ 1e4 (the 1/h^4 scale of K against the smooth shape), hence 1e-10.
  constexpr double kQuadratureRel = 1e-10;
  for (int n : {0, 1, 2, 3}) {
    const double c = AnnularPlate::theta_factor(n), n2 = static_cast<double>(n) * n;
    const double bending = c * d * integrate([&](double r) {
      const double kr = w2(r), kt = w1(r) / r - n2 * w(r) / (r * r);
      const double tw = w1(r) / r - w(r) / (r * r);
      return (kr * kr + kt * kt + 2.0 * nu * kr * kt + 2.0 * (1.0 - nu) * n2 * tw * tw) * r;
    }, ri, ro);
    const double membrane = c * h * integrate([&](double r) {
      const MembraneStress s = plate.membrane_stress_per_omega2(r);
      return (s.radial_Pa_s2 * w1(r) * w1(r) + s.hoop_Pa_s2 * n2 * w(r) * w(r) / (r * r)) * r;
    }, ri, ro);
    const double kinetic = c * p.density_kg_per_m3 * h *
                           integrate([&](double r) { return w(r) * w(r) * r; }, ri, ro);
    EXPECT_NEAR(q.dot(plate.stiffness(n) * q), bending, kQuadratureRel * bending) << "n = " << n;
    EXPECT_NEAR(q.dot(plate.geometric_stiffness(n) * q), membrane, kQuadratureRel * membrane)
        << "n = " << n;
    EXPECT_NEAR(q.dot(plate.mass(n) * q), kinetic, kQuadratureRel * kinetic) << "n = " << n;
  }
}

// The closed-form prestress: u_r(r_i) = 0, sigma_r(r_o) = 0, radial equilibrium
// d(r sigma_r)/dr - sigma_theta + rho Omega^2 r^2 = 0, and Hooke's law with the strains of u_r.
TEST(AnnularPlate, SpinningAnnulusPrestressSatisfiesItsEquations) {
  const AnnularPlateParams p = default_params();
  const AnnularPlate plate(p);
  const double ri = p.clamp_radius_m, ro = p.outer_radius_m, nu = p.poisson_ratio;
  const double e = p.youngs_modulus_Pa, rho = p.density_kg_per_m3;
  const double scale = rho * ro * ro;  // the stress scale per Omega^2
  EXPECT_NEAR(plate.radial_displacement_per_omega2(ri), 0.0, 1e-15 * scale * ro / e);
  EXPECT_NEAR(plate.membrane_stress_per_omega2(ro).radial_Pa_s2, 0.0, 1e-14 * scale);
  constexpr double kStep = 1e-6;  // m; central differences, truncation ~ (kStep / r)^2
  constexpr double kFdRel = 1e-7;
  for (double r = ri + 2 * kStep; r < ro - 2 * kStep; r += 0.37e-3) {
    const MembraneStress s = plate.membrane_stress_per_omega2(r);
    EXPECT_GT(s.radial_Pa_s2, 0.0);  // tension: the disk stiffens
    EXPECT_GT(s.hoop_Pa_s2, 0.0);
    const auto rs = [&](double x) { return x * plate.membrane_stress_per_omega2(x).radial_Pa_s2; };
    const double equilibrium = (rs(r + kStep) - rs(r - kStep)) / (2 * kStep) - s.hoop_Pa_s2 +
                               rho * r * r;
    EXPECT_NEAR(equilibrium, 0.0, kFdRel * scale) << "r = " << r;
    const double u = plate.radial_displacement_per_omega2(r);
    const double du = (plate.radial_displacement_per_omega2(r + kStep) -
                       plate.radial_displacement_per_omega2(r - kStep)) / (2 * kStep);
    EXPECT_NEAR(s.radial_Pa_s2, e / (1 - nu * nu) * (du + nu * u / r), kFdRel * scale);
    EXPECT_NEAR(s.hoop_Pa_s2, e / (1 - nu * nu) * (u / r + nu * du), kFdRel * scale);
  }
}

// ---------------------------------------------------------------------------------------------
// (a) Frequencies against the exact clamped-free annular plate, and the convergence order.

constexpr int kOrders[] = {0, 1, 2};
constexpr int kModesPerN = 3;
constexpr double kDefaultMeshRel = 0.005;  // 0.5 % at the default mesh, the requirement
// Cubic Hermite elements approximate the 4th-order plate with energy-norm error O(h^2), so the
// eigenvalues converge as O(h^4) (twice the energy rate); the requirement is better than 3.
constexpr double kMinOrder = 3.0;

struct ExactCase {
  AnnularPlateParams params;
  std::vector<double> exact_Hz;  // per (n, m), n-major
};

ExactCase exact_case() {
  ExactCase c{default_params(), {}};
  const AnnularPlate plate(c.params);
  const test_support::ClampedFreeAnnularPlate exact{
      c.params.clamp_radius_m / c.params.outer_radius_m, c.params.poisson_ratio};
  for (int n : kOrders)
    for (double lambda : exact.eigenvalues(n, kModesPerN))
      c.exact_Hz.push_back(test_support::annular_plate_omega(
                               lambda, c.params.outer_radius_m, plate.flexural_rigidity_Nm(),
                               c.params.density_kg_per_m3 * c.params.thickness_m) /
                           (2.0 * M_PI));
  return c;
}

std::vector<double> fe_rest_Hz(AnnularPlateParams params, int elements) {
  params.elements = elements;
  std::vector<double> f;
  for (const DiskMode& m :
       compute_disk_modes(AnnularPlate(params), 0.0, kOrders[2], kModesPerN))
    f.push_back(m.frequency_Hz);
  return f;
}

TEST(DiskModes, MatchTheExactClampedFreeAnnularPlateWithMeasuredOrder) {
  const ExactCase c = exact_case();
  const std::vector<int> meshes = {3, 6, 12, c.params.elements};
  ASSERT_EQ(c.params.elements, 24);  // the default mesh (disk.elements)
  std::vector<std::vector<double>> err;  // [mesh][mode] relative frequency error
  for (int e : meshes) {
    const std::vector<double> f = fe_rest_Hz(c.params, e);
    std::vector<double> row;
    for (size_t i = 0; i < f.size(); ++i) row.push_back(f[i] / c.exact_Hz[i] - 1.0);
    err.push_back(row);
  }
  std::printf("  clamped-free annular plate, r_i/r_o = %.4f, nu = %.2f: FE (Hermite) vs Bessel\n",
              c.params.clamp_radius_m / c.params.outer_radius_m, c.params.poisson_ratio);
  std::printf("  %2s %2s %12s %12s %11s %11s %11s %11s  %5s %5s %5s\n", "n", "m", "exact Hz",
              "FE(24) Hz", "err(3)", "err(6)", "err(12)", "err(24)", "p3-6", "p6-12", "p12-24");
  for (size_t i = 0; i < c.exact_Hz.size(); ++i) {
    const int n = kOrders[i / kModesPerN], m = static_cast<int>(i % kModesPerN);
    std::vector<double> order;
    for (size_t k = 0; k + 1 < meshes.size(); ++k)
      order.push_back(std::log(std::abs(err[k][i] / err[k + 1][i])) /
                      std::log(static_cast<double>(meshes[k + 1]) / meshes[k]));
    std::printf("  %2d %2d %12.3f %12.3f %11.3e %11.3e %11.3e %11.3e  %5.2f %5.2f %5.2f\n", n, m,
                c.exact_Hz[i], c.exact_Hz[i] * (1.0 + err.back()[i]), err[0][i], err[1][i],
                err[2][i], err[3][i], order[0], order[1], order[2]);
    EXPECT_LT(std::abs(err.back()[i]), kDefaultMeshRel) << "n = " << n << ", m = " << m;
    // Rayleigh-Ritz: the conforming FE bounds every eigenvalue from above.
    for (size_t k = 0; k < meshes.size(); ++k) EXPECT_GT(err[k][i], 0.0);
    EXPECT_GT(order[1], kMinOrder) << "n = " << n << ", m = " << m;
    EXPECT_GT(order[2], kMinOrder) << "n = " << n << ", m = " << m;
  }
}

// ---------------------------------------------------------------------------------------------
// (b) The default 1-inch disk at rest and spinning.

TEST(DiskModes, DefaultDiskStiffensWithSpeedAndSplitsTravellingWaves) {
  const Config config = default_config();
  const AnnularPlate plate(annular_plate_params(config));
  const int max_n = config.disk.max_nodal_diameters;
  const double rpm = config.operating.rpm;
  ASSERT_EQ(rpm, 3600.0);
  const std::vector<DiskMode> at_rest = compute_disk_modes(plate, 0.0, max_n, kModesPerN);
  const std::vector<DiskMode> at_rpm = compute_disk_modes(plate, rpm, max_n, kModesPerN);
  const std::vector<DiskMode> at_2rpm = compute_disk_modes(plate, 2.0 * rpm, max_n, kModesPerN);
  ASSERT_EQ(at_rpm.size(), static_cast<size_t>((max_n + 1) * kModesPerN));
  const double f_rot = rpm / 60.0;
  const double omega = rpm_to_rad_per_s(rpm);
  std::printf("  default disk (%.1f mm x %.3f mm, clamp r %.1f mm), %d elements\n",
              2e3 * plate.params().outer_radius_m, 1e3 * plate.params().thickness_m,
              1e3 * plate.params().clamp_radius_m, plate.elements());
  std::printf("  %2s %2s %11s %13s %13s %11s %11s %13s %11s\n", "n", "m", "rest Hz",
              "3600 rpm Hz", "stiffening", "forward Hz", "backward Hz", "7200 rpm Hz",
              "Gamma kg^.5");
  for (size_t i = 0; i < at_rpm.size(); ++i) {
    const DiskMode &r0 = at_rest[i], &r1 = at_rpm[i], &r2 = at_2rpm[i];
    std::printf("  %2d %2d %11.2f %13.2f %12.4f%% %11.2f %11.2f %13.2f %11.3e\n", r1.n, r1.m,
                r1.frequency_Hz, r1.frequency_spinning_Hz,
                100.0 * (r1.frequency_spinning_Hz / r1.frequency_Hz - 1.0), r1.forward_Hz,
                r1.backward_Hz, r2.frequency_spinning_Hz, r1.participation);
    ASSERT_EQ(r1.n, static_cast<int>(i) / kModesPerN);
    ASSERT_EQ(r1.m, static_cast<int>(i) % kModesPerN);
    // Vanishes at rest, exactly; grows with speed.
    EXPECT_EQ(r0.frequency_spinning_Hz, r0.frequency_Hz);
    EXPECT_EQ(r1.frequency_Hz, r0.frequency_Hz);
    EXPECT_GT(r1.frequency_spinning_Hz, r1.frequency_Hz);
    EXPECT_GT(r2.frequency_spinning_Hz, r1.frequency_spinning_Hz);
    // The stiffening is Omega^2 times the mode's geometric stiffness to first order in Omega^2
    // (Rayleigh quotient; the second-order term is (Omega / omega)^2 smaller, < 1e-3 here).
    const ModalBasis rest = disk_spinning_basis(plate, 0.0, r1.n);
    const Eigen::VectorXd phi = rest.shapes.col(r1.m);
    const double w0 = 2.0 * M_PI * r1.frequency_Hz, w1 = 2.0 * M_PI * r1.frequency_spinning_Hz;
    const double predicted = omega * omega * phi.dot(plate.geometric_stiffness(r1.n) * phi);
    EXPECT_NEAR(w1 * w1 - w0 * w0, predicted, 1e-3 * predicted);
    // Travelling waves seen from the slider.
    if (r1.n == 0) {
      EXPECT_EQ(r1.forward_Hz, r1.frequency_spinning_Hz);
      EXPECT_EQ(r1.backward_Hz, r1.frequency_spinning_Hz);
    } else {
      ASSERT_GT(r1.frequency_spinning_Hz, r1.n * f_rot);  // no critical speed below 3600 rpm
      EXPECT_NEAR(r1.forward_Hz - r1.backward_Hz, 2.0 * r1.n * f_rot, 1e-9 * r1.forward_Hz);
      EXPECT_NEAR(0.5 * (r1.forward_Hz + r1.backward_Hz), r1.frequency_spinning_Hz,
                  1e-12 * r1.forward_Hz);
    }
  }
}

// m counts nodal circles: the m-th mode of each n changes sign m times between clamp and rim.
TEST(DiskModes, RankWithinNCountsNodalCircles) {
  const AnnularPlate plate(default_params());
  const AnnularPlateParams& p = plate.params();
  for (int n : kOrders) {
    const ModalBasis basis = disk_spinning_basis(plate, 3600.0, n);
    for (int m = 0; m < kModesPerN; ++m) {
      int sign_changes = 0;
      double previous = 0.0;
      constexpr int kSamples = 2000;
      for (int i = 1; i <= kSamples; ++i) {
        const double r = p.clamp_radius_m +
                         (p.outer_radius_m - p.clamp_radius_m) * i / static_cast<double>(kSamples);
        const double v = plate.value_at(basis.shapes.col(m), r);
        if (previous != 0.0 && (v < 0.0) != (previous < 0.0)) ++sign_changes;
        previous = v;
      }
      EXPECT_EQ(sign_changes, m) << "n = " << n;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// (c) Base-excitation participation.

TEST(DiskModes, ParticipationFactorsAreCompleteOverTheAxisymmetricModes) {
  const Config config = default_config();
  std::printf("  %8s %16s %16s %14s %12s %16s\n", "elements", "sum Gamma^2 kg",
              "(Mr)'M^-1(Mr) kg", "annulus kg", "deficit", "Gamma_(0,0)^2 kg");
  double previous_deficit = 0.0, previous_umbrella = 0.0;
  for (int elements : {6, 12, 24, 48}) {
    AnnularPlateParams p = annular_plate_params(config);
    p.elements = elements;
    const AnnularPlate plate(p);
    const Eigen::VectorXd mr = -plate.base_excitation_load();  // (M_full r) on the free DOFs
    const ModalBasis all = disk_spinning_basis(plate, config.operating.rpm, 0);
    ASSERT_EQ(all.modes(), plate.dofs());
    const Eigen::VectorXd gamma = all.shapes.transpose() * mr;
    const double sum = gamma.squaredNorm();
    // Completeness of the modes: Phi Phi' = M_ff^-1, so sum Gamma^2 = (Mr)' M_ff^-1 (Mr).
    const double complete = mr.dot(plate.mass(0).llt().solve(mr));
    // The consistent mass of the rigid translation is the annulus's mass exactly (the
    // integrand rho h r is a polynomial); what the free DOFs do not carry is the clamp node's
    // residual mass r_c' (M_cc - M_cf M_ff^-1 M_fc) r_c, which goes to 0 with the element size.
    const double deficit = 1.0 - sum / plate.annulus_mass_kg();
    std::printf("  %8d %16.10e %16.10e %14.10e %12.3e %16.10e\n", elements, sum, complete,
                plate.annulus_mass_kg(), deficit, gamma[0] * gamma[0]);
    EXPECT_NEAR(sum, complete, 1e-11 * complete);
    EXPECT_GT(deficit, 0.0);
    EXPECT_LT(deficit, 2.0 * p.density_kg_per_m3 * p.thickness_m * 2.0 * M_PI * p.clamp_radius_m *
                           (p.outer_radius_m - p.clamp_radius_m) / elements /
                           plate.annulus_mass_kg());  // below the clamp element's mass
    if (previous_deficit > 0.0) {
      EXPECT_LT(deficit, 0.6 * previous_deficit);  // first order in the element size
      // The umbrella mode's effective mass, which the shock run uses, converges like its
      // eigenvalue (about h^4): it changes by < 1e-6 from 24 to 48 elements.
      EXPECT_LT(std::abs(gamma[0] * gamma[0] / previous_umbrella - 1.0),
                elements >= 48 ? 1e-6 : 1e-3);
    }
    previous_deficit = deficit;
    previous_umbrella = gamma[0] * gamma[0];
  }
  const AnnularPlate plate(annular_plate_params(config));
  // compute_disk_modes: n = 0 participations are the basis's, n > 0 are zero.
  const ModalBasis basis = disk_spinning_basis(plate, config.operating.rpm, 0);
  const Eigen::VectorXd mr = -plate.base_excitation_load();
  for (const DiskMode& m : compute_disk_modes(plate, config.operating.rpm, 3, kModesPerN)) {
    if (m.n == 0) {
      EXPECT_NEAR(m.participation, basis.shapes.col(m.m).dot(mr),
                  1e-12 * std::sqrt(plate.annulus_mass_kg()));
      EXPECT_NE(m.participation, 0.0);
    } else {
      EXPECT_EQ(m.participation, 0.0);
    }
  }
  // The umbrella mode carries most of the mass.
  EXPECT_GT(basis.shapes.col(0).dot(mr) * basis.shapes.col(0).dot(mr),
            0.5 * plate.annulus_mass_kg());
}

// ---------------------------------------------------------------------------------------------
// (d) The disk plane under the slider.

DiskModeAtSlider at_slider(const AnnularPlate& plate, const Eigen::VectorXd& shape, double r) {
  return {plate.value_at(shape, r), plate.slope_at(shape, r), 0.0};
}

TEST(DiskPlane, PitchVanishesAtZeroSkewAndGrowsWithSkew) {
  const Config config = default_config();
  const AnnularPlate plate(annular_plate_params(config));
  const ModalBasis basis = disk_axisymmetric_basis(plate, config.operating.rpm, 20e3);
  const double r = config.operating.radius_m;
  const DiskModeAtSlider umbrella = at_slider(plate, basis.shapes.col(0), r);
  ASSERT_NE(umbrella.radial_slope, 0.0);
  const std::vector<DiskModeAtSlider> modes = {umbrella};
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 1e-6);
  const DiskPlane zero = disk_plane(q, modes, 0.0);
  EXPECT_EQ(zero.pitch_rad, 0.0);
  EXPECT_EQ(zero.roll_rad, 1e-6 * umbrella.radial_slope);
  EXPECT_EQ(zero.z_m, 1e-6 * umbrella.value_m);
  std::printf("  umbrella mode at r = %.1f mm, q = 1e-6: z_d = %.4e m\n", 1e3 * r, zero.z_m);
  double previous = 0.0;
  for (double skew_deg : {2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 45.0}) {
    const double skew = skew_deg * M_PI / 180.0;
    const DiskPlane plus = disk_plane(q, modes, skew), minus = disk_plane(q, modes, -skew);
    std::printf("  skew %+5.1f deg: pitch %+.4e rad, roll %+.4e rad\n", skew_deg, plus.pitch_rad,
                plus.roll_rad);
    EXPECT_GT(std::abs(plus.pitch_rad), previous);
    EXPECT_DOUBLE_EQ(minus.pitch_rad, -plus.pitch_rad);
    EXPECT_DOUBLE_EQ(plus.roll_rad, minus.roll_rad);
    EXPECT_LT(std::abs(plus.roll_rad), std::abs(zero.roll_rad));
    EXPECT_EQ(plus.z_m, zero.z_m);
    previous = std::abs(plus.pitch_rad);
  }
}

// The plane against the mode's own surface: at a point (dx, dy) of the slider the disk lies at
// w(|position|) cos(n alpha) (alpha the angle about the spindle from the slider's radial line,
// toward t); its slopes along the slider's x and y axes must be -pitch_d and +roll_d, as the
// gap formula of DESIGN.md 1 requires.
TEST(DiskPlane, MatchesTheSlopesOfTheDiskSurfaceUnderTheSlider) {
  const Config config = default_config();
  const AnnularPlate plate(annular_plate_params(config));
  const double r = config.operating.radius_m;
  constexpr double kPhase = 0.3;  // rad: puts the slider off the nodal lines of n > 0 modes
  constexpr double kDelta = 1e-7;  // m, central differences
  for (int n : {0, 1, 2}) {
    const ModalBasis basis = disk_spinning_basis(plate, config.operating.rpm, n);
    const Eigen::VectorXd shape = basis.shapes.col(0);
    auto surface = [&](const Eigen::Vector2d& pos) {  // pos in the (t, r) frame, spindle at 0
      const double alpha = std::atan2(pos.x(), pos.y());
      return plate.value_at(shape, pos.norm()) * std::cos(n * (alpha + kPhase));
    };
    const DiskModeAtSlider mode{plate.value_at(shape, r) * std::cos(n * kPhase),
                                plate.slope_at(shape, r) * std::cos(n * kPhase),
                                -n * plate.value_at(shape, r) * std::sin(n * kPhase) / r};
    for (double skew_deg : {-20.0, 0.0, 7.0, 15.0}) {
      const double psi = skew_deg * M_PI / 180.0;
      const Eigen::Vector2d ex(std::cos(psi), std::sin(psi)), ey(-std::sin(psi), std::cos(psi));
      const Eigen::Vector2d centre(0.0, r);
      const double dz_dx = (surface(centre + kDelta * ex) - surface(centre - kDelta * ex)) /
                           (2 * kDelta);
      const double dz_dy = (surface(centre + kDelta * ey) - surface(centre - kDelta * ey)) /
                           (2 * kDelta);
      const DiskPlane plane = disk_plane(Eigen::VectorXd::Ones(1), {mode}, psi);
      const double tol = 1e-6 * std::abs(mode.radial_slope) + 1e-6 * std::abs(mode.value_m) / r;
      EXPECT_NEAR(plane.z_m, surface(centre), 1e-12 * std::abs(mode.value_m));
      EXPECT_NEAR(-plane.pitch_rad, dz_dx, tol) << "n = " << n << ", skew " << skew_deg;
      EXPECT_NEAR(plane.roll_rad, dz_dy, tol) << "n = " << n << ", skew " << skew_deg;
    }
  }
  EXPECT_THROW(disk_plane(Eigen::VectorXd::Ones(2), {DiskModeAtSlider{}}, 0.0),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// (e) Mass normalization.

TEST(DiskModes, ShapesAreMassNormalized) {
  const Config config = default_config();
  const AnnularPlate plate(annular_plate_params(config));
  constexpr double kOrthonormalTol = 1e-10;
  for (int n : {0, 1, 2, 4}) {
    for (double rpm : {0.0, 3600.0}) {
      const ModalBasis b = disk_spinning_basis(plate, rpm, n);
      const Eigen::MatrixXd g = b.shapes.transpose() * plate.mass(n) * b.shapes;
      EXPECT_LT((g - Eigen::MatrixXd::Identity(g.rows(), g.cols())).cwiseAbs().maxCoeff(),
                kOrthonormalTol)
          << "n = " << n << ", rpm = " << rpm;
    }
  }
  constexpr double kCutoff_Hz = 100e3;
  const ModalBasis b = disk_axisymmetric_basis(plate, config.operating.rpm, kCutoff_Hz);
  ASSERT_GT(b.modes(), 2);
  EXPECT_LE(b.frequency_Hz(b.modes() - 1), kCutoff_Hz);
  EXPECT_GT(disk_spinning_basis(plate, config.operating.rpm, 0).frequency_Hz(b.modes()),
            kCutoff_Hz);
  const Eigen::MatrixXd g = b.shapes.transpose() * plate.mass(0) * b.shapes;
  EXPECT_LT((g - Eigen::MatrixXd::Identity(b.modes(), b.modes())).cwiseAbs().maxCoeff(),
            kOrthonormalTol);
  EXPECT_THROW(compute_disk_modes(plate, -1.0, 2, 2), std::invalid_argument);
  EXPECT_THROW(compute_disk_modes(plate, 3600.0, 2, plate.dofs() + 1), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The study's finding: for an axial 200 G half-sine the outer-diameter response of
// the spinning disk and of the disk at rest differ by a few percent at most. Modal
// superposition of the n = 0 modes below 20 kHz, q'' + 2 zeta omega q' + omega^2 q = Gamma a(t)
// (DESIGN.md 1: every mass feels +m a(t)), integrated by classical RK4 at 200 steps per period
// of the highest mode kept.

struct OdResponse {
  double max_m = 0.0, min_m = 0.0;
};

OdResponse outer_diameter_response(const AnnularPlate& plate, double rpm, const Config& config) {
  constexpr double kCutoff_Hz = 20e3;
  const ModalBasis b = disk_axisymmetric_basis(plate, rpm, kCutoff_Hz);
  const Eigen::VectorXd gamma = b.shapes.transpose() * (-plate.base_excitation_load());
  const double zeta = config.disk.modal_damping_ratio;
  const double amplitude = 200.0 * kStandardGravity_m_per_s2, width = config.shock.width_s;
  auto shock = [&](double t) { return t <= width ? amplitude * std::sin(M_PI * t / width) : 0.0; };
  Eigen::VectorXd od(b.modes());
  for (int j = 0; j < b.modes(); ++j) od[j] = plate.value_at(b.shapes.col(j), plate.params().outer_radius_m);
  const double dt = 1.0 / (200.0 * kCutoff_Hz);
  const int steps = static_cast<int>(std::ceil(config.shock.duration_s / dt));
  const Eigen::ArrayXd w = b.omega_rad_per_s.array();
  Eigen::ArrayXd q = Eigen::ArrayXd::Zero(b.modes()), v = q;
  auto acc = [&](const Eigen::ArrayXd& x, const Eigen::ArrayXd& y, double t) -> Eigen::ArrayXd {
    return gamma.array() * shock(t) - 2.0 * zeta * w * y - w * w * x;
  };
  OdResponse r;
  for (int s = 0; s < steps; ++s) {
    const double t = s * dt;
    const Eigen::ArrayXd k1q = v, k1v = acc(q, v, t);
    const Eigen::ArrayXd k2q = v + 0.5 * dt * k1v, k2v = acc(q + 0.5 * dt * k1q, k2q, t + 0.5 * dt);
    const Eigen::ArrayXd k3q = v + 0.5 * dt * k2v, k3v = acc(q + 0.5 * dt * k2q, k3q, t + 0.5 * dt);
    const Eigen::ArrayXd k4q = v + dt * k3v, k4v = acc(q + dt * k3q, k4q, t + dt);
    q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    const double z = od.dot(q.matrix());
    r.max_m = std::max(r.max_m, z);
    r.min_m = std::min(r.min_m, z);
  }
  return r;
}

TEST(DiskShock, OuterDiameterResponseSpinningAndAtRestDifferByAFewPercentAtMost) {
  const Config config = default_config();
  const AnnularPlate plate(annular_plate_params(config));
  const OdResponse rest = outer_diameter_response(plate, 0.0, config);
  const OdResponse spin = outer_diameter_response(plate, config.operating.rpm, config);
  const double d_max = spin.max_m / rest.max_m - 1.0, d_min = spin.min_m / rest.min_m - 1.0;
  std::printf("  200 G, %.2f ms half-sine, outer diameter: at rest %+.4f / %+.4f um, "
              "%.0f rpm %+.4f / %+.4f um (%+.3f %% / %+.3f %%)\n",
              1e3 * config.shock.width_s, 1e6 * rest.max_m, 1e6 * rest.min_m, config.operating.rpm,
              1e6 * spin.max_m, 1e6 * spin.min_m, 100.0 * d_max, 100.0 * d_min);
  EXPECT_GT(rest.max_m, 0.0);  // a positive shock moves the disk toward +z (toward the slider)
  constexpr double kFewPercent = 0.03;
  EXPECT_LT(std::abs(d_max), kFewPercent);
  EXPECT_LT(std::abs(d_min), kFewPercent);
  EXPECT_LT(spin.max_m, rest.max_m);  // stiffer when spinning
  // Quasi-static check: the pulse (0.5 ms) is long against the umbrella period, so the peak
  // is near the static deflection under 200 G, K^-1 (M r) a.
  const Eigen::VectorXd static_dofs =
      plate.stiffness(0).llt().solve(-plate.base_excitation_load()) * 200.0 *
      kStandardGravity_m_per_s2;
  const double static_od = plate.value_at(static_dofs, plate.params().outer_radius_m);
  std::printf("  static deflection of the outer diameter under 200 G: %+.4f um\n", 1e6 * static_od);
  EXPECT_NEAR(rest.max_m, static_od, 0.5 * static_od);
}

}  // namespace
}  // namespace opshock
