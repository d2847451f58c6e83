#include "solvers/analysis/modal_response.hpp"

#include "core/number_format.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace opshock {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Below this theta = omega h the Taylor series is used, above it the closed form; at theta = 1
// the series needs ~30 terms and the closed form loses at most a factor ~6 to cancellation.
constexpr double kSeriesLimitTheta = 1.0;
constexpr int kMaxSeriesTerms = 60;

bool finite(double x) { return std::isfinite(x); }

std::string field(const std::string& name, double value) {
  return name + " = " + format_shortest(value);
}

// A knot of the recurrence: its time, the output row it is (or -1), its index on the uniform
// refinement of a curved pulse (or -1), and the pulse's one-sided limits there.
struct Knot {
  double t_s;
  long output;
  long refinement;
  double a_left;
  double a_right;
};

std::vector<Knot> make_knots(const ShockPulse& pulse, double dt, long steps, int curved_steps) {
  std::vector<Knot> all;
  all.reserve(static_cast<std::size_t>(steps) + 1);
  for (long n = 0; n <= steps; ++n) all.push_back({static_cast<double>(n) * dt, n, -1, 0, 0});
  const double t_last = static_cast<double>(steps) * dt;
  for (double b : pulse.breakpoints_s())
    if (b >= 0.0 && b <= t_last) all.push_back({b, -1, -1, 0, 0});
  if (!pulse.is_piecewise_linear()) {
    const double start = pulse.start_s(), width = pulse.end_s() - pulse.start_s();
    for (long j = 0; j <= curved_steps; ++j) {
      const double t =
          j == curved_steps ? pulse.end_s() : start + width * static_cast<double>(j) / curved_steps;
      if (t >= 0.0 && t <= t_last) all.push_back({t, -1, j, 0, 0});
    }
  }
  std::sort(all.begin(), all.end(), [](const Knot& x, const Knot& y) { return x.t_s < y.t_s; });
  std::vector<Knot> knots;
  knots.reserve(all.size());
  for (const Knot& k : all) {
    if (!knots.empty() && knots.back().t_s == k.t_s) {  // one knot, both roles
      knots.back().output = std::max(knots.back().output, k.output);
      knots.back().refinement = std::max(knots.back().refinement, k.refinement);
      continue;
    }
    knots.push_back(k);
  }
  for (Knot& k : knots) {
    k.a_left = pulse.acceleration_m_per_s2(k.t_s, OneSided::kLeft);
    k.a_right = pulse.acceleration_m_per_s2(k.t_s, OneSided::kRight);
  }
  return knots;
}

// The length of the step between consecutive knots: exactly dt between consecutive output
// times and exactly the refinement step between consecutive refinement knots (so a uniform
// run shares one set of coefficients and the rounding of the knot times does not accumulate),
// else the difference of the knot times.
double step_length(const Knot& from, const Knot& to, double dt, double refinement_step) {
  if (from.output >= 0 && to.output == from.output + 1) return dt;
  if (from.refinement >= 0 && to.refinement == from.refinement + 1) return refinement_step;
  return to.t_s - from.t_s;
}

void validate_mode(const ModalOscillator& m, std::size_t i) {
  const std::string where = "modes[" + std::to_string(i) + "].";
  if (!(m.omega_rad_per_s >= 0.0) || !finite(m.omega_rad_per_s))
    throw std::invalid_argument(field(where + "omega_rad_per_s", m.omega_rad_per_s) +
                                ": must be >= 0 and finite");
  if (!(m.damping_ratio >= 0.0 && m.damping_ratio < 1.0))
    throw std::invalid_argument(field(where + "damping_ratio", m.damping_ratio) +
                                ": must lie in [0, 1)");
  if (!finite(m.participation))
    throw std::invalid_argument(field(where + "participation", m.participation) +
                                ": must be finite");
  if (!finite(m.initial_displacement))
    throw std::invalid_argument(field(where + "initial_displacement", m.initial_displacement) +
                                ": must be finite");
  if (!finite(m.initial_velocity))
    throw std::invalid_argument(field(where + "initial_velocity", m.initial_velocity) +
                                ": must be finite");
}

long output_steps(const ModalResponseOptions& o) {
  // The last grid time reaches duration_s; a ratio within round-off of an integer is that integer.
  return std::max(
      1L, static_cast<long>(std::ceil(o.duration_s / o.output_step_s * (1.0 - 4.0 * kEps))));
}

}  // namespace

void ModalResponseOptions::validate() const {
  if (!(output_step_s > 0.0) || !finite(output_step_s))
    throw std::invalid_argument("ModalResponseOptions." + field("output_step_s", output_step_s) +
                                ": must be positive and finite");
  if (!(duration_s > 0.0) || !finite(duration_s))
    throw std::invalid_argument("ModalResponseOptions." + field("duration_s", duration_s) +
                                ": must be positive and finite");
  if (curved_pulse_steps < 1)
    throw std::invalid_argument("ModalResponseOptions.curved_pulse_steps = " +
                                std::to_string(curved_pulse_steps) + ": must be >= 1");
  if (duration_s / output_step_s > static_cast<double>(kMaxOutputSteps))
    throw std::invalid_argument("ModalResponseOptions." + field("duration_s", duration_s) + " / " +
                                field("output_step_s", output_step_s) + " exceeds " +
                                std::to_string(kMaxOutputSteps) + " output steps");
}

OscillatorStep exact_oscillator_step(double omega, double zeta, double h) {
  OscillatorStep step;
  if (omega == 0.0) {  // q'' = f: exact polynomial integration
    step.transition << 1.0, h, 0.0, 1.0;
    step.constant_load << 0.5 * h * h, h;
    step.ramp_load << h * h / 6.0, 0.5 * h;
    return step;
  }
  const double theta = omega * h;
  Eigen::Matrix2d e;  // e^{theta Ahat}
  Eigen::Vector2d p1, p2;
  if (theta <= kSeriesLimitTheta) {
    Eigen::Matrix2d x;
    x << 0.0, theta, -theta, -2.0 * zeta * theta;
    Eigen::Matrix2d term = Eigen::Matrix2d::Identity();  // P_j
    e = term;
    p1 = term.col(1);        // P_0 b / 1
    p2 = 0.5 * term.col(1);  // P_0 b / 2
    for (int j = 1; j <= kMaxSeriesTerms; ++j) {
      term = term * x / static_cast<double>(j);
      e += term;
      p1 += term.col(1) / static_cast<double>(j + 1);
      p2 += term.col(1) / static_cast<double>((j + 1) * (j + 2));
      // Every entry wanted is at least O(theta) relative to P_0: stop at round-off of that.
      if (term.cwiseAbs().maxCoeff() <= kEps * theta) break;
    }
    p1 *= theta;
    p2 *= theta;
  } else {
    const double mu = std::sqrt(1.0 - zeta * zeta);
    const double decay = std::exp(-zeta * theta);
    const double s = std::sin(mu * theta) / mu, c = std::cos(mu * theta);
    e << decay * (c + zeta * s), decay * s, -decay * s, decay * (c - zeta * s);
    // Ahat^-1 v = (-2 zeta v0 - v1, v0)
    p1 << -2.0 * zeta * e(0, 1) - (e(1, 1) - 1.0), e(0, 1);
    p2 << (-2.0 * zeta * p1(0) - (p1(1) - theta)) / theta, p1(0) / theta;
  }
  // Back to (q, q') and f: x = D xhat with D = diag(1, omega), f = omega^2 g.
  step.transition << e(0, 0), e(0, 1) / omega, omega * e(1, 0), e(1, 1);
  const double w2 = omega * omega;
  step.constant_load << p1(0) / w2, p1(1) / omega;
  step.ramp_load << p2(0) / w2, p2(1) / omega;
  return step;
}

ModalResponse modal_shock_response(const std::vector<ModalOscillator>& modes,
                                   const ShockPulse& pulse, const ModalResponseOptions& options) {
  options.validate();
  for (std::size_t i = 0; i < modes.size(); ++i) validate_mode(modes[i], i);

  const double dt = options.output_step_s;
  const long steps = output_steps(options);
  const std::vector<Knot> knots = make_knots(pulse, dt, steps, options.curved_pulse_steps);
  const double refinement_step = (pulse.end_s() - pulse.start_s()) / options.curved_pulse_steps;

  const Eigen::Index rows = steps + 1;
  const auto cols = static_cast<Eigen::Index>(modes.size());
  ModalResponse r;
  r.time_s.resize(rows);
  r.shock_acceleration_m_per_s2.resize(rows);
  for (Eigen::Index n = 0; n < rows; ++n) {
    r.time_s(n) = static_cast<double>(n) * dt;
    r.shock_acceleration_m_per_s2(n) = pulse.acceleration_m_per_s2(r.time_s(n));
  }
  r.displacement.resize(rows, cols);
  r.velocity.resize(rows, cols);
  r.acceleration.resize(rows, cols);
  r.absolute_acceleration.resize(rows, cols);
  r.recurrence_steps = static_cast<long>(knots.size()) - 1;

  for (Eigen::Index m = 0; m < cols; ++m) {
    const ModalOscillator& mode = modes[static_cast<std::size_t>(m)];
    const double omega = mode.omega_rad_per_s, zeta = mode.damping_ratio;
    const double gamma = mode.participation;
    auto record = [&](long n, const Eigen::Vector2d& x) {
      const double spring_damper = 2.0 * zeta * omega * x(1) + omega * omega * x(0);
      r.displacement(n, m) = x(0);
      r.velocity(n, m) = x(1);
      r.acceleration(n, m) = gamma * r.shock_acceleration_m_per_s2(n) - spring_damper;
      r.absolute_acceleration(n, m) = -spring_damper;
    };
    Eigen::Vector2d x(mode.initial_displacement, mode.initial_velocity);
    record(0, x);
    // Coefficients of the three most recent distinct step lengths: in a uniform run (output
    // steps, refinement steps) one computation serves every step.
    constexpr int kSlots = 3;
    double cached_h[kSlots] = {-1.0, -1.0, -1.0};
    OscillatorStep cached[kSlots];
    int next_slot = 0;
    for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
      const double h = step_length(knots[k], knots[k + 1], dt, refinement_step);
      const OscillatorStep* step = nullptr;
      for (int c = 0; c < kSlots && !step; ++c)
        if (cached_h[c] == h) step = &cached[c];
      if (!step) {
        cached[next_slot] = exact_oscillator_step(omega, zeta, h);
        cached_h[next_slot] = h;
        step = &cached[next_slot];
        next_slot = (next_slot + 1) % kSlots;
      }
      const double f0 = gamma * knots[k].a_right, f1 = gamma * knots[k + 1].a_left;
      x = step->transition * x + step->constant_load * f0 + step->ramp_load * (f1 - f0);
      if (knots[k + 1].output >= 0) record(knots[k + 1].output, x);
    }
  }
  return r;
}

}  // namespace opshock
