#include "core/quadrature.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace opshock {

namespace {

// P_n(x) by the three-term recurrence (k P_k = (2k - 1) x P_{k-1} - (k - 1) P_{k-2}) and its
// derivative P_n'(x) = n (x P_n - P_{n-1}) / (x^2 - 1), |x| < 1.
struct Legendre {
  double value, slope;
};
Legendre legendre(int n, double x) {
  double p0 = 1.0, p1 = x;
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return {p1, n * (x * p1 - p0) / (x * x - 1.0)};
}

}  // namespace

QuadratureRule gauss_legendre_unit(int n) {
  if (n < 1)
    throw std::invalid_argument("gauss_legendre_unit: points = " + std::to_string(n) +
                                " must be >= 1");
  // Newton stops when its step is below this (the roots lie in (-1, 1): rounding is ~1e-16).
  constexpr double kRootTolerance = 1e-16;
  constexpr int kMaxNewtonIterations = 100;
  QuadratureRule rule;
  rule.nodes.assign(static_cast<std::size_t>(n), 0.0);
  rule.weights.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    for (int it = 0; it < kMaxNewtonIterations; ++it) {
      const Legendre p = legendre(n, x);
      const double dx = p.value / p.slope;
      x -= dx;
      if (std::abs(dx) < kRootTolerance) break;
    }
    const double slope = legendre(n, x).slope;  // at the converged root
    const std::size_t k = static_cast<std::size_t>(i);
    rule.nodes[k] = 0.5 * (1.0 - x);
    rule.weights[k] = 1.0 / ((1.0 - x * x) * slope * slope);  // 2 / ((1 - x^2) P'^2), halved
  }
  return rule;
}

}  // namespace opshock
