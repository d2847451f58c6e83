#include "models/suspension_contacts.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace opshock {

double no_tension_restitution(double zeta) {
  if (!(zeta >= 0.0 && zeta < 1.0))
    throw std::invalid_argument("no_tension_restitution: the damping ratio must be in [0, 1)");
  // x(t) = (v0 / wd) exp(-zeta w t) sin(wd t): the force k x + d x' is proportional to
  // (1 - 2 zeta^2) sin(theta) + 2 zeta sqrt(1 - zeta^2) cos(theta), theta = wd t, and vanishes
  // at theta* = pi - phi; the rebound speed is |x'(theta*)|.
  const double s = std::sqrt(1.0 - zeta * zeta);
  const double theta = M_PI - std::atan2(2.0 * zeta * s, 1.0 - 2.0 * zeta * zeta);
  return std::exp(-zeta * theta / s) * std::abs(std::cos(theta) - zeta / s * std::sin(theta));
}

double restitution_damping_ratio(double restitution) {
  constexpr double kMaxZeta = 0.999;
  if (!(restitution > 0.0 && restitution <= 1.0))
    throw std::invalid_argument("restitution_damping_ratio: the restitution must be in (0, 1]");
  if (restitution == 1.0) return 0.0;
  if (restitution < no_tension_restitution(kMaxZeta))
    throw std::invalid_argument(
        "restitution_damping_ratio: an under-damped spring-dashpot contact that cannot pull "
        "(damping ratio <= 0.999) rebounds with at least 0.1355 of its impact speed; " +
        std::to_string(restitution) + " is below that");
  // The restitution falls monotonically with zeta: bisection to rounding.
  double lo = 0.0, hi = kMaxZeta;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (no_tension_restitution(mid) > restitution ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double contact_ramp(double s, double width, double* d_ramp) {
  // s + e ln(1 + exp(-s/e)) for s >= 0, e ln(1 + exp(s/e)) below: no overflow either side.
  const double t = s / width;
  const double tail = std::exp(-std::abs(t));
  if (d_ramp) *d_ramp = t >= 0.0 ? 1.0 / (1.0 + tail) : tail / (1.0 + tail);
  return std::max(s, 0.0) + width * std::log1p(tail);
}

SuspensionContacts::SuspensionContacts(std::vector<SuspensionContactParams> contacts,
                                       const Eigen::MatrixXd& point_values)
    : contacts_(std::move(contacts)) {
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    const SuspensionContactParams& c = contacts_[k];
    const auto fail = [&](const std::string& what) {
      throw std::invalid_argument("suspension contact \"" + c.name + "\": " + what);
    };
    if (!(std::isfinite(c.stiffness_N_per_m) && c.stiffness_N_per_m > 0.0))
      fail("the stiffness must be finite and > 0");
    if (!(std::isfinite(c.effective_mass_kg) && c.effective_mass_kg > 0.0))
      fail("the effective mass must be finite and > 0");
    if (!(std::isfinite(c.linear_stiffness_N_per_m) && c.linear_stiffness_N_per_m >= 0.0))
      fail("the linear stiffness must be finite and >= 0");
    if (!std::isfinite(c.closure_at_rest_m)) fail("the closure at rest must be finite");
    if (c.point_weights.empty()) fail("no points");
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(point_values.cols());
    for (const auto& [point, weight] : c.point_weights) {
      if (point < 0 || point >= point_values.rows()) fail("a point index out of range");
      if (!std::isfinite(weight)) fail("a weight that is not finite");
      row += weight * point_values.row(point);
    }
    closure_rows_.push_back(row);
    double zeta = 0.0;
    try {
      zeta = restitution_damping_ratio(c.restitution);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
    damping_.push_back(2.0 * zeta * std::sqrt(c.stiffness_N_per_m * c.effective_mass_kg));
  }
  rest_extra_.assign(contacts_.size(), 0.0);
  for (int k = 0; k < size(); ++k)
    rest_extra_[index(k)] = state_at(k, contacts_[index(k)].closure_at_rest_m, 0.0).extra_load_N;
}

double SuspensionContacts::smoothing_width_N(int k) const {
  return std::min(contacts_[index(k)].stiffness_N_per_m * kSuspensionContactSmoothing_m,
                  kSuspensionContactMaxSmoothing_N);
}

SuspensionContacts::State SuspensionContacts::state_at(int k, double closure,
                                                       double rate) const {
  const SuspensionContactParams& c = contacts_[index(k)];
  const double d = damping_[index(k)];
  State s;
  s.closure_m = closure;
  s.closure_rate_m_per_s = rate;
  // s = k c + d dc/dt and ramp(s) = max(s, 0) + tail. h = N - k_lin c is formed term by term,
  // never as a difference of large forces: in contact h = tail + d dc/dt + (k - k_lin) c, so a
  // closed dimple's h is its dashpot, not the rounding of two preloads' difference; apart,
  // h = tail - k_lin c.
  double slope = 1.0, tail = 0.0;
  const double linear_N = c.stiffness_N_per_m * closure + d * rate;
  if (c.unilateral) {
    const double width = smoothing_width_N(k);
    contact_ramp(linear_N, width, &slope);
    tail = width * std::log1p(std::exp(-std::abs(linear_N) / width));
  }
  const bool touching = !c.unilateral || linear_N >= 0.0;
  s.touching = touching;
  s.force_N = (touching ? linear_N : 0.0) + tail;
  s.extra_load_N = (touching ? tail + d * rate +
                                   (c.stiffness_N_per_m - c.linear_stiffness_N_per_m) * closure
                             : tail - c.linear_stiffness_N_per_m * closure) -
                   rest_extra_[index(k)];
  s.d_extra_d_closure_N_per_m = slope * c.stiffness_N_per_m - c.linear_stiffness_N_per_m;
  s.d_extra_d_rate_N_s_per_m = slope * d;
  return s;
}

SuspensionContacts::State SuspensionContacts::state(
    int k, const Eigen::Ref<const Eigen::VectorXd>& q,
    const Eigen::Ref<const Eigen::VectorXd>& v) const {
  const Eigen::RowVectorXd& row = closure_rows_[index(k)];
  return state_at(k, contacts_[index(k)].closure_at_rest_m + row.dot(q), row.dot(v));
}

}  // namespace opshock
