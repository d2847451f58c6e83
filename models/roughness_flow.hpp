#pragma once
// Flow through the roughness: the average-flow model of Patir & Cheng for a gap between a
// smooth, stationary slider and a rough, moving disk (DESIGN.md 2.5, "Flow near contact").
// Patir & Cheng, "An average flow model for determining effects of three-dimensional roughness
// on partial hydrodynamic lubrication", J. Lubr. Technol. 100:12-17 (1978), and "Application
// of average flow model to lubrication between rough sliding surfaces", 101:220-230 (1979).
//
// h is the nominal gap [m] from the slider to the mean plane of the disk's roughness (taken as
// the contact model's summit mean plane), sigma the combined roughness std [m] (Gaussian,
// isotropic: Peklenik's gamma = 1), H = h / sigma. The averaged Reynolds equation's flux per
// unit width (dimensional, disk velocity U, the slider's velocity 0) is
//   q = -(phi_x h^3 / (12 mu)) grad p + (U / 2) (h_T + sigma phi_s),
// with its storage h_T under the time derivative (Patir & Cheng 1979's average Reynolds
// equation with U_1 = U the rough moving surface, U_2 = 0: the shear flow (U_1 - U_2)/2 sigma phi_s adds to the Couette
// flow; a rough moving surface carries air in its valleys). The functions:
//
// - Mean gap (the expected film thickness of a Gaussian surface, Patir & Cheng 1978):
//     h_T = integral of max(h - delta, 0) f(delta) d delta = sigma [H Phi(H) + phi(H)],
//     dh_T/dh = Phi(H)   (Wu & Zheng's 1989 contact factor phi_c, J. Tribology 111:188-191;
//     their fit exp(-0.6912 + 0.782 H - 0.304 H^2 + 0.0401 H^3), 0 <= H < 3, is this Phi(H)
//     to 3.4e-3),
//   phi, Phi the standard normal pdf and cdf.
// - Floor at the roughness scale: h_T is positive for every h but underflows far inside the
//   disk, so the flow sees
//     h_Tf = h_T + h_min exp(-h_T / h_min) >= h_min,  h_min = min_mean_gap_per_sigma * sigma,
//   monotone (dh_Tf/dh_T = 1 - exp(-h_T / h_min)), C-infinity, equal to h_T within
//   h_min exp(-h_T / h_min) (6e-12 nm at 10 nm flying, h_min = 0.4 nm).
// - Pressure flow factor (Patir & Cheng 1978, their fit's coefficients for gamma = 1, fit to
//   their flow simulations for H > 0.5):  phi_x = phi_y = 1 - 0.90 exp(-0.56 H)  (phi_x(10) = 0.9967).
//   The flow's conductance is C = phi_x h^3 for H >= H_j = 0.5.
// - Shear flow factor (Patir & Cheng 1979, their fit's coefficients for gamma = 1):
//     Phi_s = 1.899 H^0.98 exp(-0.92 H + 0.05 H^2)  for H <= 5,
//     Phi_s = 1.126 exp(-0.25 H)                    for H > 5,
//   joined C1 by a cubic smoothstep blend of the two fits over 5 +/- 0.25 (the fits differ by
//   2e-4 at 5, their slopes by 0.0085).
// - Below H_j (outside the fits' range; where the contact area exceeds 30 % and the flow
//   paths close: for isotropic roughness they stop percolating at H = 0): opshock's own
//   continuation, not a published fit. Both C and sigma Phi_s are continued as powers of the
//   floored mean gap, C1 at H_j,
//     C = C_j (h_Tf / h_Tf,j)^k,  sigma Phi_s = sigma Phi_s,j (h_Tf / h_Tf,j)^m,
//   with k, m from the log-slopes at H_j (k = 9.7, m = 1.47 at the default floor 0.4 sigma):
//   C falls to 7.3e-5 sigma^3 in a penetrated region (an equivalent gap of 0.042 sigma), and
//   the shear flow stays below the mean gap (sigma Phi_s / h_Tf = 0.80 at H_j, 0.59 at the
//   floor): air sealed in the disk's valleys is carried by the disk, at most U h_T in all.
//
// Returned per gap: the stored gap h_Tf (also the gap of the Knudsen number), the Couette gap
// h_Tf + sigma Phi_s, and the conductance C [m^3], each with its derivative with respect to h.
// For H -> infinity: h_Tf -> h, phi_x -> 1, Phi_s -> 0.

namespace opshock {

// The flow's roughness: Gaussian isotropic, of std roughness_std_m (> 0) on the moving disk;
// the mean-gap floor is min_mean_gap_per_sigma * roughness_std_m (in (0, 1]).
struct RoughnessFlowParams {
  double roughness_std_m = 0.0;
  double min_mean_gap_per_sigma = 0.0;
  void validate() const;  // std::invalid_argument naming the field and value
};

// Value and derivative with respect to H of a function of H = h / sigma.
struct ValueSlope {
  double value;
  double slope;
};

// sigma-normalized building blocks (tests compare them with the published values):
ValueSlope gaussian_mean_gap(double H);            // h_T / sigma = H Phi(H) + phi(H), Phi(H)
ValueSlope patir_cheng_pressure_factor(double H);  // phi_x, the fit as published (any H)
ValueSlope patir_cheng_shear_factor(double H);     // Phi_s, the blended fits (H > 0)

// Joint of the published fits and the continuation.
inline constexpr double kPatirChengLowestH = 0.5;
// The window of the Phi_s blend: 5 +/- this.
inline constexpr double kShearFactorBlendHalfWidth = 0.25;
// From this H on (finite) the fits give phi_x = 1, H + Phi_s = H and h_Tf = H to the last bit:
// at() returns those values without evaluating them (the recesses of a flying slider, hundreds
// of sigmas).
inline constexpr double kFarGapPerSigma = 150.0;

struct RoughnessFlow {
  double mean_gap_m;        // h_Tf: storage P h, and the gap of the Knudsen number
  double dmean_gap;         // d h_Tf / dh
  double couette_gap_m;     // h_Tf + sigma Phi_s
  double dcouette_gap;
  double conductance_m3;    // C: phi_x h^3, its continuation below H_j
  double dconductance_m2;   // dC / dh
};

class RoughnessFlowModel {
 public:
  explicit RoughnessFlowModel(const RoughnessFlowParams& params);
  RoughnessFlow at(double gap_m) const;
  // The published fits and the continuation evaluated at every gap; at() returns the same
  // doubles (its shortcut from kFarGapPerSigma on is exact in double precision).
  RoughnessFlow evaluate_fits(double gap_m) const;
  const RoughnessFlowParams& params() const { return params_; }
  // The exponents k (conductance) and m (shear flow) of the continuation below H_j.
  double conductance_exponent() const { return k_; }
  double shear_exponent() const { return m_; }

 private:
  ValueSlope floored_mean_gap(double H) const;  // h_Tf / sigma and d/dH
  RoughnessFlowParams params_;
  double t_j_, c_j_, s_j_, k_, m_;  // at H_j: h_Tf / sigma, C / sigma^3, Phi_s; exponents
};

}  // namespace opshock
