#pragma once
// Independent references for the air bearing: the infinitely wide plane (inclined) slider.
//  - Incompressible limit (closed form): for small bearing number Lambda, (P - 1) / Lambda
//    tends to p(X) solving (H^3 p')' = H' with p(0) = p(1) = 0, H = H1 - (H1 - H2) X:
//    p = [(1/H - 1/H1) - (H*/2)(1/H^2 - 1/H1^2)] / (H1 - H2),  H* = 2 H1 H2 / (H1 + H2).
//  - Compressible, any Lambda (shooting): integrating (Q P H^3 P')' = Lambda (P H)' once gives
//    Q P H^3 P' = Lambda (P H - C); the mass-flow constant C is found by bisection so that
//    both ends are at ambient pressure, with classical RK4 on a fine uniform grid.

#include "models/flow_factor.hpp"

#include <cmath>
#include <functional>
#include <vector>

namespace opshock::test_support {

struct PlaneSlider {
  double h_inlet;   // H1 at X = 0 (non-dimensional, h / h_ref)
  double h_outlet;  // H2 at X = 1
  double gap(double x) const { return h_inlet - (h_inlet - h_outlet) * x; }

  double incompressible_pressure(double x) const {
    const double h1 = h_inlet, h2 = h_outlet, h = gap(x);
    const double hs = 2.0 * h1 * h2 / (h1 + h2);
    return ((1.0 / h - 1.0 / h1) - 0.5 * hs * (1.0 / (h * h) - 1.0 / (h1 * h1))) / (h1 - h2);
  }
};

// P(X) of the compressible plane slider on `samples` + 1 equally spaced points.
// q(D) is the flow factor, D = d0 P H (d0 = sqrt(pi) h_ref / (2 lambda)). The integration runs
// backward from the trailing edge, the direction in which the fast mode of the stiff ODE at
// large Lambda decays, and C is bisected on P(0) = 1.
inline std::vector<double> compressible_plane_slider(const PlaneSlider& s, double lambda,
                                                     SlipModel slip, double d0, int samples) {
  auto rhs = [&](double x, double p, double c) {
    const double h = s.gap(x);
    const double q = poiseuille_flow_factor(slip, d0 * p * h).q;
    return lambda * (p * h - c) / (q * p * h * h * h);
  };
  // P(0) - 1 for a mass-flow constant c; optionally the whole profile (index k at X = k/n).
  auto shoot = [&](double c, std::vector<double>* out) {
    const double dx = -1.0 / samples;
    double p = 1.0;
    if (out) out->assign(static_cast<std::size_t>(samples) + 1, 1.0);
    for (int k = samples; k > 0; --k) {
      const double x = k / static_cast<double>(samples);
      const double k1 = rhs(x, p, c), k2 = rhs(x + dx / 2, p + dx / 2 * k1, c);
      const double k3 = rhs(x + dx / 2, p + dx / 2 * k2, c), k4 = rhs(x + dx, p + dx * k3, c);
      p += dx / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      if (!std::isfinite(p) || p > 1e6) return 1e300;
      if (p <= 1e-6) return -1e300;
      if (out) (*out)[static_cast<std::size_t>(k) - 1] = p;
    }
    return p - 1.0;
  };
  // C = P H at a pressure extremum, between the outlet and inlet gaps' values at P = 1 and
  // the largest pressure the bearing can build: bisection on the sign change.
  double lo = 1e-3 * s.h_outlet, hi = 1e3 * s.h_inlet;
  const double f_lo = shoot(lo, nullptr);
  for (int it = 0; it < 90; ++it) {  // 2^-90 of the bracket: below round-off
    const double mid = 0.5 * (lo + hi);
    const double f = shoot(mid, nullptr);
    ((f > 0.0) == (f_lo > 0.0) ? lo : hi) = mid;
  }
  std::vector<double> p;
  shoot(0.5 * (lo + hi), &p);
  return p;
}

}  // namespace opshock::test_support
