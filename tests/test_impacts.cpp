// The impacts of a history (solvers/analysis/impacts.hpp) on rows sampled from a known motion:
// the surface's lowest gap g(t) = -A sin(w t) (in the disk over the first half of each period),
// the impact force F = k max(-g, 0), a half-sine, sampled at uneven steps. Each impact's onset
// and release are the gap's zeros (t = n pi / w) to the quadratic interpolation's error, its
// peak k A at the half-way time, its impulse 2 k A / w to the trapezoidal rule's error, which
// the stated estimate bounds within a small factor; a clear row between two impacts separates
// them, and an impact still going at the end reports no release.

#include "solvers/analysis/impacts.hpp"
#include "solvers/analysis/shock_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace opshock {
namespace {

constexpr double kOmega_rad_per_s = 2.0 * M_PI * 1e6;  // a 0.5 us impact
constexpr double kDepth_m = 50e-9;
constexpr double kStiffness_N_per_m = 2e7;                // peak force 1 N

// Rows from t = -0.1 us over `periods` periods at steps h (1 +- 0.3, alternating), with the
// contact's work -c t^2 where the slider is in the disk (so that the dissipated energy over an
// impact is a known difference).
std::vector<ShockHistoryRow> rows(double h, double end_s) {
  std::vector<ShockHistoryRow> r;
  int k = 0;
  for (double t = -0.1e-6; t <= end_s; t += h * (1.0 + ((k++ % 2) ? 0.3 : -0.3))) {
    ShockHistoryRow row;
    row.time_s = t;
    row.surface_event_gap_m = -kDepth_m * std::sin(kOmega_rad_per_s * t);
    row.impact_force_N = kStiffness_N_per_m * std::max(-row.surface_event_gap_m, 0.0);
    row.max_penetration_m = std::max(-row.surface_event_gap_m, 0.0);
    row.max_contact_pressure_Pa = 1e9 * row.impact_force_N;
    row.penetration_point_m = {1e-3, 0.5e-3};
    row.energy.work_contact_J = -1e3 * t * t;
    r.push_back(row);
  }
  return r;
}

TEST(Impacts, OnsetPeakReleaseAndImpulseOfHalfSines) {
  const double period = 2.0 * M_PI / kOmega_rad_per_s;
  const double h = period / 80.0;
  const std::vector<ShockHistoryRow> history = rows(h, 2.25 * period);
  const std::vector<Impact> impacts = find_impacts(history);
  ASSERT_EQ(impacts.size(), 3u);  // two whole, the third still going at the end
  const double peak = kStiffness_N_per_m * kDepth_m;
  const double impulse = 2.0 * peak / kOmega_rad_per_s;
  // The quadratic interpolation's error in a zero of a sine: about (w h)^3 / 24 of 1 / w.
  const double time_tolerance = std::pow(kOmega_rad_per_s * 1.3 * h, 3) / kOmega_rad_per_s;
  for (int n = 0; n < 2; ++n) {
    const Impact& i = impacts[static_cast<std::size_t>(n)];
    const double start = n * period, end = start + 0.5 * period;
    std::printf("impact %d: start %+.3e, end %+.3e, peak time %+.3e s off; peak %.6f N (%.6f), "
                "impulse %.6e N s (%.6e, error %.2e, estimate %.2e)\n",
                n + 1, i.start_time_s - start, i.end_time_s - end,
                i.peak_time_s - (start + 0.25 * period), i.peak_force_N, peak, i.impulse_N_s,
                impulse, i.impulse_N_s - impulse, i.impulse_error_N_s);
    EXPECT_FALSE(i.ongoing);
    EXPECT_NEAR(i.start_time_s, start, time_tolerance);
    EXPECT_NEAR(i.end_time_s, end, time_tolerance);
    EXPECT_NEAR(i.peak_time_s, start + 0.25 * period, time_tolerance);
    // The vertex of the quadratic through the largest row and its neighbours: (w h)^2 / 8 low
    // at most where the rows straddle the peak.
    EXPECT_NEAR(i.peak_force_N, peak, peak * std::pow(kOmega_rad_per_s * 1.3 * h, 2) / 8.0);
    // The trapezoidal rule's error against its estimate: the estimate is of its size.
    const double error = std::abs(i.impulse_N_s - impulse);
    EXPECT_LE(error, i.impulse_error_N_s);
    EXPECT_GE(error, 0.2 * i.impulse_error_N_s);
    EXPECT_NEAR(i.max_penetration_m, kDepth_m, kDepth_m * 1e-2);
    EXPECT_EQ(i.point_m, Eigen::Vector2d(1e-3, 0.5e-3));
    // The contact's work from the last clear row before to the first clear row after, negated.
    const double before = history[static_cast<std::size_t>(i.first_row - 1)].time_s;
    const double after = history[static_cast<std::size_t>(i.last_row + 1)].time_s;
    EXPECT_DOUBLE_EQ(i.energy_dissipated_J, 1e3 * (after * after - before * before));
    EXPECT_GE(history[static_cast<std::size_t>(i.first_row - 1)].surface_event_gap_m, 0.0);
  }
  // The third is going at the end: no release, its impulse and dissipation to the last row.
  const Impact& going = impacts[2];
  EXPECT_TRUE(going.ongoing);
  EXPECT_TRUE(std::isnan(going.end_time_s));
  EXPECT_NEAR(going.start_time_s, 2.0 * period, time_tolerance);
  EXPECT_EQ(going.last_row, static_cast<int>(history.size()) - 1);
  const double last = history.back().time_s;
  const double before = history[static_cast<std::size_t>(going.first_row - 1)].time_s;
  EXPECT_DOUBLE_EQ(going.energy_dissipated_J, 1e3 * (last * last - before * before));
  // About half-way into it: the impulse to the last row, peak (1 - cos(w (t - 2 T))) / w.
  const double so_far =
      peak * (1.0 - std::cos(kOmega_rad_per_s * (last - 2.0 * period))) / kOmega_rad_per_s;
  EXPECT_LE(std::abs(going.impulse_N_s - so_far), going.impulse_error_N_s);
}

// One clear row between two interpenetrating runs makes two impacts; none without event values.
TEST(Impacts, AClearRowSeparatesTwoImpacts) {
  std::vector<ShockHistoryRow> h(7);
  const double gaps[7] = {1e-9, -1e-9, -2e-9, 1e-12, -1e-9, -1e-9, 2e-9};
  for (std::size_t k = 0; k < h.size(); ++k) {
    h[k].time_s = 1e-9 * static_cast<double>(k);
    h[k].surface_event_gap_m = gaps[k];
    h[k].impact_force_N = std::max(-gaps[k], 0.0) * 1e6;
  }
  EXPECT_EQ(find_impacts(h).size(), 2u);
  for (ShockHistoryRow& r : h) r.surface_event_gap_m = std::nan("");
  EXPECT_TRUE(find_impacts(h).empty());
}

// The first slap is the first impact starting at or after the break; the envelope takes the
// largest peak, penetration and pressure and the summed impulse and dissipation of the rest.
TEST(Impacts, TheLaterSlapsEnvelope) {
  std::vector<Impact> impacts(5);
  const double peaks[5] = {0.001, 0.5, 0.2, 0.3, 0.1};
  for (std::size_t k = 0; k < impacts.size(); ++k) {
    Impact& i = impacts[k];
    i.start_time_s = 1e-4 * static_cast<double>(k + 1);
    i.end_time_s = i.start_time_s + 1e-6;
    i.peak_force_N = peaks[k];
    i.impulse_N_s = 1e-7 * static_cast<double>(k + 1);
    i.max_penetration_m = 1e-8 * static_cast<double>(5 - k);
    i.max_pressure_Pa = 1e9 * peaks[k];
    i.energy_dissipated_J = 1e-9;
  }
  impacts.back().ongoing = true;
  impacts.back().end_time_s = Impact::kNaN;
  const SlapEnvelope e = slap_envelope(impacts, 1.5e-4);  // the break after the first impact
  EXPECT_EQ(e.first_slap, 1);
  EXPECT_EQ(e.later_slaps, 3);
  EXPECT_DOUBLE_EQ(e.max_peak_force_N, 0.3);
  EXPECT_DOUBLE_EQ(e.total_impulse_N_s, 1e-7 * (3 + 4 + 5));
  EXPECT_DOUBLE_EQ(e.max_penetration_m, 3e-8);
  EXPECT_DOUBLE_EQ(e.max_pressure_Pa, 0.3e9);
  EXPECT_DOUBLE_EQ(e.energy_dissipated_J, 3e-9);
  EXPECT_TRUE(std::isnan(e.last_end_time_s));  // the last one is still going
  EXPECT_EQ(slap_envelope(impacts, 2e-4).first_slap, 1);  // starting at the break counts
  EXPECT_EQ(slap_envelope(impacts, Impact::kNaN).first_slap, -1);  // no break, no slap
  EXPECT_EQ(slap_envelope(impacts, 1.0).first_slap, -1);  // no impact after the break
  EXPECT_EQ(slap_envelope(impacts, 4.5e-4).later_slaps, 0);
}

}  // namespace
}  // namespace opshock
