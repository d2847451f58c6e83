// The suspension (DESIGN.md 2.3): frame beam elements against the exact cantilever frequencies
// (bending, sway, torsion) with the measured mesh-convergence orders and rotation invariance;
// the built-in 1-inch suspension's reference modes and their characters; dK/dp and eigenvalue
// sensitivities against finite differences; modal participation and the slider's shock
// contributions; the imported modal CSV reader; the config keys.

#include "core/config.hpp"
#include "core/config_schema.hpp"
#include "models/frame_beam.hpp"
#include "models/modal_import.hpp"
#include "models/suspension.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/modal_response.hpp"
#include "solvers/analysis/suspension_modes.hpp"
#include "solvers/generalized_eigen.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace opshock {
namespace {

namespace fs = std::filesystem;

double frequency_Hz(double omega_rad_per_s) { return omega_rad_per_s / (2.0 * M_PI); }

// ---------------------------------------------------------------------------------------------
// Analytic reference: the uniform clamped-free Euler-Bernoulli beam and shaft.
//   bending   omega_k = (beta_k L)^2 sqrt(EI / (rho A L^4)), cos(bL) cosh(bL) = -1;
//   torsion   omega_k = (2k - 1) pi / (2L) sqrt(GJ / (rho I_p)).

constexpr double kCantileverBetaL[3] = {1.8751040687119611, 4.6940911329741746,
                                        7.8547574382376126};

double cantilever_bending_omega(int k, double ei, double rho_a, double length) {
  const double bl = kCantileverBetaL[k];
  return bl * bl * std::sqrt(ei / (rho_a * std::pow(length, 4)));
}

double cantilever_torsion_omega(int k, double gj, double rho_ip, double length) {
  return (2.0 * (k + 1) - 1.0) * M_PI / (2.0 * length) * std::sqrt(gj / rho_ip);
}

// A steel strip 20 mm wide (local y) and 2 mm thick (local z), 200 mm long: bending about y is
// 100 times softer than sway about z, so the families separate.
constexpr double kLength_m = 0.2;
BeamSection steel_strip() {
  const double e = 200e9, g = e / 2.6, rho = 7800.0, b = 20e-3, t = 2e-3;
  BeamSection s;
  s.axial_stiffness_N = e * b * t;
  s.bending_stiffness_y_Nm2 = e * b * t * t * t / 12.0;
  s.bending_stiffness_z_Nm2 = e * t * b * b * b / 12.0;
  s.torsion_stiffness_Nm2 = g * b * t * t * t / 3.0;
  s.mass_per_length_kg_per_m = rho * b * t;
  s.polar_inertia_per_length_kg_m = rho * b * t * (b * b + t * t) / 12.0;
  return s;
}

// A cantilever of n equal elements from the origin along `axis`, clamped at the origin.
FrameModel cantilever(int elements, const Eigen::Vector3d& axis = Eigen::Vector3d::UnitX(),
                      const Eigen::Vector3d& z_hint = Eigen::Vector3d::UnitZ()) {
  FrameModel frame;
  int node = frame.add_node(Eigen::Vector3d::Zero());
  frame.fix_node(node);
  for (int e = 1; e <= elements; ++e) {
    const int next = frame.add_node(kLength_m * e / elements * axis.normalized());
    frame.add_beam(node, next, steel_strip(), z_hint);
    node = next;
  }
  return frame;
}

// The share of a mode's kinetic energy phi' M phi (= 1) in the DOFs `dofs` of every node.
double kinetic_share(const FrameModel& frame, const Eigen::MatrixXd& mass,
                     const Eigen::VectorXd& shape, const std::vector<Dof>& dofs) {
  const Eigen::VectorXd m_phi = mass * shape;
  double share = 0.0;
  for (int node = 0; node < frame.nodes(); ++node)
    for (const Dof dof : dofs) {
      const int i = frame.dof_index(node, dof);
      if (i >= 0) share += shape[i] * m_phi[i];
    }
  return share / shape.dot(m_phi);
}

// The circular frequencies of the modes whose kinetic energy is mostly (> 0.99) in `dofs`.
std::vector<double> family_omegas(const FrameModel& frame, const std::vector<Dof>& dofs) {
  const Eigen::MatrixXd m = frame.mass();
  const ModalBasis basis = solve_generalized_eigen(frame.stiffness(), m);
  std::vector<double> omegas;
  for (int i = 0; i < basis.modes(); ++i)
    if (kinetic_share(frame, m, basis.shapes.col(i), dofs) > 0.99)
      omegas.push_back(basis.omega_rad_per_s[i]);
  return omegas;
}

const std::vector<Dof> kBendingDofs = {Dof::kUz, Dof::kRy};  // deflection along local z
const std::vector<Dof> kSwayDofs = {Dof::kUy, Dof::kRz};
const std::vector<Dof> kTorsionDofs = {Dof::kRx};

// The mesh of the accuracy checks, and the brief's tolerance at it.
constexpr int kCantileverElements = 20;
constexpr double kCantileverTolerance = 1e-3;  // 0.1 %

// ---------------------------------------------------------------------------------------------
// Frame elements.

TEST(FrameBeam, ElementMatricesAreSymmetricWithTheRightRigidModes) {
  const BeamSection s = steel_strip();
  const Matrix12d k = beam_stiffness_local(s, 0.01);
  const Matrix12d m = beam_mass_local(s, 0.01);
  EXPECT_LT((k - k.transpose()).norm(), 1e-12 * k.norm());
  EXPECT_LT((m - m.transpose()).norm(), 1e-12 * m.norm());
  // Six rigid-body modes: three translations and three small rotations about node a.
  const Eigen::SelfAdjointEigenSolver<Matrix12d> eig(k);
  int zero = 0;
  for (int i = 0; i < 12; ++i) zero += std::abs(eig.eigenvalues()[i]) < 1e-9 * k.norm();
  EXPECT_EQ(zero, 6);
  // Rotation about z by r moves node b (at x = l) by u_y = l r: stress-free.
  Eigen::Matrix<double, 12, 1> rotation_z = Eigen::Matrix<double, 12, 1>::Zero();
  rotation_z[5] = rotation_z[11] = 1.0;
  rotation_z[6 + 1] = 0.01;
  EXPECT_LT((k * rotation_z).norm(), 1e-9 * k.norm());
  // Rotation about y by r moves node b by u_z = -l r (r_y = -dw/dx).
  Eigen::Matrix<double, 12, 1> rotation_y = Eigen::Matrix<double, 12, 1>::Zero();
  rotation_y[4] = rotation_y[10] = 1.0;
  rotation_y[6 + 2] = -0.01;
  EXPECT_LT((k * rotation_y).norm(), 1e-9 * k.norm());
  // The consistent mass carries the element's mass in each translation.
  Eigen::Matrix<double, 12, 1> translation_z = Eigen::Matrix<double, 12, 1>::Zero();
  translation_z[2] = translation_z[8] = 1.0;
  EXPECT_NEAR(translation_z.dot(m * translation_z), s.mass_per_length_kg_per_m * 0.01,
              1e-14);
}

TEST(FrameBeam, CantileverBendingSwayAndTorsionMatchTheExactFrequencies) {
  const FrameModel frame = cantilever(kCantileverElements);
  const BeamSection s = steel_strip();
  const std::vector<double> bending = family_omegas(frame, kBendingDofs);
  const std::vector<double> sway = family_omegas(frame, kSwayDofs);
  const std::vector<double> torsion = family_omegas(frame, kTorsionDofs);
  ASSERT_GE(bending.size(), 3u);
  ASSERT_GE(sway.size(), 3u);
  ASSERT_GE(torsion.size(), 2u);
  std::printf("cantilever, %d elements: mode, computed Hz, exact Hz, relative error\n",
              kCantileverElements);
  for (int k = 0; k < 3; ++k) {
    const double exact = cantilever_bending_omega(k, s.bending_stiffness_y_Nm2,
                                                  s.mass_per_length_kg_per_m, kLength_m);
    std::printf("  bending %d  %10.4f %10.4f %9.2e\n", k + 1, frequency_Hz(bending[k]),
                frequency_Hz(exact), bending[k] / exact - 1.0);
    EXPECT_NEAR(bending[k] / exact, 1.0, kCantileverTolerance) << "bending " << k + 1;
    const double exact_sway = cantilever_bending_omega(k, s.bending_stiffness_z_Nm2,
                                                       s.mass_per_length_kg_per_m, kLength_m);
    EXPECT_NEAR(sway[k] / exact_sway, 1.0, kCantileverTolerance) << "sway " << k + 1;
  }
  for (int k = 0; k < 2; ++k) {
    const double exact = cantilever_torsion_omega(k, s.torsion_stiffness_Nm2,
                                                  s.polar_inertia_per_length_kg_m, kLength_m);
    std::printf("  torsion %d  %10.4f %10.4f %9.2e\n", k + 1, frequency_Hz(torsion[k]),
                frequency_Hz(exact), torsion[k] / exact - 1.0);
  }
  // Linear torsion elements with consistent mass overestimate by about (k h)^2 / 24 for the
  // wavenumber k = (2n - 1) pi / (2L): 2.6e-4 for the first mode at 20 elements.
  const double first_torsion = cantilever_torsion_omega(0, s.torsion_stiffness_Nm2,
                                                        s.polar_inertia_per_length_kg_m, kLength_m);
  EXPECT_NEAR(torsion[0] / first_torsion, 1.0, kCantileverTolerance);
}

// Relative errors e(n) on meshes n, 2n: the observed order log2(e(n) / e(2n)).
double observed_order(const std::function<double(int)>& relative_error, int elements) {
  return std::log2(relative_error(elements) / relative_error(2 * elements));
}

TEST(FrameBeam, CantileverConvergesAtTheElementsOrders) {
  const BeamSection s = steel_strip();
  // Cubic Hermite bending converges as h^4 in the eigenvalue (so in the frequency), linear
  // torsion as h^2.
  const auto bending_error = [&](int n) {
    const double exact = cantilever_bending_omega(1, s.bending_stiffness_y_Nm2,
                                                  s.mass_per_length_kg_per_m, kLength_m);
    return family_omegas(cantilever(n), kBendingDofs)[1] / exact - 1.0;
  };
  const auto torsion_error = [&](int n) {
    const double exact = cantilever_torsion_omega(0, s.torsion_stiffness_Nm2,
                                                  s.polar_inertia_per_length_kg_m, kLength_m);
    return family_omegas(cantilever(n), kTorsionDofs)[0] / exact - 1.0;
  };
  const double bending_order = observed_order(bending_error, 4);
  const double torsion_order = observed_order(torsion_error, 8);
  std::printf("observed order: bending (mode 2, 4 -> 8 elements) %.2f, torsion (mode 1, "
              "8 -> 16) %.2f\n",
              bending_order, torsion_order);
  EXPECT_NEAR(bending_order, 4.0, 0.3);
  EXPECT_NEAR(torsion_order, 2.0, 0.1);
}

TEST(FrameBeam, RotatedCantileverHasTheSameSpectrum) {
  const Eigen::Vector3d axis(1.0, 2.0, 2.0), hint(0.3, -1.0, 0.7);
  const FrameModel aligned = cantilever(8);
  const FrameModel rotated = cantilever(8, axis, hint);
  const ModalBasis a = solve_generalized_eigen(aligned.stiffness(), aligned.mass());
  const ModalBasis b = solve_generalized_eigen(rotated.stiffness(), rotated.mass());
  ASSERT_EQ(a.modes(), b.modes());
  for (int i = 0; i < a.modes(); ++i)
    EXPECT_NEAR(b.omega_rad_per_s[i] / a.omega_rad_per_s[i], 1.0, 1e-9) << "mode " << i;
}

TEST(FrameBeam, RotationMapsTheHintIntoTheLocalXZPlane) {
  const Eigen::Matrix3d r =
      beam_rotation(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 3, 0), Eigen::Vector3d(0, 0, 1));
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_LT((r.row(0).transpose() - Eigen::Vector3d::UnitY()).norm(), 1e-14);
  EXPECT_LT((r.row(2).transpose() - Eigen::Vector3d::UnitZ()).norm(), 1e-14);
  EXPECT_THROW(beam_rotation(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                             Eigen::Vector3d::UnitZ()),
               std::invalid_argument);
  EXPECT_THROW(beam_rotation(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                             Eigen::Vector3d::UnitZ()),
               std::invalid_argument);
}

TEST(FrameModel, OffsetPointMassMovesRigidlyWithItsNode) {
  FrameModel frame;
  const int node = frame.add_node(Eigen::Vector3d::Zero());
  const Eigen::Vector3d offset(0.1, 0.2, -0.3);
  frame.add_point_mass(node, 2.0, Eigen::Vector3d(1.0, 2.0, 3.0), offset);
  const Eigen::MatrixXd m = frame.mass();
  // A small rotation w moves the mass by w x offset: kinetic form m |w x e|^2 + w' I w.
  const Eigen::Vector3d w(0.3, -0.5, 0.7);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(6);
  u.tail<3>() = w;
  EXPECT_NEAR(u.dot(m * u), 2.0 * w.cross(offset).squaredNorm() + 1.0 * 0.09 + 2.0 * 0.25 + 3.0 * 0.49,
              1e-12);
}

TEST(FrameModel, FixedAndTiedDofsAreEliminated) {
  FrameModel frame;
  const int a = frame.add_node(Eigen::Vector3d::Zero());
  const int b = frame.add_node(Eigen::Vector3d::UnitX());
  const int c = frame.add_node(Eigen::Vector3d::UnitX());
  frame.fix_node(a);
  frame.tie(c, Dof::kUz, b, Dof::kUz);
  frame.tie(c, Dof::kUx, a, Dof::kUx);  // tied to a fixed DOF: fixed
  EXPECT_EQ(frame.full_dofs(), 18);
  EXPECT_EQ(frame.dofs(), 18 - 6 - 2);
  EXPECT_EQ(frame.dof_index(a, Dof::kRy), -1);
  EXPECT_EQ(frame.dof_index(c, Dof::kUx), -1);
  EXPECT_EQ(frame.dof_index(c, Dof::kUz), frame.dof_index(b, Dof::kUz));
  // A spring between tied DOFs stores no energy; one to ground does.
  frame.add_spring(b, Dof::kUz, c, Dof::kUz, 5.0);
  frame.add_ground_spring(c, Dof::kRx, 7.0);
  const Eigen::MatrixXd k = frame.stiffness();
  EXPECT_EQ(k(frame.dof_index(b, Dof::kUz), frame.dof_index(b, Dof::kUz)), 0.0);
  EXPECT_EQ(k(frame.dof_index(c, Dof::kRx), frame.dof_index(c, Dof::kRx)), 7.0);
  const Eigen::MatrixXd t = frame.reduction();
  EXPECT_EQ(t.rows(), 18);
  EXPECT_EQ(t.cols(), frame.dofs());
}

// ---------------------------------------------------------------------------------------------
// The built-in suspension.

struct ReferenceMode {
  double frequency_Hz;
  const char* character;
};
// DESIGN.md 2.3, the 1-inch suspension of the reference study.
constexpr ReferenceMode kReferenceModes[] = {
    {300.0, "first bending"},
    {500.0, "first torsion"},
    {2000.0, "second bending"},
    {3000.0, "flexure torsion"},
};
constexpr double kReferenceTolerance = 0.10;  // DESIGN.md 2.3: within 10 %
// The built-in model's modes up to 20 kHz (the reference modes and the flexure modes above
// them), 2 % damping.
constexpr SuspensionModeOptions kReferenceBand{0.02, 20000.0};

TEST(Suspension, DefaultReproducesTheReferenceModes) {
  const Suspension suspension{suspension_params(default_config())};
  const SuspensionModes modes = compute_suspension_modes(suspension, kReferenceBand);
  std::printf("built-in suspension, %d DOFs: mode, Hz, character, participation (kg^1/2), "
              "strain energy > 10 %%\n",
              suspension.dofs());
  for (int i = 0; i < modes.basis.modes(); ++i) {
    std::printf("  %2d %9.1f  %-24s %10.3e ", i + 1, modes.modes[i].frequency_Hz,
                modes.modes[i].character.c_str(), modes.participation_z[i]);
    for (const auto& [name, share] : suspension.strain_energy_fractions(modes.basis.shapes.col(i)))
      if (share > 0.1) std::printf(" %s %.2f", name.c_str(), share);
    std::printf("\n");
  }
  ASSERT_GE(modes.basis.modes(), 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(modes.modes[i].frequency_Hz / kReferenceModes[i].frequency_Hz, 1.0,
                kReferenceTolerance)
        << kReferenceModes[i].character;
    EXPECT_EQ(modes.modes[i].character, kReferenceModes[i].character);
  }
  // The character words of the modes above: flexure bending next.
  EXPECT_EQ(modes.modes[4].character, "flexure bending");
}

TEST(Suspension, DefaultIsMeshConverged) {
  // Doubling every section's elements moves the reference modes by well under 0.1 %.
  SuspensionParams fine = suspension_params(default_config());
  fine.hinge_elements *= 2;
  fine.load_beam_elements *= 2;
  fine.flexure_elements *= 2;
  const SuspensionModes coarse_modes =
      compute_suspension_modes(Suspension{suspension_params(default_config())}, kReferenceBand);
  const SuspensionModes fine_modes = compute_suspension_modes(Suspension{fine}, kReferenceBand);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(fine_modes.modes[i].frequency_Hz / coarse_modes.modes[i].frequency_Hz, 1.0, 1e-3);
}

TEST(Suspension, DofsOfTheSliderAndTheBaseInfluence) {
  const Suspension suspension{suspension_params(default_config())};
  const SuspensionDofs& d = suspension.dof_indices();
  for (const int i : {d.slider_z, d.slider_pitch, d.slider_roll, d.dimple_z}) {
    EXPECT_GE(i, 0);
    EXPECT_LT(i, suspension.dofs());
  }
  EXPECT_NE(d.slider_z, d.dimple_z);
  // r is the rigid unit translation along z; its kinetic form is the mass that moves with the
  // base: every section, the slider and the root imbalance, less what the clamp holds (the
  // consistent mass of the clamped hinge element keeps 156/420 of it on its free node).
  const SuspensionParams& p = suspension.params();
  const Eigen::VectorXd& r = suspension.base_influence();
  const double sections_kg =
      p.density_kg_per_m3 *
      (p.hinge_length_m * p.hinge_width_m * p.hinge_thickness_m +
       p.load_beam_length_m * p.load_beam_width_m * p.load_beam_thickness_m +
       p.flexure_length_m * p.flexure_width_m * p.flexure_thickness_m);
  const double clamped_element_kg = p.density_kg_per_m3 * p.hinge_length_m * p.hinge_width_m *
                                    p.hinge_thickness_m / p.hinge_elements;
  const double free_kg = sections_kg + p.slider_mass_kg() + p.root_imbalance_mass_kg -
                         (1.0 - 156.0 / 420.0) * clamped_element_kg;
  EXPECT_NEAR(r.dot(suspension.mass() * r) / free_kg, 1.0, 1e-12);
  EXPECT_EQ(r[d.slider_z], 1.0);
  EXPECT_EQ(r[d.slider_pitch], 0.0);
}

TEST(Suspension, ParticipationIsCompleteOverAllModes) {
  // sum_i Gamma_i^2 = r' M r for the full modal basis (mass-normalized shapes).
  const Suspension suspension{suspension_params(default_config())};
  SuspensionModeOptions all;
  all.cutoff_Hz = 1e12;
  const SuspensionModes modes = compute_suspension_modes(suspension, all);
  EXPECT_EQ(modes.basis.modes(), suspension.dofs());
  const Eigen::VectorXd& r = suspension.base_influence();
  EXPECT_NEAR(modes.participation_z.squaredNorm() / r.dot(suspension.mass() * r), 1.0, 1e-9);
}

TEST(Suspension, SliderShockResponseIsDominatedByTheStudysModes) {
  // Quasi-static modal contributions Gamma_i phi_i(dof) / omega_i^2 to the slider's response
  // per unit shock acceleration (the study's 200 G response, figure 7, is these ringing):
  // z from the first bending mode; pitch from first bending and the 2000 Hz second bending;
  // roll from the torsion mode, with the flexure torsion mode above it.
  const Suspension suspension{suspension_params(default_config())};
  const SuspensionModes modes = compute_suspension_modes(suspension, kReferenceBand);
  const SuspensionDofs& d = suspension.dof_indices();
  const auto contribution = [&](int mode, int dof) {
    const double w = modes.basis.omega_rad_per_s[mode];
    return std::abs(modes.participation_z[mode] * modes.basis.shapes(dof, mode) / (w * w));
  };
  const auto largest = [&](int dof, int skip) {
    int best = -1;
    for (int i = 0; i < modes.basis.modes(); ++i)
      if (i != skip && (best < 0 || contribution(i, dof) > contribution(best, dof))) best = i;
    return best;
  };
  std::printf("slider response per m/s^2 of shock: mode, Hz, |z| m, |pitch| rad, |roll| rad\n");
  for (int i = 0; i < 6; ++i)
    std::printf("  %d %8.1f %10.3e %10.3e %10.3e\n", i + 1, modes.modes[i].frequency_Hz,
                contribution(i, d.slider_z), contribution(i, d.slider_pitch),
                contribution(i, d.slider_roll));
  EXPECT_EQ(largest(d.slider_z, -1), 0);
  EXPECT_GT(contribution(0, d.slider_z), 50.0 * contribution(largest(d.slider_z, 0), d.slider_z));
  EXPECT_EQ(largest(d.slider_pitch, -1), 0);
  EXPECT_EQ(largest(d.slider_pitch, 0), 2);
  EXPECT_EQ(largest(d.slider_roll, -1), 1);
  EXPECT_GT(contribution(3, d.slider_roll), 0.0);
}

TEST(Suspension, ParametersByName) {
  SuspensionParams p = suspension_params(default_config());
  const std::vector<std::string>& names = SuspensionParams::parameter_names();
  ASSERT_EQ(names.size(), 9u);
  EXPECT_EQ(names.front(), "hinge_stiffness_Nm_per_rad");
  for (const std::string& name : names) {
    p.set(name, 2.0 * p.get(name));
  }
  EXPECT_EQ(p.hinge_stiffness_Nm_per_rad, 2.0 * suspension_params(default_config()).hinge_stiffness_Nm_per_rad);
  EXPECT_EQ(p.gimbal_roll_stiffness_Nm_per_rad,
            2.0 * suspension_params(default_config()).gimbal_roll_stiffness_Nm_per_rad);
  try {
    p.get("hinge_stiffnes");
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("hinge_stiffnes\""), std::string::npos);
  }
  SuspensionParams bad = suspension_params(default_config());
  bad.flexure_torsion_stiffness_Nm2 = -1.0;
  try {
    Suspension{bad};
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("flexure_torsion_stiffness_Nm2"), std::string::npos);
  }
}

// dK/dp is exact: K is linear in each parameter, so a central difference agrees to round-off.
TEST(Suspension, StiffnessDerivativesMatchFiniteDifferences) {
  const SuspensionParams base = suspension_params(default_config());
  const Suspension suspension{base};
  constexpr double kStep = 1e-3;  // relative; a linear K has no truncation error
  for (const std::string& name : SuspensionParams::parameter_names()) {
    SuspensionParams plus = base, minus = base;
    const double p = base.get(name);
    plus.set(name, p * (1.0 + kStep));
    minus.set(name, p * (1.0 - kStep));
    const Eigen::MatrixXd fd = (Suspension{plus}.stiffness() - Suspension{minus}.stiffness()) /
                               (2.0 * kStep * p);
    const Eigen::MatrixXd& exact = suspension.stiffness_derivative(name);
    // Round-off of K's entries (|K| eps) amplified by 1 / (2 step p).
    const double tolerance = 1e-12 * suspension.stiffness().norm() / (kStep * p);
    EXPECT_LT((fd - exact).norm(), tolerance) << name;
    EXPECT_GT(exact.norm(), 0.0) << name;
    EXPECT_EQ(suspension.mass_derivative(name).norm(), 0.0) << name;
  }
  EXPECT_THROW(suspension.stiffness_derivative("in-plane"), std::invalid_argument);
}

// The inverse tool's sensitivity dlambda/dp = phi' (dK/dp - lambda dM/dp) phi, compared in the
// scaled form d ln(lambda) / d ln(p) (the mode's strain-energy share of p) with a central
// difference of the eigenvalue.
TEST(Suspension, EigenvalueSensitivitiesMatchFiniteDifferences) {
  const SuspensionParams base = suspension_params(default_config());
  const Suspension suspension{base};
  const ModalBasis modes = solve_generalized_eigen(suspension.stiffness(), suspension.mass());
  constexpr int kModes = 6;
  // The largest eigenvalue (~(2 pi 4.5 MHz)^2, a flexure rotation) puts round-off of ~1e-10
  // relative on the reference modes' eigenvalues: ~1e-7 in d ln lambda at a step of 1e-3, about
  // the size of the central difference's h^2 truncation (5e-7 measured at worst).
  constexpr double kStep = 1e-3;
  constexpr double kTolerance = 5e-6;
  std::vector<Eigen::VectorXd> plus_lambda, minus_lambda;
  for (const std::string& name : SuspensionParams::parameter_names()) {
    SuspensionParams plus = base, minus = base;
    plus.set(name, base.get(name) * (1.0 + kStep));
    minus.set(name, base.get(name) * (1.0 - kStep));
    const Suspension sp{plus}, sm{minus};
    const ModalBasis mp = solve_generalized_eigen(sp.stiffness(), sp.mass());
    const ModalBasis mm = solve_generalized_eigen(sm.stiffness(), sm.mass());
    for (int i = 0; i < kModes; ++i) {
      const Eigen::VectorXd phi = modes.shapes.col(i);
      const double lambda = std::pow(modes.omega_rad_per_s[i], 2);
      const Eigen::MatrixXd dk = suspension.stiffness_derivative(name);
      const Eigen::MatrixXd dm = suspension.mass_derivative(name);
      const double analytic = base.get(name) * phi.dot((dk - lambda * dm) * phi) / lambda;
      const double fd = (std::log(std::pow(mp.omega_rad_per_s[i], 2)) -
                         std::log(std::pow(mm.omega_rad_per_s[i], 2))) /
                        (std::log1p(kStep) - std::log1p(-kStep));
      EXPECT_NEAR(analytic, fd, kTolerance) << name << ", mode " << i + 1;
    }
  }
  // K is homogeneous of degree 1 in the stiffness parameters: their shares add up to 1.
  for (int i = 0; i < kModes; ++i) {
    double sum = 0.0;
    for (const auto& [name, share] : suspension.strain_energy_fractions(modes.shapes.col(i)))
      sum += share;
    EXPECT_NEAR(sum, 1.0, 1e-9) << "mode " << i + 1;
  }
}

TEST(SuspensionModes, CutoffAndDampingFromTheOptions) {
  const Suspension suspension{suspension_params(default_config())};
  SuspensionModeOptions options;
  options.cutoff_Hz = 2500.0;
  options.damping_ratio = 0.05;
  const SuspensionModes modes = compute_suspension_modes(suspension, options);
  ASSERT_EQ(modes.basis.modes(), 3);
  ASSERT_EQ(modes.modes.size(), 3u);
  EXPECT_EQ(modes.participation_z.size(), 3);
  for (const SuspensionMode& mode : modes.modes) {
    EXPECT_LE(mode.frequency_Hz, 2500.0);
    EXPECT_EQ(mode.damping_ratio, 0.05);
  }
  options.damping_ratio = 1.0;
  EXPECT_THROW(compute_suspension_modes(suspension, options), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The imported modal CSV.

class ModalCsv : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("opshock_test_suspension_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  // The message of reading `text` from a file; fails the test if it reads.
  std::string error_of(const std::string& text) const {
    const fs::path path = write("modes.csv", text);
    try {
      read_suspension_modal_csv(path);
    } catch (const std::invalid_argument& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
      return message;
    }
    ADD_FAILURE() << "expected std::invalid_argument for:\n" << text;
    return {};
  }
  fs::path dir_;
};

const char* const kHeader =
    "frequency_Hz,damping_ratio,dimple_z,slider_z,slider_pitch,slider_roll,participation_z\n";

#define EXPECT_MESSAGE(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST_F(ModalCsv, BuiltInModesRoundTrip) {
  const Suspension suspension{suspension_params(default_config())};
  const SuspensionModalData data =
      suspension_modal_data(suspension, compute_suspension_modes(suspension, kReferenceBand));
  ASSERT_FALSE(data.modes.empty());
  const fs::path path = write("built_in.csv", suspension_modal_csv(data));
  const SuspensionModalData reread = read_suspension_modal_csv(path);
  EXPECT_EQ(reread.source, path.string());
  ASSERT_EQ(reread.modes.size(), data.modes.size());
  for (std::size_t i = 0; i < data.modes.size(); ++i) {
    EXPECT_EQ(reread.modes[i].frequency_Hz, data.modes[i].frequency_Hz);
    EXPECT_EQ(reread.modes[i].slider_pitch, data.modes[i].slider_pitch);
    EXPECT_EQ(reread.modes[i].participation_z, data.modes[i].participation_z);
  }
}

TEST_F(ModalCsv, AcceptsCommentsBlankLinesCrlfAndAnyColumnOrder) {
  const fs::path path = write(
      "external.csv",
      "\xEF\xBB\xBF# exported from an external FE program\r\n"
      "\r\n"
      "slider_z, frequency_Hz ,damping_ratio,dimple_z,slider_pitch,slider_roll,participation_z\r\n"
      "-800.5,300.0,0.02,-800,7.4e4,-3.5e4,-1.8e-3\r\n"
      "# a comment between rows\n"
      "1.5,2000,0,2,3,4,5\n\n");
  const SuspensionModalData data = read_suspension_modal_csv(path);
  ASSERT_EQ(data.modes.size(), 2u);
  EXPECT_EQ(data.modes[0].frequency_Hz, 300.0);
  EXPECT_EQ(data.modes[0].slider_z, -800.5);
  EXPECT_EQ(data.modes[0].slider_pitch, 7.4e4);
  EXPECT_EQ(data.modes[0].participation_z, -1.8e-3);
  EXPECT_EQ(data.modes[1].damping_ratio, 0.0);
  EXPECT_EQ(data.modes[1].slider_roll, 4.0);
}

TEST_F(ModalCsv, RejectsEachClassOfBadFileNamingLineAndColumn) {
  const std::string row = "300,0.02,1,2,3,4,5\n";
  // Empty, or a header with no rows.
  EXPECT_MESSAGE(error_of(""), "empty: expected the header frequency_Hz,damping_ratio");
  EXPECT_MESSAGE(error_of("# only a comment\n\n"), "empty");
  EXPECT_MESSAGE(error_of(kHeader), "no modes");
  // Header: missing, unknown, duplicate columns.
  EXPECT_MESSAGE(error_of("frequency_Hz,damping_ratio,dimple_z,slider_z,slider_pitch,"
                          "participation_z\n" + row),
                 "line 1 (header): column \"slider_roll\" is missing");
  EXPECT_MESSAGE(error_of("frequency_Hz,damping_ratio,dimple_z,slider_z,slider_pich,"
                          "slider_roll,participation_z\n" + row),
                 "line 1 (header), field 5: unknown column \"slider_pich\"");
  EXPECT_MESSAGE(error_of("frequency_Hz,damping_ratio,dimple_z,slider_z,slider_pitch,"
                          "slider_roll,participation_z,slider_z\n" + row),
                 "line 1, column \"slider_z\": appears twice");
  // Rows: field count, not a number, NaN and infinity.
  EXPECT_MESSAGE(error_of(std::string(kHeader) + row + "500,0.02,1,2,3\n"),
                 "line 3: 5 fields, the header (line 1) has 7");
  EXPECT_MESSAGE(error_of(std::string(kHeader) + "300,0.02,1,abc,3,4,5\n"),
                 "line 2, column \"slider_z\": \"abc\" is not a number");
  EXPECT_MESSAGE(error_of(std::string(kHeader) + "300,0.02,1,2,3,,5\n"),
                 "line 2, column \"slider_roll\": \"\" is not a number");
  EXPECT_MESSAGE(error_of(std::string(kHeader) + "300,0.02,1,2,nan,4,5\n"),
                 "line 2, column \"slider_pitch\": \"nan\" is not a finite number");
  EXPECT_MESSAGE(error_of(std::string(kHeader) + "300,0.02,1,2,3,4,inf\n"),
                 "line 2, column \"participation_z\": \"inf\" is not a finite number");
  // Frequencies: negative, zero, not ascending.
  EXPECT_MESSAGE(error_of(std::string(kHeader) + "-300,0.02,1,2,3,4,5\n"),
                 "line 2, column \"frequency_Hz\": -300 must be > 0");
  EXPECT_MESSAGE(error_of(std::string(kHeader) + "0,0.02,1,2,3,4,5\n"),
                 "line 2, column \"frequency_Hz\": 0 must be > 0");
  EXPECT_MESSAGE(error_of(std::string(kHeader) + row + "# c\n280,0.02,1,2,3,4,5\n"),
                 "line 4, column \"frequency_Hz\": 280 is not above the previous mode's 300");
  EXPECT_MESSAGE(error_of(std::string(kHeader) + row + row),
                 "line 3, column \"frequency_Hz\": 300 is not above");
  // Damping outside [0, 1).
  EXPECT_MESSAGE(error_of(std::string(kHeader) + "300,1,1,2,3,4,5\n"),
                 "line 2, column \"damping_ratio\": 1 is outside [0, 1)");
  EXPECT_MESSAGE(error_of(std::string(kHeader) + "300,-0.01,1,2,3,4,5\n"),
                 "line 2, column \"damping_ratio\": -0.01 is outside [0, 1)");
}

TEST_F(ModalCsv, MissingFileIsNamed) {
  const fs::path path = dir_ / "no-such-modes.csv";
  try {
    read_suspension_modal_csv(path);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_MESSAGE(error.what(), path.string() + ": cannot read the suspension modal file (no such file)");
  }
}

// ---------------------------------------------------------------------------------------------
// Configuration.

TEST(SuspensionConfig, EveryStiffnessParameterIsAKey) {
  const Config config = default_config();
  EXPECT_TRUE(config.suspension.modal_file.empty());
  const SuspensionParams from_config = suspension_params(config);
  EXPECT_NO_THROW(from_config.validate());
  for (const std::string& name : SuspensionParams::parameter_names()) {
    const std::string key = suspension_parameter_key(name);
    EXPECT_NE(find_config_key("suspension", key.substr(key.find('.') + 1)), nullptr) << key;
  }
  EXPECT_EQ(suspension_parameter_key("gimbal_pitch_stiffness_Nm_per_rad"),
            "suspension.pitch_stiffness_Nm_per_rad");
  EXPECT_THROW(suspension_parameter_key("youngs_modulus_Pa"), std::invalid_argument);
  EXPECT_NEAR(from_config.slider_mass_kg(), 4250.0 * 0.85e-3 * 0.70e-3 * 0.23e-3, 1e-18);
  // Overrides reach the model.
  const Config changed = load_config(std::nullopt, {"suspension.hinge_stiffness_Nm_per_rad=2e-3",
                                                    "suspension.roll_stiffness_Nm_per_rad=1e-5"});
  EXPECT_EQ(suspension_params(changed).hinge_stiffness_Nm_per_rad, 2e-3);
  EXPECT_EQ(suspension_params(changed).gimbal_roll_stiffness_Nm_per_rad, 1e-5);
}

TEST_F(ModalCsv, ConfigTakesTheImportedFileOrTheBuiltInModel) {
  const SuspensionModalData built_in = suspension_modal_data(suspension_model_params(default_config()));
  EXPECT_EQ(built_in.source, "built-in suspension model");
  ASSERT_GE(built_in.modes.size(), 4u);
  EXPECT_EQ(built_in.modes[0].damping_ratio, default_config().suspension.modal_damping_ratio);

  const fs::path path = write("fe.csv", std::string(kHeader) + "310,0.03,1,2,3,4,5\n" +
                                            "510,0.01,1,2,3,4,5\n" + "25000,0.02,1,2,3,4,5\n");
  const Config config = load_config(std::nullopt, {"suspension.modal_file=\"" + path.string() +
                                                   "\"", "suspension.mode_cutoff_Hz=20000"});
  const SuspensionModalData imported = suspension_modal_data(suspension_model_params(config));
  ASSERT_EQ(imported.modes.size(), 2u);  // 25 kHz is above the 20 kHz cut-off
  EXPECT_EQ(imported.modes[0].damping_ratio, 0.03);
  EXPECT_EQ(imported.modes[1].frequency_Hz, 510.0);
}

// The limiters' load-beam points: the FE's own DOFs at nodes and at the dimple, the cubic
// Hermite deflection in between (exact for a cubic), the flexure's end carried on rigidly.
TEST(Suspension, LoadBeamPointsInterpolateTheFrame) {
  const Suspension suspension{suspension_params(default_config())};
  const SuspensionDofs& d = suspension.dof_indices();
  const FrameModel& frame = suspension.frame();
  const Eigen::RowVectorXd at_dimple = suspension.load_beam_z_weights(0.0, 0.0);
  EXPECT_EQ(at_dimple[d.dimple_z], 1.0);
  EXPECT_EQ(at_dimple.cwiseAbs().sum(), 1.0);
  // A cubic deflection u = a + b X + c X^2 + e X^3 with a twist linear in X, put on the DOFs.
  const auto cubic = [](double x) { return 1e-6 * (0.3 + 2 * x + 40 * x * x - 900 * x * x * x); };
  const auto slope = [](double x) { return 1e-6 * (2 + 80 * x - 2700 * x * x); };
  const auto twist = [](double x) { return 1e-3 * (0.5 - 20 * x); };
  Eigen::VectorXd u = Eigen::VectorXd::Zero(suspension.dofs());
  int dimple_node = -1;
  for (int n = 0; n < frame.nodes(); ++n) {
    const double x = frame.position_m(n).x();
    if (frame.dof_index(n, Dof::kUz) == d.dimple_z) dimple_node = n;
    if (frame.dof_index(n, Dof::kUz) < 0 || frame.dof_index(n, Dof::kUz) == d.slider_z) continue;
    u[frame.dof_index(n, Dof::kUz)] = cubic(x);
    u[frame.dof_index(n, Dof::kRy)] = -slope(x);  // r_y = -du/dx
    u[frame.dof_index(n, Dof::kRx)] = twist(x);
  }
  ASSERT_GE(dimple_node, 0);
  const double x_dimple = frame.position_m(dimple_node).x();
  for (const double x : {-1.37e-3, -0.4e-3, -0.05e-3, -4.9e-3}) {
    const double y = 0.2e-3, at = x_dimple + x;
    EXPECT_NEAR(suspension.load_beam_z_weights(x, y).dot(u), cubic(at) + y * twist(at),
                1e-12 * 1e-6) << x;
  }
  // Beyond the dimple: the end's tangent line and twist.
  const double beyond = 0.3e-3;
  EXPECT_NEAR(suspension.load_beam_z_weights(beyond, -0.1e-3).dot(u),
              cubic(x_dimple) + beyond * slope(x_dimple) - 0.1e-3 * twist(x_dimple), 1e-18);
  EXPECT_THROW(suspension.load_beam_z_weights(-x_dimple - 1e-6, 0.0), std::invalid_argument);
  EXPECT_THROW(suspension.load_beam_z_weights(NAN, 0.0), std::invalid_argument);
}

// The modal file's load_beam_z@NAME columns: read, written back, required for each limiter of
// the configuration and refused when no limiter has that name.
TEST_F(ModalCsv, LoadBeamColumnsForTheLimiters) {
  const std::string text = "frequency_Hz,load_beam_z@tab,damping_ratio,dimple_z,slider_z,"
                           "slider_pitch,slider_roll,participation_z,load_beam_z@lift\n"
                           "310,-7,0.03,1,2,3,4,5,8\n510,-9,0.01,1,2,3,4,5,10\n";
  const fs::path path = write("fe.csv", text);
  const SuspensionModalData data = read_suspension_modal_csv(path);
  ASSERT_EQ(data.load_beam_points, (std::vector<std::string>{"tab", "lift"}));
  EXPECT_EQ(data.modes[1].load_beam_z, (std::vector<double>{-9.0, 10.0}));
  const SuspensionModalData reread =
      read_suspension_modal_csv(write("again.csv", suspension_modal_csv(data)));
  EXPECT_EQ(reread.load_beam_points, data.load_beam_points);
  EXPECT_EQ(reread.modes[0].load_beam_z, data.modes[0].load_beam_z);
  EXPECT_MESSAGE(error_of("frequency_Hz,damping_ratio,dimple_z,slider_z,slider_pitch,slider_roll,"
                          "participation_z,load_beam_z@a,load_beam_z@a\n1,0,1,1,1,1,1,1,1\n"),
                 "appears twice");

  SuspensionModelParams params = suspension_model_params(default_config());
  params.modal_file = path.string();
  params.load_beam_points = {{"lift", 0.0, 0.0}, {"tab", -0.4e-3, 0.0}};
  const SuspensionModalData ordered = suspension_modal_data(params);
  EXPECT_EQ(ordered.load_beam_points, (std::vector<std::string>{"lift", "tab"}));
  EXPECT_EQ(ordered.modes[0].load_beam_z, (std::vector<double>{8.0, -7.0}));
  params.load_beam_points = {{"tab", -0.4e-3, 0.0}};
  try {
    suspension_modal_data(params);
    ADD_FAILURE() << "a column of no limiter was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_MESSAGE(e.what(), "load_beam_z@lift names no limiter");
  }
  params.load_beam_points = {{"tab", 0.0, 0.0}, {"lift", 0.0, 0.0}, {"rear", 0.0, 0.0}};
  try {
    suspension_modal_data(params);
    ADD_FAILURE() << "a limiter without its column was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_MESSAGE(e.what(), "no column load_beam_z@rear");
  }
}

// The slider centre's response to the study's 200 G, 0.5 ms half-sine, mode by mode: z is the
// first bending mode's (the study's figure 9), roll comes from the torsion-type modes (a
// vertical shock rolls the suspension only through its asymmetry), pitch from bending modes.
TEST(SuspensionShockResponse, FirstBendingCarriesZAndTorsionModesCarryRoll) {
  const Config config = default_config();
  const Suspension suspension(suspension_params(config));
  const SuspensionModes modes = compute_suspension_modes(suspension, suspension_mode_options(config));
  const SuspensionModalData data = suspension_modal_data(suspension, modes);
  std::vector<ModalOscillator> oscillators;
  for (const SuspensionModeData& m : data.modes)
    oscillators.push_back({2.0 * M_PI * m.frequency_Hz, m.damping_ratio, m.participation_z, 0.0, 0.0});
  ModalResponseOptions o;
  o.output_step_s = 2e-6;
  o.duration_s = 10e-3;
  const ModalResponse r =
      modal_shock_response(oscillators, ShockPulse(ShockShape::kHalfSine, 200.0, 0.5e-3), o);
  // Peak contribution of each mode to z, pitch and roll.
  const auto n = static_cast<Eigen::Index>(data.modes.size());
  Eigen::MatrixXd peak(3, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double q = r.displacement.col(k).cwiseAbs().maxCoeff();
    const SuspensionModeData& m = data.modes[static_cast<std::size_t>(k)];
    peak.col(k) << std::abs(m.slider_z) * q, std::abs(m.slider_pitch) * q, std::abs(m.slider_roll) * q;
  }
  for (Eigen::Index k = 0; k < n; ++k)
    std::printf("mode %ld %8.1f Hz %-22s z %.3e m, pitch %.3e rad, roll %.3e rad\n",
                static_cast<long>(k + 1), data.modes[static_cast<std::size_t>(k)].frequency_Hz,
                modes.modes[static_cast<std::size_t>(k)].character.c_str(), peak(0, k), peak(1, k),
                peak(2, k));
  Eigen::Index z_mode, roll_mode, pitch_mode;
  peak.row(0).maxCoeff(&z_mode);
  peak.row(2).maxCoeff(&roll_mode);
  peak.row(1).maxCoeff(&pitch_mode);
  EXPECT_EQ(modes.modes[static_cast<std::size_t>(z_mode)].character, "first bending");
  // The first bending mode dominates z: every other mode's share is below a tenth of it.
  for (Eigen::Index k = 0; k < n; ++k)
    if (k != z_mode) {
      EXPECT_LT(peak(0, k), 0.1 * peak(0, z_mode)) << "mode " << k + 1;
    }
  const std::string roll_character = modes.modes[static_cast<std::size_t>(roll_mode)].character;
  EXPECT_NE(roll_character.find("torsion"), std::string::npos) << roll_character;
  const std::string pitch_character = modes.modes[static_cast<std::size_t>(pitch_mode)].character;
  EXPECT_NE(pitch_character.find("bending"), std::string::npos) << pitch_character;
}

}  // namespace
}  // namespace opshock
