#include "models/roughness_flow.hpp"

#include "core/option_check.hpp"

#include <cmath>
#include <limits>

namespace opshock {
namespace {

constexpr double kInvSqrt2 = 0.70710678118654752440;
constexpr double kInvSqrt2Pi = 0.39894228040143267794;

// Patir & Cheng 1978, table 1, gamma = 1: phi_x = 1 - C exp(-r H).
constexpr double kPressureC = 0.90;
constexpr double kPressureR = 0.56;
// Patir & Cheng 1979, table 2, gamma = 1.
constexpr double kShearA1 = 1.899, kShearAlpha1 = 0.98, kShearAlpha2 = 0.92, kShearAlpha3 = 0.05;
constexpr double kShearA2 = 1.126, kShearDecay = 0.25;
constexpr double kShearJointH = 5.0;

// exp(x), 0 below x = -700 (where it would underflow: libm's underflow path costs ~100 times a
// normal exp, and the gaps of a slider lifted off by micrometres are thousands of sigmas).
double exp_or_zero(double x) { return x < -700.0 ? 0.0 : std::exp(x); }
// erfc(x), 0 beyond x = 27 (below 1e-318).
double erfc_or_zero(double x) { return x > 27.0 ? 0.0 : std::erfc(x); }

ValueSlope shear_low(double H) {
  const double v =
      kShearA1 * std::pow(H, kShearAlpha1) * exp_or_zero(-kShearAlpha2 * H + kShearAlpha3 * H * H);
  return {v, v * (kShearAlpha1 / H - kShearAlpha2 + 2.0 * kShearAlpha3 * H)};
}

ValueSlope shear_high(double H) {
  const double v = kShearA2 * exp_or_zero(-kShearDecay * H);
  return {v, -kShearDecay * v};
}

}  // namespace

void RoughnessFlowParams::validate() const {
  require_option(roughness_std_m > 0.0 && std::isfinite(roughness_std_m), "RoughnessFlowParams",
                 "roughness_std_m", roughness_std_m, "> 0 and finite");
  require_option(min_mean_gap_per_sigma > 0.0 && min_mean_gap_per_sigma <= 1.0,
                 "RoughnessFlowParams", "min_mean_gap_per_sigma", min_mean_gap_per_sigma,
                 "in (0, 1]");
}

ValueSlope gaussian_mean_gap(double H) {
  // Phi(H) = erfc(-H / sqrt 2) / 2; for H > 0 the form H - H Phi(-H) + phi(H) keeps H's
  // digits, for H < 0 the terms cancel (h_T ~ phi(H) / H^2), harmless under the floor.
  const double cdf = 0.5 * erfc_or_zero(-H * kInvSqrt2);
  const double pdf = kInvSqrt2Pi * exp_or_zero(-0.5 * H * H);
  const double v = H > 0.0 ? H - H * 0.5 * erfc_or_zero(H * kInvSqrt2) + pdf : H * cdf + pdf;
  return {v > 0.0 ? v : 0.0, cdf};
}

ValueSlope patir_cheng_pressure_factor(double H) {
  const double e = kPressureC * exp_or_zero(-kPressureR * H);
  return {1.0 - e, kPressureR * e};
}

ValueSlope patir_cheng_shear_factor(double H) {
  constexpr double w = kShearFactorBlendHalfWidth;
  if (H < kShearJointH - w) return shear_low(H);
  if (H > kShearJointH + w) return shear_high(H);
  const ValueSlope lo = shear_low(H), hi = shear_high(H);
  const double s = (H - kShearJointH + w) / (2.0 * w);
  const double b = s * s * (3.0 - 2.0 * s), db = 6.0 * s * (1.0 - s) / (2.0 * w);
  return {lo.value + b * (hi.value - lo.value),
          (1.0 - b) * lo.slope + b * hi.slope + db * (hi.value - lo.value)};
}

RoughnessFlowModel::RoughnessFlowModel(const RoughnessFlowParams& params) : params_(params) {
  params_.validate();
  constexpr double Hj = kPatirChengLowestH;
  const ValueSlope t = floored_mean_gap(Hj);
  const ValueSlope px = patir_cheng_pressure_factor(Hj);
  const ValueSlope ps = patir_cheng_shear_factor(Hj);
  t_j_ = t.value;
  c_j_ = px.value * Hj * Hj * Hj;
  s_j_ = ps.value;
  // C1 at H_j: d ln C / dH = k t' / t and d ln Phi_s / dH = m t' / t there.
  const double dlnc = px.slope / px.value + 3.0 / Hj;
  k_ = dlnc * t.value / t.slope;
  m_ = ps.slope / ps.value * t.value / t.slope;
}

ValueSlope RoughnessFlowModel::floored_mean_gap(double H) const {
  const ValueSlope t = gaussian_mean_gap(H);
  const double f = params_.min_mean_gap_per_sigma;
  const double e = exp_or_zero(-t.value / f);
  return {t.value + f * e, t.slope * (1.0 - e)};
}

RoughnessFlow RoughnessFlowModel::at(double gap_m) const {
  const double sigma = params_.roughness_std_m;
  const double H = gap_m / sigma;
  if (H >= kFarGapPerSigma && H < std::numeric_limits<double>::infinity()) {
    // The fits' values in double, each operation as evaluate_fits() orders it: h_Tf = H (the
    // erfc and pdf terms are 0, the floor's f exp(-H / f) is below half an ulp of H), phi_x = 1,
    // H + Phi_s = H (1.126 exp(-37.5) = 5.8e-17 at H = 150), d(H + Phi_s)/dH = 1 - 0.25 Phi_s =
    // 1 (which needs H > 144.6: the closest of these margins), dC/dH = 3 H^2 (phi_x's slope
    // times H^3 is 8e-36 of it). Without contraction into fused multiply-adds (the x86-64
    // baseline has none; a build with them may differ in the last bit of dC/dH).
    RoughnessFlow f;
    f.mean_gap_m = f.couette_gap_m = sigma * H;
    f.dmean_gap = f.dcouette_gap = 1.0;
    f.conductance_m3 = sigma * sigma * sigma * (H * H * H);
    f.dconductance_m2 = sigma * sigma * (3.0 * H * H);
    return f;
  }
  return evaluate_fits(gap_m);
}

RoughnessFlow RoughnessFlowModel::evaluate_fits(double gap_m) const {
  const double sigma = params_.roughness_std_m;
  const double H = gap_m / sigma;
  const ValueSlope t = floored_mean_gap(H);
  double c, dc, s, ds;  // C / sigma^3, Phi_s and their H-derivatives
  if (H >= kPatirChengLowestH) {
    const ValueSlope px = patir_cheng_pressure_factor(H);
    const ValueSlope ps = patir_cheng_shear_factor(H);
    c = px.value * H * H * H;
    dc = px.slope * H * H * H + 3.0 * px.value * H * H;
    s = ps.value;
    ds = ps.slope;
  } else {
    const double r = t.value / t_j_;  // in (0, 1]: h_Tf increases with H
    c = c_j_ * std::pow(r, k_);
    dc = k_ * c / t.value * t.slope;
    s = s_j_ * std::pow(r, m_);
    ds = m_ * s / t.value * t.slope;
  }
  RoughnessFlow f;
  f.mean_gap_m = sigma * t.value;
  f.dmean_gap = t.slope;
  f.couette_gap_m = sigma * (t.value + s);
  f.dcouette_gap = t.slope + ds;
  f.conductance_m3 = sigma * sigma * sigma * c;
  f.dconductance_m2 = sigma * sigma * dc;
  return f;
}

}  // namespace opshock
