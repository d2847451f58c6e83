#include "solvers/analysis/impacts.hpp"

#include "core/quadratic_interpolation.hpp"
#include "solvers/analysis/shock_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace opshock {

namespace {

using Rows = std::vector<ShockHistoryRow>;

bool interpenetrates(const ShockHistoryRow& r) { return r.surface_event_gap_m < 0.0; }

// The root of the event value between rows k and k + 1 (of opposite sides of zero), on the
// quadratic through rows `a`, k, k + 1 (a = k - 1 or k + 2; the line when a is outside).
double crossing_time(const Rows& h, std::size_t k, std::ptrdiff_t a) {
  const ShockHistoryRow &p = h[k], &q = h[k + 1];
  if (a < 0 || static_cast<std::size_t>(a) >= h.size()) {
    const double f = p.surface_event_gap_m / (p.surface_event_gap_m - q.surface_event_gap_m);
    return p.time_s + f * (q.time_s - p.time_s);
  }
  const ShockHistoryRow& r = h[static_cast<std::size_t>(a)];
  const QuadraticThrough g{{r.time_s, p.time_s, q.time_s},
                           {r.surface_event_gap_m, p.surface_event_gap_m, q.surface_event_gap_m}};
  return g.root(p.time_s, q.time_s);
}

// The peak of the impact force about row k (the impact's largest) within rows [j, m].
void locate_peak(const Rows& h, std::size_t k, Impact& impact) {
  impact.peak_time_s = h[k].time_s;
  impact.peak_force_N = h[k].impact_force_N;
  if (k == 0 || k + 1 >= h.size()) return;
  const QuadraticThrough f{{h[k - 1].time_s, h[k].time_s, h[k + 1].time_s},
                           {h[k - 1].impact_force_N, h[k].impact_force_N,
                            h[k + 1].impact_force_N}};
  double t = 0.0;
  if (f.curvature() < 0.0 && f.vertex(t) && t > h[k - 1].time_s && t < h[k + 1].time_s) {
    impact.peak_time_s = t;
    impact.peak_force_N = std::max(f(t), h[k].impact_force_N);
  }
}

// The trapezoidal rule on the points (t_i, F_i) and its error estimate sum h^3 |F''| / 12.
void integrate_force(const std::vector<double>& t, const std::vector<double>& f,
                     Impact& impact) {
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const double h = t[i + 1] - t[i];
    impact.impulse_N_s += 0.5 * h * (f[i] + f[i + 1]);
    if (t.size() < 3) continue;
    const std::size_t a = std::min(i, t.size() - 3);  // the triple holding the step
    const double second = QuadraticThrough{{t[a], t[a + 1], t[a + 2]},
                                           {f[a], f[a + 1], f[a + 2]}}
                              .curvature();
    impact.impulse_error_N_s += h * h * h * std::abs(second) / 12.0;
  }
}

Impact describe(const Rows& h, std::size_t j, std::size_t m) {
  Impact impact;
  impact.first_row = static_cast<int>(j);
  impact.last_row = static_cast<int>(m);
  impact.ongoing = m + 1 >= h.size();
  std::vector<double> t, f;
  if (j > 0) {
    impact.landed_on_onset = h[j - 1].landed_on_impact || h[j].landed_on_impact;
    impact.start_time_s = crossing_time(h, j - 1, static_cast<std::ptrdiff_t>(j) - 2);
    t.push_back(impact.start_time_s);
    f.push_back(0.0);
  } else {
    impact.start_time_s = h[0].time_s;  // in contact from the start
  }
  std::size_t peak = j, deepest = j;
  for (std::size_t i = j; i <= m; ++i) {
    const ShockHistoryRow& r = h[i];
    if (r.time_s > (t.empty() ? -INFINITY : t.back())) {
      t.push_back(r.time_s);
      f.push_back(r.impact_force_N);
    }
    if (r.impact_force_N > h[peak].impact_force_N) peak = i;
    if (r.max_penetration_m > h[deepest].max_penetration_m) deepest = i;
    impact.max_pressure_Pa = std::max(impact.max_pressure_Pa, r.max_contact_pressure_Pa);
  }
  if (!impact.ongoing) {
    impact.end_time_s = crossing_time(h, m, static_cast<std::ptrdiff_t>(m) - 1);
    if (impact.end_time_s > t.back()) {
      t.push_back(impact.end_time_s);
      f.push_back(0.0);
    }
  }
  locate_peak(h, peak, impact);
  integrate_force(t, f, impact);
  impact.max_penetration_m = h[deepest].max_penetration_m;
  impact.point_m = h[deepest].penetration_point_m;
  const std::size_t before = j > 0 ? j - 1 : j, after = std::min(m + 1, h.size() - 1);
  impact.energy_dissipated_J = -(h[after].energy.work_contact_J - h[before].energy.work_contact_J);
  return impact;
}

}  // namespace

std::vector<Impact> find_impacts(const Rows& history) {
  std::vector<Impact> impacts;
  std::size_t i = 0;
  while (i < history.size()) {
    if (!interpenetrates(history[i])) {
      ++i;
      continue;
    }
    std::size_t m = i;
    while (m + 1 < history.size() && interpenetrates(history[m + 1])) ++m;
    impacts.push_back(describe(history, i, m));
    i = m + 1;
  }
  return impacts;
}

SlapEnvelope slap_envelope(const std::vector<Impact>& impacts, double break_time_s) {
  SlapEnvelope e;
  if (std::isnan(break_time_s)) return e;
  const auto first = std::find_if(impacts.begin(), impacts.end(), [&](const Impact& i) {
    return i.start_time_s >= break_time_s;
  });
  if (first == impacts.end()) return e;
  e.first_slap = static_cast<int>(first - impacts.begin());
  for (auto i = first + 1; i != impacts.end(); ++i) {
    ++e.later_slaps;
    e.max_peak_force_N = std::max(e.max_peak_force_N, i->peak_force_N);
    e.total_impulse_N_s += i->impulse_N_s;
    e.max_penetration_m = std::max(e.max_penetration_m, i->max_penetration_m);
    e.max_pressure_Pa = std::max(e.max_pressure_Pa, i->max_pressure_Pa);
    e.energy_dissipated_J += i->energy_dissipated_J;
    e.last_end_time_s = i->end_time_s;
  }
  return e;
}

}  // namespace opshock
