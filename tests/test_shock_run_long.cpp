// The default 1-inch drive under the reference study's shocks (0.5 ms half-sine, 3 ms run):
// a negative 200 G shock compresses the bearing without impact; a positive 200 G shock unloads
// it (fly height up, air-bearing force down) without breaking it; a positive 550 G shock
// breaks it: the slider lifts off to micrometres and slaps back onto the disk. Minutes each:
// label "long". The +550 G run uses a 64 x 56 grid (the default case's surface; it flies at
// 10.33 nm there instead of 9.88 nm) to keep its impact phase, resolved in sub-microsecond
// steps, within a few minutes.

#include "core/config.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/shock_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace opshock {
namespace {

ShockRunResult run_default(double shock_G, int nx = 0, int ny = 0) {
  Config config = default_config();
  config.shock.amplitude_G = shock_G;
  if (nx > 0) {
    config.grid.nx = nx;
    config.grid.ny = ny;
  }
  const ShockRunResult r = run_shock(shock_case(config), shock_run_options(config));
  const ShockRunSummary& s = r.summary;
  std::printf("%+.0f G: nominal FH %.3f .. %.3f nm (steady %.3f), min FH %.3f nm, air-bearing "
              "force %.3f .. %.3f mN, contact %.3f mN, impact %.3f mN, broke %s, first impact "
              "%.4f ms; %d steps, %d rejected, %.1f s\n",
              shock_G, s.min_nominal_fly_height_m * 1e9, s.max_nominal_fly_height_m * 1e9,
              s.steady_nominal_fly_height_m * 1e9, s.min_fly_height_m * 1e9,
              s.min_air_bearing_force_N * 1e3, s.max_air_bearing_force_N * 1e3,
              s.max_contact_force_N * 1e3, s.max_impact_force_N * 1e3,
              s.air_bearing_broke ? "yes" : "no", s.first_impact_time_s * 1e3,
              s.integration.steps, s.integration.rejected(), s.wall_time_s);
  return r;
}

TEST(DefaultCaseShock, Negative200GCompressesTheBearingWithoutImpact) {
  const ShockRunResult r = run_default(-200.0);
  ASSERT_TRUE(r.completed) << r.message;
  const ShockRunSummary& s = r.summary;
  const double steady_force = r.steady.loads.force_N;
  EXPECT_LT(s.min_nominal_fly_height_m, s.steady_nominal_fly_height_m - 2e-9);
  EXPECT_GT(s.min_fly_height_m, 0.0);
  EXPECT_GT(s.max_air_bearing_force_N, 1.2 * steady_force);  // compressed
  EXPECT_EQ(s.max_impact_force_N, 0.0);
  EXPECT_TRUE(std::isnan(s.first_impact_time_s));
  EXPECT_FALSE(s.air_bearing_broke);
}

TEST(DefaultCaseShock, Positive200GUnloadsTheBearingWithoutBreakingIt) {
  const ShockRunResult r = run_default(200.0);
  ASSERT_TRUE(r.completed) << r.message;
  const ShockRunSummary& s = r.summary;
  const double steady_force = r.steady.loads.force_N;
  EXPECT_GT(s.max_nominal_fly_height_m, s.steady_nominal_fly_height_m + 2e-9);
  EXPECT_LT(s.min_air_bearing_force_N, 0.8 * steady_force);  // pulled away: force drops
  EXPECT_FALSE(s.air_bearing_broke);
  EXPECT_EQ(s.max_impact_force_N, 0.0);
  EXPECT_EQ(s.max_contact_force_N, 0.0);
}

TEST(DefaultCaseShock, Positive550GBreaksTheBearingLiftsOffAndSlapsBack) {
  const ShockRunResult r = run_default(550.0, 64, 56);
  ASSERT_TRUE(r.completed) << r.message;
  const ShockRunSummary& s = r.summary;
  EXPECT_LT(s.min_air_bearing_force_N, 0.0);  // the bearing in tension before it breaks
  ASSERT_TRUE(s.air_bearing_broke);
  EXPECT_GT(s.max_nominal_fly_height_m, 1e-6);  // lift-off to micrometres
  // Head slap: an impact after the break.
  bool slap = false;
  for (const ShockHistoryRow& row : r.history)
    if (row.time_s > s.break_time_s && row.impact_force_N > 0.0) slap = true;
  EXPECT_TRUE(slap);
  EXPECT_GT(s.max_impact_force_N, 0.0);
  // Wherever the slider is more than 1 nm inside the disk, the contact carries it; the
  // elastic-plastic pressure never exceeds the hardness; the largest penetration is reported.
  const double hardness = contact_params(default_config()).hardness_Pa;
  for (const ShockHistoryRow& row : r.history) {
    if (row.min_fly_height_m < -1e-9) {
      EXPECT_GT(row.impact_force_N, 0.0) << "at " << row.time_s << " s";
      EXPECT_GT(row.contact_area_m2, 0.0) << "at " << row.time_s << " s";
    }
    EXPECT_LE(row.max_contact_pressure_Pa, hardness);
  }
  EXPECT_GT(s.max_penetration_m, 0.0);
  EXPECT_FALSE(std::isnan(s.max_penetration_time_s));
  // The impacts (solvers/analysis/impacts.hpp): in time order, each onset before its peak and
  // release; the slap after the break among them, an onset after the break landed on by the
  // integrator (a landing's attempts may run out on a glancing one); and the largest impact
  // force is the largest row's or, at the peak's vertex, a little above it.
  ASSERT_FALSE(s.impacts.empty());
  bool slap_impact = false, landed_after_break = false;
  double largest_peak = 0.0, previous_end = -1.0;
  for (const Impact& i : s.impacts) {
    EXPECT_GT(i.start_time_s, previous_end);
    EXPECT_LE(i.start_time_s, i.peak_time_s);
    if (!i.ongoing) {
      EXPECT_LE(i.peak_time_s, i.end_time_s);
    }
    EXPECT_GE(i.impulse_N_s, 0.0);
    previous_end = i.ongoing ? INFINITY : i.end_time_s;
    largest_peak = std::max(largest_peak, i.peak_force_N);
    if (i.start_time_s > s.break_time_s && i.peak_force_N > 0.0) {
      slap_impact = true;
      landed_after_break = landed_after_break || i.landed_on_onset;
    }
  }
  EXPECT_TRUE(slap_impact);
  EXPECT_TRUE(landed_after_break);
  EXPECT_GE(largest_peak, s.max_impact_force_N);
  EXPECT_GE(s.integration.event_landings, 1);
}

}  // namespace
}  // namespace opshock
