#pragma once
// The Bernoulli function B(z) = z / (e^z - 1) of exponentially fitted (Scharfetter-Gummel,
// Il'in-Allen-Southwell) convection-diffusion fluxes, and its derivative, without overflow or
// cancellation: B(0) = 1, B(z) -> -z for z -> -inf, B(z) -> z e^-z for z -> +inf.

#include <cmath>

namespace opshock {

struct BernoulliValue {
  double b;
  double db_dz;
};

inline BernoulliValue bernoulli(double z) {
  if (std::abs(z) < 1e-3) {
    // Taylor series to O(z^4): B = 1 - z/2 + z^2/12 - z^4/720.
    const double z2 = z * z;
    return {1.0 - 0.5 * z + z2 / 12.0 - z2 * z2 / 720.0, -0.5 + z / 6.0 - z2 * z / 180.0};
  }
  // B'(z) = (e^z - 1 - z e^z) / (e^z - 1)^2, written with expm1 on the side where the
  // exponential does not overflow (for z > 0 multiplied through by e^-2z).
  // One transcendental call: below ln 2 the complement e^-z = 1 - (1 - e^-z) >= 1/2 of expm1 is
  // exact to rounding, above it 1 - e^-z >= 1/2 of exp is.
  if (z > 0.0) {
    double e, em1;  // e^-z, 1 - e^-z
    if (z < M_LN2) {
      em1 = -std::expm1(-z);
      e = 1.0 - em1;
    } else {
      e = std::exp(-z);
      em1 = 1.0 - e;
    }
    return {z * e / em1, e * (em1 - z) / (em1 * em1)};
  }
  const double em1 = std::expm1(z);  // e^z - 1 < 0
  return {z / em1, (em1 - z * std::exp(z)) / (em1 * em1)};
}

// B(z) and B(-z) with their derivatives B'(z), B'(-z) from one exponential: B(-a) = B(a) + a and
// B'(-a) = -(B'(a) + 1), evaluated at a = |z| >= 0, where both are sums of positive terms (no
// cancellation). An exponentially fitted flux needs both.
struct BernoulliPair {
  BernoulliValue plus;   // at z
  BernoulliValue minus;  // at -z
};

inline BernoulliPair bernoulli_pair(double z) {
  const double a = std::abs(z);
  const BernoulliValue at_a = bernoulli(a);
  const BernoulliValue at_minus_a{at_a.b + a, -(at_a.db_dz + 1.0)};
  if (z >= 0.0) return {at_a, at_minus_a};
  return {at_minus_a, at_a};
}

}  // namespace opshock
