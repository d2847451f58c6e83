#pragma once
// Head-disk contact (DESIGN.md 2.5): Greenwood-Williamson asperity contact below the glide
// height and an impact penalty with Hunt-Crossley damping where the gap is negative, as
// pressures on the Reynolds model's cells and their loads on the slider.
//
// Asperity pressure at a local gap h (separation of the slider surface from the disk's
// summit mean plane) [Pa]:
//   p_a(h) = (4/3) eta E' sqrt(R) * integral_{h}^{h_g} (s - h)^{3/2} phi(s) ds,  h < h_g; 0 above,
// with summit heights s normal N(0, sigma_s) truncated at the glide height h_g and
// RENORMALIZED: phi(s) = exp(-s^2 / (2 sigma_s^2)) / (sigma_s sqrt(2 pi) Phi(h_g / sigma_s)) for
// s <= h_g, 0 above (Phi the standard normal distribution function), so that eta is the
// density of the summits present, all of them below h_g. The integral is taken over
// s in [max(h, -8 sigma_s), min(h_g, 8 sigma_s)] (the normal density beyond 8 sigma_s is
// below 1.3e-14 of its peak), with s - h = u^2 and Gauss-Legendre in u: the integrand
// 2 u^4 phi(h + u^2) is smooth, so p_a is smooth in h, and p_a and dp_a/dh vanish at the upper
// limit (C1 at h = h_g).
//
// Impact pressure [Pa]: p_i = k delta(h) g(1 + alpha delta_rate), delta_rate = -dh/dt, with
//  - delta the smooth penetration, C1, zero for h >= w (w = impact_smoothing_m):
//      delta = -h (h <= -w),  (w - h)^2 / (4 w) (|h| < w),  0 (h >= w);
//  - the Hunt-Crossley factor alpha = c(e) / v_impact, v_impact the approach speed recorded
//    when the cell's current impact began (at least min_impact_speed_m_per_s);
//  - g(q) a smooth clip of the damping factor at >= 0 so the damping never pulls (no tension):
//      g = q (q >= b),  (q + b)^2 / (4 b) (|q| < b),  0 (q <= -b),  b = damping_clip_width.
// c(e) is calibrated at construction on a single mass m on a patch of area A, entering at
// speed v: m x'' = -k A delta(x) g(1 + (c / v) x'), x the penetration depth. With V = x' / v,
// dV/dx = x'' / (v^2 V) = -(k A / (m v^2)) delta(x) g(1 + c V) / V separates; integrating from
// entry (V = 1) to exit (V = -e) at the same depth, where int delta dx in and out cancels:
//   F(c, e) = integral_{-e}^{1} V / g(1 + c V) dV = 0,
// free of v, m, k, A and even of the shape of delta(h): a mass hitting at any speed rebounds
// with exactly e, the smoothing of delta included. F is closed-form piecewise (g = q, and the
// quadratic blend), decreasing in c from (1 - e^2) / 2 at c = 0, so c(e) is its root in
// (0, (1 + b) / e) (c = 0 for e = 1). Where the clip never acts (1 - c e >= b at exit) this is
// the exact calibration of the unclipped linear Hunt-Crossley law; weak damping gives
// e = 1 - 2c/3 + 4c^2/9 + O(c^3).
//
// Cells, gap and signs as the Reynolds model (reynolds.hpp): h = h_geom + z - pitch (x - x_c)
// + roll (y - y_c) at the cell centres (area-averaged recess), midpoint rule over the cells;
// loads on the slider: force along +z (away from the disk), pitch moment raising the leading
// edge, roll moment raising y = W, about the slider centre. The contact gap floors nothing.

#include "models/reynolds.hpp"

#include <Eigen/Core>

#include <vector>

namespace opshock {

// The first seven fields are configuration keys (case_setup's contact_params gives their
// values; value-initialized they are zero and invalid); the rest are the model's own.
struct ContactParams {
  double summit_height_std_m = 0.0;              // sigma_s
  double summit_density_per_m2 = 0.0;            // eta
  double summit_radius_m = 0.0;                  // R
  double composite_modulus_Pa = 0.0;             // E'
  double glide_height_m = 0.0;                   // h_g: no summit above it
  double coefficient_of_restitution = 0.0;       // e in (0, 1]
  double impact_stiffness_Pa_per_m = 0.0;        // k: impact pressure per metre of penetration
  double impact_smoothing_m = 0.1e-9;            // w: half-width of the smooth onset at gap 0
  double damping_clip_width = 0.05;              // b: half-width of the clip of 1 + alpha rate
  double min_impact_speed_m_per_s = 1e-3;        // floor of the recorded impact speeds
  // Gauss-Legendre points of the asperity integral (in u, s - h = u^2).
  int quadrature_points = 48;
  // std::invalid_argument naming the bad field and its value.
  void validate() const;
};

// Hunt-Crossley calibration (above): the rebound speed ratio e(c), the root of F(c, e) = 0, for
// damping coefficient c >= 0 and clip half-width 0 < b <= 0.5.
double hunt_crossley_restitution(double damping_coefficient, double clip_width);
// The c >= 0 with e(c) = restitution, 0 < restitution <= 1 (c = 0 for e = 1).
double hunt_crossley_damping_for_restitution(double restitution, double clip_width);

// The pointwise contact laws of one set of parameters.
class ContactLaw {
 public:
  explicit ContactLaw(const ContactParams& params);

  struct Asperity {
    double pressure_Pa;
    double dp_dgap_Pa_per_m;
  };
  // Greenwood-Williamson pressure and slope at a local gap [m].
  Asperity asperity(double gap_m) const;

  struct Impact {
    double pressure_Pa;
    double dp_dgap_Pa_per_m;
    double dp_dgap_rate_Pa_s_per_m;  // d p / d(dh/dt)
  };
  // Impact pressure at gap h [m], gap rate dh/dt [m/s], recorded impact speed [m/s] (values
  // below min_impact_speed_m_per_s, e.g. 0 for none, use that floor).
  Impact impact(double gap_m, double gap_rate_m_per_s, double impact_speed_m_per_s) const;

  // Smooth penetration delta(h) [m] and d delta / dh.
  double penetration_m(double gap_m, double* d_dgap = nullptr) const;

  // Gaps below which each law acts: min(h_g, 8 sigma_s), and impact_smoothing_m.
  double asperity_onset_gap_m() const { return asperity_onset_m_; }
  double impact_onset_gap_m() const { return params_.impact_smoothing_m; }
  // c(e) of the Hunt-Crossley factor alpha = c / v_impact.
  double damping_coefficient() const { return damping_coefficient_; }
  const ContactParams& params() const { return params_; }

 private:
  ContactParams params_;
  double asperity_constant_;   // (4/3) eta E' sqrt(R) / (sigma_s sqrt(2 pi) Phi(h_g / sigma_s))
  double asperity_onset_m_;    // upper limit of the summit heights integrated
  double asperity_floor_m_;    // lower limit, -8 sigma_s
  double damping_coefficient_;
  std::vector<double> nodes_;    // Gauss-Legendre on [0, 1]
  std::vector<double> weights_;
};

class HeadDiskContact {
 public:
  // The cells of the Reynolds model: geometric gap, lever arms about the slider centre, areas.
  HeadDiskContact(const ContactParams& params, const ReynoldsModel& reynolds);

  struct Loads {
    double asperity_force_N = 0.0;
    double impact_force_N = 0.0;
    Eigen::Vector3d asperity = Eigen::Vector3d::Zero();  // force [N], pitch, roll moment [N m]
    Eigen::Vector3d impact = Eigen::Vector3d::Zero();
    double max_asperity_pressure_Pa = 0.0;
    double max_impact_pressure_Pa = 0.0;
    int cells_in_asperity_contact = 0;  // gap below asperity_onset_gap_m()
    int cells_penetrating = 0;          // gap below impact_onset_gap_m() (delta > 0)
    Eigen::Vector3d total() const { return asperity + impact; }
  };

  // Loads for the relative attitude a (slider minus disk plane) and its rate a_rate (d/dt of
  // z, pitch, roll); impact_speed_m_per_s per cell (size cells(), as kept by
  // update_impact_speeds). d_attitude, d_rate (when not null): 3 x 3 Jacobians of the total
  // (asperity + impact) loads, rows force / pitch / roll moment, columns z / pitch / roll and
  // their rates.
  Loads loads(const Attitude& a, const Attitude& a_rate,
              const std::vector<double>& impact_speed_m_per_s, Eigen::Matrix3d* d_attitude,
              Eigen::Matrix3d* d_rate) const;
  // Static loads (zero rate: the damping factor is 1, no impact speeds needed).
  Loads loads(const Attitude& a, Eigen::Matrix3d* d_attitude = nullptr) const;

  // After an accepted time step: cells penetrating now (gap below impact_onset_gap_m()) with
  // no speed (0) get max(approach speed -dh/dt, min_impact_speed_m_per_s); cells no longer
  // penetrating are cleared to 0; others keep theirs. Resizes the vector to cells() if needed.
  void update_impact_speeds(const Attitude& a, const Attitude& a_rate,
                            std::vector<double>& impact_speed_m_per_s) const;

  int cells() const { return static_cast<int>(geometric_gap_m_.size()); }
  const ContactLaw& law() const { return law_; }

 private:
  template <class CellRate>
  Loads evaluate(const Attitude& a, CellRate&& rate_and_speed, Eigen::Matrix3d* d_attitude,
                 Eigen::Matrix3d* d_rate) const;

  ContactLaw law_;
  std::vector<double> geometric_gap_m_;
  std::vector<double> arm_x_m_;
  std::vector<double> arm_y_m_;
  std::vector<double> area_m2_;
};

}  // namespace opshock
