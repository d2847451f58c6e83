#pragma once
// The disk as an annular Kirchhoff plate (DESIGN.md 2.4): clamped to a rigid hub at r_i
// (w = dw/dr = 0), free at r_o, spinning at Omega. Transverse displacement
// w(r, theta) = W(r) cos(n theta) (or sin), n = 0, 1, 2, ... nodal diameters; W(r) by finite
// elements in r with Hermite cubic shape functions, DOFs (W, dW/dr) at each node. The clamped
// node's two DOFs are removed, so every vector and matrix here is over the free DOFs
// (node 1 w, node 1 dw/dr, node 2 w, ..., node E dw/dr; dofs() = 2 E).
//
// Matrices per nodal-diameter count n, with the theta integral done analytically:
// c_n = integral of cos^2(n theta) dtheta = pi for n > 0, 2 pi for n = 0 (theta_factor(n)); the
// same c_n multiplies every matrix of that n (the sin^2 integrals of the twist and hoop terms
// are pi = c_n for n > 0 and multiply n^2 = 0 for n = 0). So a mass-normalized shape phi
// (phi' M phi = 1) gives a physical mode W(r) cos(n theta) of unit modal mass, in kg.
//   stiffness:  K = c_n D integral of B' Dm B r dr,  D = E h^3 / (12 (1 - nu^2)),
//               B W = [W'', W'/r - n^2 W/r^2, 2 n (W'/r - W/r^2)],
//               Dm = [[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu)/2]]
//               (the polar-coordinate bending energy: curvatures kappa_r, kappa_theta and
//               twist kappa_rtheta = d/dr(w_theta / r)).
//   mass:       M = c_n rho h integral of N N' r dr (consistent).
//   geometric:  K_g = c_n h integral of (s_r N_r' N_r'^T + s_theta n^2 / r^2 N N') r dr per unit
//               Omega^2, from the membrane energy (1/2) integral of h (sigma_r w_r^2 +
//               sigma_theta (w_theta / r)^2) dA with sigma = Omega^2 s (membrane_stress_per_omega2).
// The spinning plate in its rotating frame has stiffness K + Omega^2 K_g (no gyroscopic term:
// the Kirchhoff plate's transverse motion is decoupled from its in-plane motion).
//
// Quadrature: kQuadraturePoints-point Gauss-Legendre per element (exact to degree 15). The
// mass (N N' r, degree 7), the W''^2 r bending term and the prestress's polynomial part are
// integrated exactly; the 1/r terms (W'^2 / r, n^2 W W'' / r, n^4 W^2 / r^3, the twist) and the
// prestress's b / r^2 part are smooth rational functions on r >= r_i > 0, integrated to about
// (h_e / 2 r)^16 relative: far below the discretization error for any mesh with h_e < r_i.

#include "core/quadrature.hpp"

#include <Eigen/Core>

#include <vector>

namespace opshock {

// SI units. Value-initialized it is invalid; the default case's values come from the
// configuration (annular_plate_params(default_config()) in solvers/analysis/case_setup.hpp).
struct AnnularPlateParams {
  double clamp_radius_m = 0.0;
  double outer_radius_m = 0.0;
  double thickness_m = 0.0;
  double youngs_modulus_Pa = 0.0;
  double poisson_ratio = 0.0;
  double density_kg_per_m3 = 0.0;
  int elements = 0;  // uniform radial Hermite elements from the clamp to the outer radius
};

// Throws std::invalid_argument naming the field and its value: radii, thickness, modulus and
// density finite and > 0, outer > clamp radius, -1 < nu < 0.5, elements >= 1.
void validate(const AnnularPlateParams& p);

// The plane-stress in-plane stress of the spinning annulus per unit Omega^2 [Pa s^2 = kg/m].
struct MembraneStress {
  double radial_Pa_s2 = 0.0;
  double hoop_Pa_s2 = 0.0;
};

class AnnularPlate {
 public:
  static constexpr int kQuadraturePoints = 8;

  explicit AnnularPlate(const AnnularPlateParams& params);  // validates

  const AnnularPlateParams& params() const { return params_; }
  int elements() const { return params_.elements; }
  int dofs() const { return 2 * params_.elements; }  // free DOFs
  // elements() + 1 radii from clamp_radius_m (node 0, clamped) to outer_radius_m.
  const std::vector<double>& node_radii() const { return node_radii_; }

  double flexural_rigidity_Nm() const;  // D = E h^3 / (12 (1 - nu^2))
  double annulus_mass_kg() const;       // rho h pi (r_o^2 - r_i^2): the part outside the clamp
  // c_n: pi for n > 0, 2 pi for n = 0.
  static double theta_factor(int n);

  // dofs() x dofs(), symmetric; n >= 0 (throws std::invalid_argument otherwise).
  Eigen::MatrixXd stiffness(int n) const;            // N/m (per unit modal amplitude)
  Eigen::MatrixXd geometric_stiffness(int n) const;  // per unit Omega^2, kg
  Eigen::MatrixXd mass(int n) const;                 // kg

  // Closed form of the spinning annulus (plane stress, u_r(r_i) = 0, sigma_r(r_o) = 0):
  //   u_r = A r + B / r - (1 - nu^2) rho Omega^2 r^3 / (8 E),
  //   sigma_r     = a - b / r^2 - (3 + nu)  rho Omega^2 r^2 / 8,
  //   sigma_theta = a + b / r^2 - (1 + 3 nu) rho Omega^2 r^2 / 8,
  //   a = E A / (1 - nu), b = E B / (1 + nu), with q = rho Omega^2 / 8:
  //   b = q (1 - nu) [(1 + nu) r_i^2 - (3 + nu) r_o^2] r_i^2 r_o^2 / [(1 - nu) r_i^2 + (1 + nu) r_o^2],
  //   a = (3 + nu) q r_o^2 + b / r_o^2.
  // Tension everywhere (b < 0), largest at the clamp. Returned per unit Omega^2, r in
  // [r_i, r_o].
  MembraneStress membrane_stress_per_omega2(double r) const;
  // u_r / Omega^2 [m s^2] of the same solution (zero at the clamp).
  double radial_displacement_per_omega2(double r) const;

  // The base excitation of the axisymmetric (n = 0) modes. With r the rigid-body influence
  // vector (W = 1, dW/dr = 0 at every node, the clamped node included) and M_full the n = 0
  // mass over all DOFs, a hub acceleration u_b'' (m/s^2, +z) gives, in coordinates relative
  // to the hub, M w'' + C w' + (K + Omega^2 K_g) w = f u_b'' with
  //   f = -(M_full r) restricted to the free DOFs   (what this returns, kg).
  // DESIGN.md 1's shock a(t) is the acceleration every mass feels in the base frame
  // (+m a(t) z-hat), i.e. u_b'' = -a(t): the load is -f a(t) = (M_full r)_free a(t), and the
  // participation factor of a mass-normalized mode phi is Gamma = phi' (M_full r)_free = -phi' f.
  // (K + Omega^2 K_g) r = 0, so the rigid motion adds no elastic load.
  Eigen::VectorXd base_excitation_load() const;

  // The shape W and its slope dW/dr [per unit dof scale] at radius r in [r_i, r_o] of a
  // free-DOF vector (e.g. a mode shape); throws std::invalid_argument for a wrong size or r
  // outside the plate.
  double value_at(const Eigen::VectorXd& dofs, double r) const;
  double slope_at(const Eigen::VectorXd& dofs, double r) const;

 private:
  enum class Matrix { kStiffness, kGeometric, kMass };
  Eigen::MatrixXd assemble_full(Matrix which, int n) const;  // all 2 (E + 1) DOFs
  int element_of(double r) const;

  AnnularPlateParams params_;
  std::vector<double> node_radii_;
  QuadratureRule gauss_;  // kQuadraturePoints Gauss-Legendre points on [0, 1]
};

}  // namespace opshock
