#include "models/head_disk_contact.hpp"

#include "core/option_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace opshock {

namespace {

// The normal density is integrated over +/- this many standard deviations
// (exp(-8^2 / 2) = 1.3e-14 of the peak).
constexpr double kSummitSpanStd = 8.0;

void require(bool ok, const char* field, double value, const char* rule) {
  require_option(ok, "ContactParams", field, value, rule);
}

// C1 clip of q at >= 0 with half-width b (header).
double clip(double q, double b, double* d_dq) {
  if (q >= b) {
    *d_dq = 1.0;
    return q;
  }
  if (q <= -b) {
    *d_dq = 0.0;
    return 0.0;
  }
  *d_dq = (q + b) / (2.0 * b);
  return (q + b) * (q + b) / (4.0 * b);
}

// Gauss-Legendre nodes and weights on [0, 1] (Newton on the Legendre polynomial P_n).
void gauss_legendre_unit(int n, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(static_cast<std::size_t>(n), 0.0);
  weights.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    dp = n * (x * p1 - p0) / (x * x - 1.0);
    nodes[static_cast<std::size_t>(i)] = 0.5 * (1.0 - x);
    weights[static_cast<std::size_t>(i)] = 1.0 / ((1.0 - x * x) * dp * dp);  // 2/(..) * 1/2
  }
}

// The phase-plane integral of the calibration impact (header):
//   F(c, e) = integral_{-e}^{1} V / g(1 + c V) dV,
// in closed form over the pieces of g: where q = 1 + c V >= b, g = q and
//   int V / (1 + c V) dV = V / c - ln(1 + c V) / c^2   (the series sum (-c)^n V^(n+2) / (n+2) for
//   small c V, free of cancellation);
// where |q| < b, g = (q + b)^2 / (4 b) and, with u = q + b,
//   int V / g dV = (4 b / c^2) (ln u + (1 + b) / u);
// below q = -b, g = 0 and V cannot get there (the integral diverges at u -> 0+).
double phase_integral(double c, double b, double e) {
  const double lo = -e, hi = 1.0;
  double sum = 0.0;
  // The g = q piece: V in [max(lo, (b - 1) / c), hi].
  const double v_blend = c > 0.0 ? (b - 1.0) / c : -std::numeric_limits<double>::infinity();
  const double a = std::max(lo, v_blend);
  if (c * std::max(std::abs(a), std::abs(hi)) < 0.1) {
    double term_hi = hi * hi, term_a = a * a;  // V^(n+2), n = 0
    double coef = 1.0;                         // (-c)^n
    for (int n = 0; n < 40; ++n) {
      sum += coef * (term_hi - term_a) / (n + 2.0);
      term_hi *= hi;
      term_a *= a;
      coef *= -c;
    }
  } else {
    sum += (hi - a) / c - (std::log1p(c * hi) - std::log1p(c * a)) / (c * c);
  }
  // The blend piece: V in [lo, (b - 1) / c] when lo is below the blend's start.
  if (lo < v_blend) {
    const double u0 = 1.0 + b + c * lo;  // > 0 for reachable e
    if (!(u0 > 0.0)) return -std::numeric_limits<double>::infinity();
    const double u1 = 2.0 * b;
    sum += 4.0 * b / (c * c) * (std::log(u1 / u0) + (1.0 + b) * (1.0 / u1 - 1.0 / u0));
  }
  return sum;
}

// Root of a decreasing f on [lo, hi], f(lo) > 0 > f(hi) (f(hi) may be -inf): regula falsi
// with the Illinois modification, bisecting while an end value is infinite; stops when |f|
// is at the round-off of F (~1) or the bracket at 1e-15 of its end.
template <class F>
double decreasing_root(F&& f, double lo, double hi, double f_lo, double f_hi) {
  constexpr double kValueTolerance = 1e-15;
  int last_side = 0;
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 400 && hi - lo > 1e-15 * hi; ++it) {
    x = std::isfinite(f_hi) ? (lo * f_hi - hi * f_lo) / (f_hi - f_lo) : 0.5 * (lo + hi);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = f(x);
    if (std::abs(fx) <= kValueTolerance) return x;
    if (fx > 0.0) {
      lo = x;
      f_lo = fx;
      if (last_side == 1) f_hi *= 0.5;
      last_side = 1;
    } else {
      hi = x;
      f_hi = fx;
      if (last_side == -1) f_lo *= 0.5;
      last_side = -1;
    }
  }
  return x;
}

}  // namespace

void ContactParams::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(summit_height_std_m), "summit_height_std_m", summit_height_std_m, "> 0");
  require(positive(summit_density_per_m2), "summit_density_per_m2", summit_density_per_m2, "> 0");
  require(positive(summit_radius_m), "summit_radius_m", summit_radius_m, "> 0");
  require(positive(composite_modulus_Pa), "composite_modulus_Pa", composite_modulus_Pa, "> 0");
  require(std::isfinite(glide_height_m) && glide_height_m >= 0.0, "glide_height_m",
          glide_height_m, ">= 0");
  require(std::isfinite(coefficient_of_restitution) && coefficient_of_restitution > 0.0 &&
              coefficient_of_restitution <= 1.0,
          "coefficient_of_restitution", coefficient_of_restitution, "in (0, 1]");
  require(positive(impact_stiffness_Pa_per_m), "impact_stiffness_Pa_per_m",
          impact_stiffness_Pa_per_m, "> 0");
  require(positive(impact_smoothing_m), "impact_smoothing_m", impact_smoothing_m, "> 0");
  require(std::isfinite(damping_clip_width) && damping_clip_width > 0.0 &&
              damping_clip_width <= 0.5,
          "damping_clip_width", damping_clip_width, "in (0, 0.5] (g(1) = 1 needs b < 1)");
  require(positive(min_impact_speed_m_per_s), "min_impact_speed_m_per_s",
          min_impact_speed_m_per_s, "> 0");
  require(quadrature_points >= 8 && quadrature_points <= 256, "quadrature_points",
          quadrature_points, "in [8, 256]");
}

double hunt_crossley_restitution(double c, double b) {
  if (!(c >= 0.0 && std::isfinite(c)) || !(b > 0.0 && b <= 0.5))
    throw std::invalid_argument("hunt_crossley_restitution: needs c >= 0 and 0 < b <= 0.5, got "
                                "c = " + std::to_string(c) + ", b = " + std::to_string(b));
  if (c == 0.0) return 1.0;
  // F(c, e) falls in e (dF/de = -e / g(1 - c e)) from F(c, 0) > 0; the exit speed cannot pass
  // the clip's zero (1 + b) / c.
  const double hi = std::min(1.0, (1.0 + b) / c);
  auto f = [&](double e) { return phase_integral(c, b, e); };
  return decreasing_root(f, 0.0, hi, f(0.0), f(hi));
}

double hunt_crossley_damping_for_restitution(double e, double b) {
  if (!(e > 0.0 && e <= 1.0))
    throw std::invalid_argument("hunt_crossley_damping_for_restitution: restitution must be in "
                                "(0, 1], got " + std::to_string(e));
  if (!(b > 0.0 && b <= 0.5))
    throw std::invalid_argument("hunt_crossley_damping_for_restitution: clip width must be in "
                                "(0, 0.5], got " + std::to_string(b));
  if (e == 1.0) return 0.0;
  // F(c, e) falls in c (dF/dc = -int V^2 g' / g^2 dV) from F(0, e) = (1 - e^2) / 2 > 0 to -inf
  // as c -> (1 + b) / e, where the exit speed e reaches the clip's zero.
  const double hi = (1.0 + b) / e;
  auto f = [&](double c) { return phase_integral(c, b, e); };
  return decreasing_root(f, 0.0, hi, f(0.0), -std::numeric_limits<double>::infinity());
}

ContactLaw::ContactLaw(const ContactParams& params) : params_(params) {
  params_.validate();
  const double sigma = params_.summit_height_std_m;
  const double phi_glide = 0.5 * std::erfc(-params_.glide_height_m / (sigma * std::sqrt(2.0)));
  asperity_constant_ = (4.0 / 3.0) * params_.summit_density_per_m2 *
                       params_.composite_modulus_Pa * std::sqrt(params_.summit_radius_m) /
                       (sigma * std::sqrt(2.0 * M_PI) * phi_glide);
  asperity_onset_m_ = std::min(params_.glide_height_m, kSummitSpanStd * sigma);
  asperity_floor_m_ = -kSummitSpanStd * sigma;
  damping_coefficient_ = hunt_crossley_damping_for_restitution(
      params_.coefficient_of_restitution, params_.damping_clip_width);
  gauss_legendre_unit(params_.quadrature_points, nodes_, weights_);
}

ContactLaw::Asperity ContactLaw::asperity(double h) const {
  if (h >= asperity_onset_m_) return {0.0, 0.0};
  // s = h + u^2 over s in [max(h, floor), onset]: u in [u_lo, u_hi].
  const double u_lo = std::sqrt(std::max(asperity_floor_m_ - h, 0.0));
  const double u_hi = std::sqrt(asperity_onset_m_ - h);
  const double span = u_hi - u_lo;
  const double inv_two_var = 0.5 / (params_.summit_height_std_m * params_.summit_height_std_m);
  // p = K * int 2 u^4 n(h + u^2) du, dp/dh = -3 K int u^2 n(h + u^2) du, n = exp(-s^2/2sigma^2).
  double i4 = 0.0, i2 = 0.0;
  for (std::size_t q = 0; q < nodes_.size(); ++q) {
    const double u = u_lo + span * nodes_[q];
    const double s = h + u * u;
    const double w = weights_[q] * std::exp(-s * s * inv_two_var);
    const double u2 = u * u;
    i2 += w * u2;
    i4 += w * u2 * u2;
  }
  return {asperity_constant_ * 2.0 * span * i4, -asperity_constant_ * 3.0 * span * i2};
}

double ContactLaw::penetration_m(double h, double* d_dgap) const {
  const double w = params_.impact_smoothing_m;
  double d;
  double value;
  if (h <= -w) {
    value = -h;
    d = -1.0;
  } else if (h >= w) {
    value = 0.0;
    d = 0.0;
  } else {
    value = (w - h) * (w - h) / (4.0 * w);
    d = -(w - h) / (2.0 * w);
  }
  if (d_dgap) *d_dgap = d;
  return value;
}

ContactLaw::Impact ContactLaw::impact(double h, double h_rate, double v_impact) const {
  double dd;
  const double delta = penetration_m(h, &dd);
  if (delta == 0.0 && dd == 0.0) return {0.0, 0.0, 0.0};
  const double alpha = damping_coefficient_ / std::max(v_impact, params_.min_impact_speed_m_per_s);
  double dg;
  const double g = clip(1.0 - alpha * h_rate, params_.damping_clip_width, &dg);
  const double k = params_.impact_stiffness_Pa_per_m;
  return {k * delta * g, k * dd * g, -k * delta * dg * alpha};
}

HeadDiskContact::HeadDiskContact(const ContactParams& params, const ReynoldsModel& reynolds)
    : law_(params),
      geometric_gap_m_(reynolds.cell_geometric_gaps_m()),
      arm_x_m_(reynolds.cell_arms_x_m()),
      arm_y_m_(reynolds.cell_arms_y_m()) {
  const TensorGrid& g = reynolds.grid();
  area_m2_.assign(geometric_gap_m_.size(), 0.0);
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) area_m2_[static_cast<std::size_t>(g.index(i, j))] = g.area(i, j);
}

template <class CellRate>
HeadDiskContact::Loads HeadDiskContact::evaluate(const Attitude& a, CellRate&& rate_and_speed,
                                                 Eigen::Matrix3d* d_attitude,
                                                 Eigen::Matrix3d* d_rate) const {
  Loads l;
  if (d_attitude) d_attitude->setZero();
  if (d_rate) d_rate->setZero();
  const double onset = std::max(law_.asperity_onset_gap_m(), law_.impact_onset_gap_m());
  for (std::size_t c = 0; c < geometric_gap_m_.size(); ++c) {
    const double h = gap_m(geometric_gap_m_[c], a, arm_x_m_[c], arm_y_m_[c]);
    if (h >= onset) continue;  // the flying state: nothing to do
    const Eigen::Vector3d dh = gap_attitude_gradient(arm_x_m_[c], arm_y_m_[c]);
    const double area = area_m2_[c];
    double dp_dh = 0.0, dp_dhdot = 0.0;
    if (h < law_.asperity_onset_gap_m()) {
      const ContactLaw::Asperity p = law_.asperity(h);
      l.asperity += area * p.pressure_Pa * dh;
      l.max_asperity_pressure_Pa = std::max(l.max_asperity_pressure_Pa, p.pressure_Pa);
      ++l.cells_in_asperity_contact;
      dp_dh += p.dp_dgap_Pa_per_m;
    }
    if (h < law_.impact_onset_gap_m()) {
      const std::pair<double, double> rs = rate_and_speed(c, dh);
      const ContactLaw::Impact p = law_.impact(h, rs.first, rs.second);
      l.impact += area * p.pressure_Pa * dh;
      l.max_impact_pressure_Pa = std::max(l.max_impact_pressure_Pa, p.pressure_Pa);
      ++l.cells_penetrating;
      dp_dh += p.dp_dgap_Pa_per_m;
      dp_dhdot += p.dp_dgap_rate_Pa_s_per_m;
    }
    if (d_attitude) *d_attitude += (area * dp_dh) * dh * dh.transpose();
    if (d_rate && dp_dhdot != 0.0) *d_rate += (area * dp_dhdot) * dh * dh.transpose();
  }
  l.asperity_force_N = l.asperity[0];
  l.impact_force_N = l.impact[0];
  return l;
}

HeadDiskContact::Loads HeadDiskContact::loads(const Attitude& a, const Attitude& a_rate,
                                              const std::vector<double>& impact_speed_m_per_s,
                                              Eigen::Matrix3d* d_attitude,
                                              Eigen::Matrix3d* d_rate) const {
  if (impact_speed_m_per_s.size() != geometric_gap_m_.size())
    throw std::invalid_argument("HeadDiskContact::loads: " +
                                std::to_string(impact_speed_m_per_s.size()) +
                                " impact speeds for " + std::to_string(cells()) + " cells");
  const Eigen::Vector3d rate(a_rate.z_m, a_rate.pitch_rad, a_rate.roll_rad);
  return evaluate(
      a,
      [&](std::size_t c, const Eigen::Vector3d& dh) {
        return std::make_pair(dh.dot(rate), impact_speed_m_per_s[c]);
      },
      d_attitude, d_rate);
}

HeadDiskContact::Loads HeadDiskContact::loads(const Attitude& a, Eigen::Matrix3d* d_attitude) const {
  return evaluate(
      a, [](std::size_t, const Eigen::Vector3d&) { return std::make_pair(0.0, 0.0); }, d_attitude,
      nullptr);
}

void HeadDiskContact::update_impact_speeds(const Attitude& a, const Attitude& a_rate,
                                           std::vector<double>& speeds) const {
  speeds.resize(geometric_gap_m_.size(), 0.0);
  const double floor = law_.params().min_impact_speed_m_per_s;
  for (std::size_t c = 0; c < geometric_gap_m_.size(); ++c) {
    const double h = gap_m(geometric_gap_m_[c], a, arm_x_m_[c], arm_y_m_[c]);
    if (h >= law_.impact_onset_gap_m()) {
      speeds[c] = 0.0;
    } else if (speeds[c] == 0.0) {
      const double h_rate = gap_rate_m_per_s(a_rate, arm_x_m_[c], arm_y_m_[c]);
      speeds[c] = std::max(-h_rate, floor);
    }
  }
}

}  // namespace opshock
