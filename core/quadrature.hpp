#pragma once
// Gauss-Legendre quadrature: the n-point rule integrates polynomials of degree <= 2n - 1
// exactly. The nodes are the roots of the Legendre polynomial P_n, found by Newton's method
// from Tricomi's initial guesses cos(pi (i + 3/4) / (n + 1/2)) to rounding; the weights are
// 2 / ((1 - x^2) P_n'(x)^2) at the converged roots.

#include <vector>

namespace opshock {

// A rule on the unit interval [0, 1]: integral_0^1 f(u) du ~ sum_k weights[k] f(nodes[k]), the
// weights summing to 1; the nodes ascend.
struct QuadratureRule {
  std::vector<double> nodes;
  std::vector<double> weights;
  int size() const { return static_cast<int>(nodes.size()); }
};

// The n-point Gauss-Legendre rule mapped to [0, 1] (std::invalid_argument for n < 1).
QuadratureRule gauss_legendre_unit(int points);

}  // namespace opshock
