// Flow through the roughness (models/roughness_flow): Patir & Cheng's flow factor fits at
// several H, the closed-form mean gap against a quadrature of the Gaussian integral, the limits
// of a large gap and the far-gap shortcut bit for bit, every derivative against finite
// differences, C1 at the joints, the floor and monotonicity down into the disk, and the
// parameter checks.

#include "models/roughness_flow.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace opshock {
namespace {

// The published fits, transcribed here independently of models/ (gamma = 1): the pressure flow
// factor of Patir & Cheng 1978, the shear flow factor of Patir & Cheng 1979.
double published_phi_x(double H) { return 1.0 - 0.90 * std::exp(-0.56 * H); }
double published_phi_s(double H) {
  return H <= 5.0 ? 1.899 * std::pow(H, 0.98) * std::exp(-0.92 * H + 0.05 * H * H)
                  : 1.126 * std::exp(-0.25 * H);
}

// The expected gap integral of max(H - u, 0) phi(u) du by composite Simpson on
// [min(H, 0) - 14, H] (the Gaussian tail beyond 14 is below 1e-43), independent of the closed
// form.
double quadrature_mean_gap(double H) {
  constexpr int kIntervals = 40000;  // even
  const double a = std::min(H, 0.0) - 14.0, step = (H - a) / kIntervals;
  auto f = [&](double u) { return (H - u) * std::exp(-0.5 * u * u) / std::sqrt(2.0 * M_PI); };
  double sum = f(a) + f(H);
  for (int i = 1; i < kIntervals; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + i * step);
  return sum * step / 3.0;
}

constexpr double kSigma = 1e-9;
constexpr double kOneMinusUlps = 1.0 - 32.0 * std::numeric_limits<double>::epsilon();
constexpr double kFloor = 0.4;

RoughnessFlowModel default_model() { return RoughnessFlowModel({kSigma, kFloor}); }

// Central-difference slope of f at x with step h.
template <class F>
double central(F f, double x, double h) {
  return (f(x + h) - f(x - h)) / (2.0 * h);
}

// A finite-difference check: |analytic - fd| <= kFdRel * |analytic| + kFdAbs * scale. With a
// step of 1e-5 (in units of sigma) the central difference's truncation (h^2/6 f''' ~ 2e-11
// relative) and round-off (eps f / h ~ 2e-11) are far below these.
constexpr double kFdRel = 1e-7;
constexpr double kFdAbs = 1e-9;
constexpr double kFdStepH = 1e-5;

std::vector<double> h_sweep() {
  std::vector<double> H;
  for (double v = -50.0; v <= 30.0; v += 0.173) H.push_back(v);
  // Near the joints (away from them by more than the FD step).
  for (double v : {0.5 - 1e-3, 0.5 + 1e-3, 4.75 + 1e-3, 4.9, 5.0, 5.1, 5.25 - 1e-3, 5.25 + 1e-3})
    H.push_back(v);
  return H;
}

TEST(RoughnessFlow, PressureFlowFactorReproducesPatirChengsFit) {
  for (double H : {0.5, 1.0, 2.0, 3.0, 6.0, 10.0}) {
    const ValueSlope v = patir_cheng_pressure_factor(H);
    EXPECT_NEAR(v.value, published_phi_x(H), 1e-15) << "H = " << H;
  }
  EXPECT_NEAR(patir_cheng_pressure_factor(10.0).value, 0.997, 5e-4);  // the brief's value
  EXPECT_NEAR(patir_cheng_pressure_factor(1.0).value, 0.4859, 1e-4);
  EXPECT_NEAR(patir_cheng_pressure_factor(3.0).value, 0.8323, 1e-4);
}

TEST(RoughnessFlow, ShearFlowFactorReproducesPatirChengsFitsOutsideTheBlend) {
  for (double H : {0.5, 1.0, 1.5, 2.0, 3.0, 4.5, 5.5, 6.0, 10.0, 20.0}) {
    const ValueSlope v = patir_cheng_shear_factor(H);
    EXPECT_NEAR(v.value, published_phi_s(H), 1e-14 * published_phi_s(H)) << "H = " << H;
  }
  // Inside 5 +/- 0.25 the blend stays between the fits, within their 2e-4 disagreement.
  for (double H = 4.75; H <= 5.25; H += 0.01) {
    const double lo = 1.899 * std::pow(H, 0.98) * std::exp(-0.92 * H + 0.05 * H * H);
    const double hi = 1.126 * std::exp(-0.25 * H);
    const double v = patir_cheng_shear_factor(H).value;
    EXPECT_LE(v, std::max(lo, hi) + 1e-15);
    EXPECT_GE(v, std::min(lo, hi) - 1e-15);
  }
  EXPECT_NEAR(patir_cheng_shear_factor(1.0).value, 0.7956, 1e-4);
  EXPECT_NEAR(patir_cheng_shear_factor(10.0).value, 0.09243, 1e-5);
}

TEST(RoughnessFlow, MeanGapMatchesAQuadratureOfTheGaussianIntegral) {
  for (double H : {-6.0, -3.0, -1.0, -0.3, 0.0, 0.5, 1.0, 2.0, 3.0, 10.0}) {
    const double q = quadrature_mean_gap(H);
    EXPECT_NEAR(gaussian_mean_gap(H).value, q, 1e-11 * std::max(q, 1e-3)) << "H = " << H;
  }
  // Closed values: h_T(0) = sigma / sqrt(2 pi), dh_T/dh (0) = 1/2.
  EXPECT_NEAR(gaussian_mean_gap(0.0).value, 1.0 / std::sqrt(2.0 * M_PI), 1e-16);
  EXPECT_NEAR(gaussian_mean_gap(0.0).slope, 0.5, 1e-16);
}

TEST(RoughnessFlow, ContactFactorIsWuAndZhengsFit) {
  // Wu & Zheng (1989) fitted phi_c = dh_T/dh = exp(-0.6912 + 0.782 H - 0.304 H^2 + 0.0401 H^3)
  // on 0 <= H < 3: the normal cdf the closed form gives, to their fit's accuracy (3.4e-3 at
  // H = 2.5).
  for (double H = 0.0; H < 3.0; H += 0.25) {
    const double fit = std::exp(-0.6912 + 0.782 * H - 0.304 * H * H + 0.0401 * H * H * H);
    EXPECT_NEAR(gaussian_mean_gap(H).slope, fit, 4e-3) << "H = " << H;
  }
}

TEST(RoughnessFlow, LargeGapsGiveTheSmoothSurfaceFlow) {
  EXPECT_NEAR(patir_cheng_pressure_factor(60.0).value, 1.0, 1e-14);
  EXPECT_LT(patir_cheng_shear_factor(60.0).value, 1e-6);
  EXPECT_NEAR(gaussian_mean_gap(40.0).value, 40.0, 1e-14);
  const RoughnessFlowModel m = default_model();
  for (double h : {80e-9, 1e-6, 2.3e-6}) {
    const RoughnessFlow f = m.at(h);
    EXPECT_NEAR(f.mean_gap_m, h, 1e-14 * h);
    EXPECT_NEAR(f.couette_gap_m, h, 1e-8 * h);
    EXPECT_NEAR(f.conductance_m3, h * h * h, 1e-13 * h * h * h);
    EXPECT_NEAR(f.dmean_gap, 1.0, 1e-14);
  }
  // The default slider's 10 nm: phi_x = 0.9967, the shear flow adds 0.092 nm to the Couette gap.
  const RoughnessFlow f = m.at(10e-9);
  EXPECT_NEAR(f.conductance_m3 / 1e-24, 0.99667, 1e-5);
  EXPECT_NEAR(f.couette_gap_m - 10e-9, 0.0924e-9, 1e-13);
}

// at() skips the fits from kFarGapPerSigma on; the doubles it returns there must be the fits'
// own, bit for bit, for floors and roughnesses across their range (the floor enters through
// exp(-h_T / h_min)), at the threshold and over 4000 gaps log-spaced up to 1e6 times it.
TEST(RoughnessFlow, TheFarGapShortcutReturnsTheFitsBitForBit) {
  for (double floor_per_sigma : {0.1, 0.4, 1.0}) {
    for (double sigma : {0.3e-9, 1e-9, 5e-9}) {
      const RoughnessFlowModel m(RoughnessFlowParams{sigma, floor_per_sigma});
      std::vector<double> hs = {kFarGapPerSigma, 150.5, 163.0, 999.0, 2300.0, 1e5};
      for (int k = 0; k < 4000; ++k) hs.push_back(kFarGapPerSigma * std::pow(1e6, k / 4000.0));
      for (double H : hs) {
        const RoughnessFlow a = m.at(H * sigma), b = m.evaluate_fits(H * sigma);
        EXPECT_EQ(a.mean_gap_m, b.mean_gap_m) << H;
        EXPECT_EQ(a.dmean_gap, b.dmean_gap) << H;
        EXPECT_EQ(a.couette_gap_m, b.couette_gap_m) << H;
        EXPECT_EQ(a.dcouette_gap, b.dcouette_gap) << H;
        EXPECT_EQ(a.conductance_m3, b.conductance_m3) << H;
        EXPECT_EQ(a.dconductance_m2, b.dconductance_m2) << H;
      }
    }
  }
}

TEST(RoughnessFlow, DerivativesMatchFiniteDifferences) {
  const RoughnessFlowModel m = default_model();
  for (double H : h_sweep()) {
    const ValueSlope t = gaussian_mean_gap(H);
    EXPECT_NEAR(t.slope, central([](double x) { return gaussian_mean_gap(x).value; }, H, kFdStepH),
                kFdRel * std::abs(t.slope) + kFdAbs)
        << "mean gap, H = " << H;
    if (H > 0.1) {
      const ValueSlope px = patir_cheng_pressure_factor(H);
      EXPECT_NEAR(px.slope,
                  central([](double x) { return patir_cheng_pressure_factor(x).value; }, H, kFdStepH),
                  kFdRel * std::abs(px.slope) + kFdAbs)
          << "phi_x, H = " << H;
      const ValueSlope ps = patir_cheng_shear_factor(H);
      EXPECT_NEAR(ps.slope,
                  central([](double x) { return patir_cheng_shear_factor(x).value; }, H, kFdStepH),
                  kFdRel * std::abs(ps.slope) + kFdAbs)
          << "Phi_s, H = " << H;
    }
    const double h = H * kSigma, dh = kFdStepH * kSigma;
    const RoughnessFlow f = m.at(h);
    const double fd_mean = central([&](double x) { return m.at(x).mean_gap_m; }, h, dh);
    const double fd_couette = central([&](double x) { return m.at(x).couette_gap_m; }, h, dh);
    const double fd_cond = central([&](double x) { return m.at(x).conductance_m3; }, h, dh);
    const double cond_scale = std::max(f.conductance_m3 / std::max(std::abs(h), kSigma), 1e-30);
    EXPECT_NEAR(f.dmean_gap, fd_mean, kFdRel * std::abs(f.dmean_gap) + kFdAbs) << "H = " << H;
    EXPECT_NEAR(f.dcouette_gap, fd_couette, kFdRel * std::abs(f.dcouette_gap) + kFdAbs)
        << "H = " << H;
    EXPECT_NEAR(f.dconductance_m2, fd_cond, kFdRel * std::abs(f.dconductance_m2) + kFdAbs * cond_scale)
        << "H = " << H;
  }
}

TEST(RoughnessFlow, ContinuationJoinsTheFitsC1) {
  const RoughnessFlowModel m = default_model();
  constexpr double kDelta = 1e-12;  // in sigma: far below the curvature's scale
  const double hj = kPatirChengLowestH * kSigma;
  const RoughnessFlow lo = m.at(hj - kDelta * kSigma), hi = m.at(hj + kDelta * kSigma);
  EXPECT_NEAR(lo.conductance_m3, hi.conductance_m3, 1e-9 * hi.conductance_m3);
  EXPECT_NEAR(lo.dconductance_m2, hi.dconductance_m2, 1e-9 * hi.dconductance_m2);
  EXPECT_NEAR(lo.couette_gap_m, hi.couette_gap_m, 1e-9 * hi.couette_gap_m);
  EXPECT_NEAR(lo.dcouette_gap, hi.dcouette_gap, 1e-9 * hi.dcouette_gap);
  // The exponents the header states for the default floor.
  EXPECT_NEAR(m.conductance_exponent(), 9.7, 0.05);
  EXPECT_NEAR(m.shear_exponent(), 1.47, 0.01);
  // The shear blend at 5 is C1 at its window's edges.
  for (double He : {5.0 - kShearFactorBlendHalfWidth, 5.0 + kShearFactorBlendHalfWidth}) {
    const ValueSlope a = patir_cheng_shear_factor(He - kDelta);
    const ValueSlope b = patir_cheng_shear_factor(He + kDelta);
    EXPECT_NEAR(a.value, b.value, 1e-9 * b.value);
    EXPECT_NEAR(a.slope, b.slope, 1e-9 * std::abs(b.slope));
  }
}

TEST(RoughnessFlow, FloorHoldsAndEverythingIsMonotoneIntoTheDisk) {
  const RoughnessFlowModel m = default_model();
  const double h_min = kFloor * kSigma;
  RoughnessFlow prev = m.at(-50.0 * kSigma);
  EXPECT_NEAR(prev.mean_gap_m, h_min, 1e-15 * h_min);  // h_T underflows; the floor is left
  EXPECT_GT(prev.conductance_m3, 0.0);
  EXPECT_GT(prev.couette_gap_m, prev.mean_gap_m);
  // Deep in the disk: C = C_j (h_min / h_Tf,j)^k = 7.3e-5 sigma^3, an equivalent gap of
  // 0.042 sigma; the shear flow sigma Phi_s = 0.59 h_T.
  EXPECT_NEAR(std::cbrt(prev.conductance_m3) / kSigma, 0.0418, 0.0005);
  EXPECT_NEAR((prev.couette_gap_m - prev.mean_gap_m) / prev.mean_gap_m, 0.59, 0.01);
  for (double H : h_sweep()) {
    if (H <= -50.0) continue;
    const RoughnessFlow f = m.at(H * kSigma);
    EXPECT_GE(f.mean_gap_m, h_min * kOneMinusUlps);
    EXPECT_GE(f.dmean_gap, 0.0);
    EXPECT_GE(f.dconductance_m2, 0.0) << "H = " << H;  // 0 where Phi(H) underflows
    EXPECT_GE(f.dcouette_gap, 0.0) << "H = " << H;
    // The shear flow never carries more than the air in the gap (at most U h_T in all).
    EXPECT_LE(f.couette_gap_m - f.mean_gap_m, f.mean_gap_m) << "H = " << H;
  }
  // Sorted sweep: values never decrease (beyond a few ulps: far inside the disk h_T is round-off
  // near 0 and h_Tf = h_T + h_min exp(-h_T / h_min) rounds to h_min in its last bit; the
  // conductance, its 9.7th power, to ten times that).
  double last_mean = 0.0, last_cond = 0.0, last_couette = 0.0;
  for (double H = -50.0; H <= 30.0; H += 0.01) {
    const RoughnessFlow f = m.at(H * kSigma);
    EXPECT_GE(f.mean_gap_m, last_mean * kOneMinusUlps) << "H = " << H;
    EXPECT_GE(f.conductance_m3, last_cond * kOneMinusUlps) << "H = " << H;
    EXPECT_GE(f.couette_gap_m, last_couette * kOneMinusUlps) << "H = " << H;
    last_mean = f.mean_gap_m;
    last_cond = f.conductance_m3;
    last_couette = f.couette_gap_m;
  }
}

TEST(RoughnessFlow, BadParametersAreRejectedByName) {
  auto message = [](RoughnessFlowParams p) {
    try {
      RoughnessFlowModel m(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({0.0, 0.4}).find("roughness_std_m"), std::string::npos);
  EXPECT_NE(message({-1e-9, 0.4}).find("roughness_std_m"), std::string::npos);
  EXPECT_NE(message({1e-9, 0.0}).find("min_mean_gap_per_sigma"), std::string::npos);
  EXPECT_NE(message({1e-9, 1.5}).find("min_mean_gap_per_sigma"), std::string::npos);
  EXPECT_NE(message({1e-9, NAN}).find("min_mean_gap_per_sigma"), std::string::npos);
  EXPECT_EQ(message({1e-9, 1.0}), "");
}

}  // namespace
}  // namespace opshock
