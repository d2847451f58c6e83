#pragma once
// Independent reference for the disk: the exact natural frequencies of a Kirchhoff annular
// plate clamped at r_i and free at r_o (no spin), from the Bessel-function solution
// (Leissa, Vibration of Plates, NASA SP-160, 1969, section 2.3; Vogel & Skinner, J. Appl.
// Mech. 32, 1965). With k^4 = rho h omega^2 / D the mode W(r) cos(n theta) is
//   W = A J_n(k r) + B Y_n(k r) + C I_n(k r) + D K_n(k r),
// and the boundary conditions, in rho = r / r_o and lambda = k r_o, are
//   clamp  (rho = beta = r_i / r_o):  W = 0,  W' = 0,
//   free   (rho = 1):  radial moment   W'' + nu (W' - n^2 W) = 0,
//                      Kirchhoff shear W''' + W'' - (1 + (2 - nu) n^2) W' + (3 - nu) n^2 W = 0
// (V_r = Q_r + (1/r) dM_rtheta/dtheta = -D [d(lap w)/dr + (1 - nu) / r^2 d^2/dtheta^2
// (dw/dr - w / r)]). Their 4 x 4 determinant vanishes at the eigenvalues lambda; it is
// bracketed on a fine grid and bisected to rounding. omega = (lambda / r_o)^2 sqrt(D / (rho h)).
//
// Derivatives of Z_n(x) in {J, Y} (s = +1) and {I, K} (s = -1) from the order-raising
// recurrences Z' = -J_{n+1}/Y_{n+1}/K_{n+1} or +I_{n+1}, plus (n/x) Z_n (no negative orders,
// which C++17's special functions do not take), then Bessel's equation
// Z'' = -Z'/x + (n^2/x^2 - s) Z and its derivative.

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace opshock::test_support {

enum class BesselKind { kJ, kY, kI, kK };

// {Z, Z', Z'', Z'''} of Z_n at x > 0.
inline std::array<double, 4> bessel_with_derivatives(BesselKind kind, int n, double x) {
  const double nu = n, nu1 = n + 1;
  double z = 0.0, z1 = 0.0, s = 1.0;
  switch (kind) {
    case BesselKind::kJ:
      z = std::cyl_bessel_j(nu, x);
      z1 = -std::cyl_bessel_j(nu1, x) + nu / x * z;
      break;
    case BesselKind::kY:
      z = std::cyl_neumann(nu, x);
      z1 = -std::cyl_neumann(nu1, x) + nu / x * z;
      break;
    case BesselKind::kI:
      z = std::cyl_bessel_i(nu, x);
      z1 = std::cyl_bessel_i(nu1, x) + nu / x * z;
      s = -1.0;
      break;
    case BesselKind::kK:
      z = std::cyl_bessel_k(nu, x);
      z1 = -std::cyl_bessel_k(nu1, x) + nu / x * z;
      s = -1.0;
      break;
  }
  const double n2 = nu * nu;
  const double z2 = -z1 / x + (n2 / (x * x) - s) * z;
  const double z3 = -z2 / x + z1 / (x * x) - 2.0 * n2 * z / (x * x * x) + (n2 / (x * x) - s) * z1;
  return {z, z1, z2, z3};
}

struct ClampedFreeAnnularPlate {
  double radius_ratio;  // beta = r_i / r_o, in (0, 1)
  double poisson_ratio;

  // The boundary-condition determinant at lambda = k r_o, each column scaled by its largest
  // magnitude (a positive factor: the sign, and so the roots, are unchanged).
  double determinant(int n, double lambda) const {
    const double beta = radius_ratio, nu = poisson_ratio, n2 = static_cast<double>(n) * n;
    Eigen::Matrix4d a;
    const BesselKind kinds[4] = {BesselKind::kJ, BesselKind::kY, BesselKind::kI, BesselKind::kK};
    for (int j = 0; j < 4; ++j) {
      const auto c = bessel_with_derivatives(kinds[j], n, lambda * beta);
      const auto o = bessel_with_derivatives(kinds[j], n, lambda);
      // d^k W / d rho^k = lambda^k Z^(k)(lambda rho).
      const double w = o[0], w1 = lambda * o[1], w2 = lambda * lambda * o[2],
                   w3 = lambda * lambda * lambda * o[3];
      a(0, j) = c[0];
      a(1, j) = lambda * c[1];
      a(2, j) = w2 + nu * (w1 - n2 * w);
      a(3, j) = w3 + w2 - (1.0 + (2.0 - nu) * n2) * w1 + (3.0 - nu) * n2 * w;
      a.col(j) /= a.col(j).cwiseAbs().maxCoeff();
    }
    return a.determinant();
  }

  // The lowest `count` eigenvalues lambda = k r_o of nodal-diameter count n, ascending.
  std::vector<double> eigenvalues(int n, int count) const {
    constexpr double kStart = 0.05, kStep = 1e-3, kEnd = 200.0;
    std::vector<double> roots;
    double lo = kStart, f_lo = determinant(n, lo);
    while (static_cast<int>(roots.size()) < count) {
      const double hi = lo + kStep;
      if (hi > kEnd) throw std::runtime_error("ClampedFreeAnnularPlate: roots not found");
      const double f_hi = determinant(n, hi);
      if ((f_lo < 0.0) != (f_hi < 0.0)) {
        double a = lo, b = hi, fa = f_lo;
        for (int i = 0; i < 200 && b - a > 4e-16 * b; ++i) {
          const double mid = 0.5 * (a + b), fm = determinant(n, mid);
          if ((fm < 0.0) == (fa < 0.0)) {
            a = mid;
            fa = fm;
          } else {
            b = mid;
          }
        }
        roots.push_back(0.5 * (a + b));
      }
      lo = hi;
      f_lo = f_hi;
    }
    return roots;
  }
};

// omega [rad/s] of eigenvalue lambda for outer radius r_o, rigidity D and areal density rho h.
inline double annular_plate_omega(double lambda, double outer_radius_m, double rigidity_Nm,
                                  double areal_density_kg_per_m2) {
  const double k = lambda / outer_radius_m;
  return k * k * std::sqrt(rigidity_Nm / areal_density_kg_per_m2);
}

}  // namespace opshock::test_support
