// Gauss-Legendre quadrature (core/quadrature): the n-point rule on [0, 1] integrates every
// monomial u^d of degree d <= 2n - 1 exactly (1 / (d + 1), to rounding) and not u^(2n); its
// nodes ascend inside (0, 1), symmetric about 1/2, and its weights are positive, sum to 1 and
// are symmetric too.
#include "core/quadrature.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace opshock {
namespace {

double integrate_monomial(const QuadratureRule& rule, int degree) {
  double sum = 0.0;
  for (int k = 0; k < rule.size(); ++k)
    sum += rule.weights[static_cast<std::size_t>(k)] *
           std::pow(rule.nodes[static_cast<std::size_t>(k)], degree);
  return sum;
}

TEST(Quadrature, GaussLegendreIsExactOnPolynomialsUpToDegreeTwoNMinusOne) {
  // Rounding: each of the n terms carries a relative error of a few eps, the nodes' Newton
  // roots one of ~1e-16 that the monomial's degree multiplies.
  constexpr double kExactTolerance = 1e-13;
  for (int n : {1, 2, 3, 5, 8, 16, 48, 100}) {
    const QuadratureRule rule = gauss_legendre_unit(n);
    ASSERT_EQ(rule.size(), n);
    for (int d = 0; d <= 2 * n - 1; ++d)
      EXPECT_NEAR(integrate_monomial(rule, d), 1.0 / (d + 1.0), kExactTolerance)
          << n << " points, degree " << d;
    // Degree 2n is the first the rule misses, by the remainder of Gauss-Legendre,
    // 2^(2n+1) (n!)^4 / ((2n + 1) ((2n)!)^3) f^(2n) on [-1, 1]; for u^(2n) on [0, 1]
    // (f^(2n) = (2n)! / 2^(2n), half the interval) that is (n!)^4 / ((2n + 1) ((2n)!)^2), well
    // above the rounding for the small n checked.
    if (n <= 8) {
      double ratio = 1.0;  // (n!)^2 / (2n)! = prod_k k / (n + k)
      for (int k = 1; k <= n; ++k) ratio *= static_cast<double>(k) / (n + k);
      const double remainder = ratio * ratio / (2.0 * n + 1.0);
      EXPECT_NEAR(1.0 / (2.0 * n + 1.0) - integrate_monomial(rule, 2 * n), remainder,
                  1e-10 * remainder + kExactTolerance)
          << n << " points";
    }
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
      const std::size_t i = static_cast<std::size_t>(k), j = static_cast<std::size_t>(n - 1 - k);
      EXPECT_GT(rule.nodes[i], 0.0);
      EXPECT_LT(rule.nodes[i], 1.0);
      if (k > 0) {
        EXPECT_GT(rule.nodes[i], rule.nodes[i - 1]);
      }
      EXPECT_GT(rule.weights[i], 0.0);
      EXPECT_NEAR(rule.nodes[i] + rule.nodes[j], 1.0, 1e-15);
      EXPECT_NEAR(rule.weights[i], rule.weights[j], 1e-15);
      sum += rule.weights[i];
    }
    EXPECT_NEAR(sum, 1.0, 1e-14) << n << " points";
  }
}

TEST(Quadrature, AFewerThanOnePointRuleIsRejected) {
  EXPECT_THROW(gauss_legendre_unit(0), std::invalid_argument);
  EXPECT_THROW(gauss_legendre_unit(-3), std::invalid_argument);
}

}  // namespace
}  // namespace opshock
