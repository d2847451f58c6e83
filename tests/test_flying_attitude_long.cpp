// The long flying-attitude tests (label "long"): convergence from the generic start over the
// issue's skew x gram-load range (with the head-disk contact, which carries what the air
// bearing cannot above about 2.3 gf), and the grid on which the default case's nominal fly
// height has converged to 0.2 nm.

#include "models/head_disk_contact.hpp"
#include "support/flying_case.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace opshock {
namespace {

using test_support::default_case_on_grid;
using test_support::kGramForce_N;

// From the generic start (30 nm, 200 urad, 0), without hand-tuning, over skew -15..15
// degrees and gram loads 0.5-3 gf, with the head-disk contact model; on 64 x 56 cells. One
// test per skew. The default slider (built to fly 10 nm at 1.5 gf at the 1-inch drive's
// 3.8 m/s) has an air-bearing capacity clear of the disk of about 2.3-2.4 gf with
// Fukui-Kaneko slip: above it the slider settles partly on the asperities.
class FlyingAttitudeBySkew : public ::testing::TestWithParam<double> {};

TEST_P(FlyingAttitudeBySkew, ConvergesFromAGenericStartOverTheGramLoads) {
  const double skew = GetParam();
  const double loads_gf[] = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  std::vector<SteadySolution> runs;
  for (double gf : loads_gf) {
    Config config = default_case_on_grid(64, 56);
    config.operating.skew_deg = skew;
    config.suspension.gram_load_N = gf * kGramForce_N;
    const test_support::FlyingRun run = test_support::fly_with_contact(config);
    const SteadySolution& s = run.solution;
    const double carried = s.loads.force_N + s.contact.total()[0];
    std::printf("skew %6.1f deg, %.1f gf: %s, nominal %.4f nm, min %.4f nm, pitch %.3f urad, "
                "roll %.4f urad, contact %.4e N (%d patches), impact %.3e N, F - W %.3e N, %d "
                "iterations, %d continuation stages, %.2f s\n",
                skew, gf, s.converged ? "converged" : "FAILED", s.nominal_fly_height_m * 1e9,
                s.min_gap.gap_m * 1e9, s.attitude.pitch_rad * 1e6, s.attitude.roll_rad * 1e6,
                s.contact.asperity_force_N, s.contact.patches,
                s.contact.impact_force_N, carried - config.suspension.gram_load_N,
                s.newton_iterations, s.continuation_stages, run.seconds);
    EXPECT_TRUE(s.converged) << gf << " gf: " << s.message;
    // Force balance to the Newton tolerance (the force row is scaled by the gram load): a
    // converged flag must mean this gram load is carried, by air bearing and contact.
    EXPECT_LE(std::abs(carried - config.suspension.gram_load_N),
              config.solver.newton_residual_tolerance * config.suspension.gram_load_N)
        << gf << " gf";
    if (s.contact.max_asperity_pressure_Pa == 0.0) {
      // Clear of the asperities: flying clear of the disk everywhere.
      EXPECT_GT(s.min_gap.gap_m, 0.0) << gf << " gf";
      EXPECT_EQ(s.contact.elements_in_contact, 0) << gf << " gf";
    }
    if (gf <= 1.5) {
      // Up to the default load: clear of the asperities over the whole skew range.
      EXPECT_EQ(s.contact.max_asperity_pressure_Pa, 0.0) << gf << " gf";
    }
    if (gf >= 3.0) {
      // Beyond the capacity: partly on the asperities.
      EXPECT_GT(s.contact.asperity_force_N, 0.0) << gf << " gf";
      EXPECT_LT(s.min_gap.gap_m, config.contact.glide_height_m) << gf << " gf";
    }
    runs.push_back(s);
  }
  for (std::size_t k = 0; k + 1 < runs.size(); ++k) {
    const SteadySolution &lighter = runs[k], &heavier = runs[k + 1];
    const char* what = " gf to the next load";
    // The slider pitches down as the load rises ...
    EXPECT_LT(heavier.attitude.pitch_rad, lighter.attitude.pitch_rad) << loads_gf[k] << what;
    // ... and sinks while it flies clear; once it touches it pivots on the trailing pad's
    // lowest point, which crown and the falling pitch move toward the pad's front (the
    // trailing edge may then rise), and the contact takes ever more load.
    if (heavier.contact.max_asperity_pressure_Pa == 0.0) {
      EXPECT_LT(heavier.nominal_fly_height_m, lighter.nominal_fly_height_m) << loads_gf[k] << what;
    } else {
      EXPECT_GT(heavier.contact.asperity_force_N, lighter.contact.asperity_force_N)
          << loads_gf[k] << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Skew, FlyingAttitudeBySkew, ::testing::Values(-15.0, -7.5, 0.0, 7.5, 15.0),
                         [](const auto& param_info) {
                           // "minus15_0deg", "7_5deg": test names allow [A-Za-z0-9_] only.
                           const double v = param_info.param;
                           const int tenths = static_cast<int>(std::lround(std::abs(v) * 10.0));
                           return std::string(v < 0 ? "minus" : "") + std::to_string(tenths / 10) +
                                  "_" + std::to_string(tenths % 10) + "deg";
                         });

TEST(FlyingAttitudeLong, DefaultGridIsConvergedToAFifthOfANanometre) {
  // The issue: the nominal fly height changes by less than 0.2 nm when the default grid is
  // refined twice over.
  const test_support::FlyingRun coarse = test_support::fly(default_case_on_grid(64, 56));
  const test_support::FlyingRun dflt = test_support::fly(default_config());
  const test_support::FlyingRun fine = test_support::fly(default_case_on_grid(256, 224));
  for (const test_support::FlyingRun* run : {&coarse, &dflt, &fine})
    ASSERT_TRUE(run->solution.converged) << run->solution.message;
  const double fh[3] = {coarse.solution.nominal_fly_height_m, dflt.solution.nominal_fly_height_m,
                        fine.solution.nominal_fly_height_m};
  const double pitch[3] = {coarse.solution.attitude.pitch_rad, dflt.solution.attitude.pitch_rad,
                           fine.solution.attitude.pitch_rad};
  std::printf("nominal fly height 64 x 56: %.5f nm (%.2f s), 128 x 112: %.5f nm (%.2f s), "
              "256 x 224: %.5f nm (%.2f s); differences %.4f, %.4f nm, observed order %.3f\n",
              fh[0] * 1e9, coarse.seconds, fh[1] * 1e9, dflt.seconds, fh[2] * 1e9, fine.seconds,
              (fh[1] - fh[0]) * 1e9, (fh[2] - fh[1]) * 1e9,
              test_support::observed_order(fh[0], fh[1], fh[2]));
  std::printf("pitch %.4f, %.4f, %.4f urad; observed order %.3f\n", pitch[0] * 1e6,
              pitch[1] * 1e6, pitch[2] * 1e6,
              test_support::observed_order(pitch[0], pitch[1], pitch[2]));
  EXPECT_LT(std::abs(fh[2] - fh[1]), 0.2e-9);
}

}  // namespace
}  // namespace opshock
