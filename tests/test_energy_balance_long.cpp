// The shock run's energy balance (solvers/analysis/energy_balance.hpp) through a slap: +600 G
// on 24 x 20 cells breaks the air bearing and slams the slider back on the disk; from the
// break to the end the residual changes by less than the bound grows, and the balance with
// the head-disk contact's, the air bearing's or the damping's term mis-signed misses that by
// far. A run of about 10 s of CPU: long.

#include "core/config.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/energy_balance.hpp"
#include "solvers/analysis/shock_run.hpp"
#include "support/shock_case.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace opshock {
namespace {

// The mis-signed balance's change over the window misses the bound's growth by at least this.
constexpr double kMutationMargin = 5.0;

TEST(EnergyBalanceSlap, ClosesThroughTheBreakAndTheSlaps) {
  Config config = test_support::small_shock_case(24, 20);
  config.shock.amplitude_G = 600.0;
  config.shock.duration_s = 0.62e-3;
  const ShockRunResult run = run_shock(shock_case(config), shock_run_options(config));
  ASSERT_TRUE(run.completed) << run.message;
  const ShockRunSummary& s = run.summary;
  ASSERT_TRUE(s.air_bearing_broke);
  int outside = 0;
  for (const ShockHistoryRow& r : run.history)
    if (!(std::abs(r.energy.residual_J) <= r.energy.residual_bound_J)) ++outside;
  EXPECT_EQ(outside, 0) << "rows whose residual exceeds its bound";

  // The window from the break to the end.
  const auto from = std::find_if(run.history.begin(), run.history.end(),
                                 [&](const ShockHistoryRow& r) { return r.time_s >= s.break_time_s; });
  ASSERT_NE(from, run.history.end());
  const EnergyTerms& a = from->energy;
  const EnergyTerms& b = run.history.back().energy;
  const double bound = b.residual_bound_J - a.residual_bound_J;
  const double residual = b.residual_J - a.residual_J;
  const double contact = b.work_contact_J - a.work_contact_J;
  const double air = b.work_air_bearing_J - a.work_air_bearing_J;
  const double damping = b.dissipated_damping_J - a.dissipated_damping_J;
  std::printf("+600 G, 24 x 20, %d steps, break at %.4f ms, to 0.62 ms: residual max %.3e of the "
              "largest term (%s), bound at the end %.3e\n",
              s.integration.steps, s.break_time_s * 1e3, s.energy_residual_max_relative(),
              s.energy_largest_term.c_str(), s.energy_residual_bound_relative());
  std::printf("from the break: residual %.4e J, bound %.4e J; contact %.4e, air bearing %.4e, "
              "damping %.4e J\n",
              residual, bound, contact, air, damping);
  ASSERT_GT(s.max_impact_force_N, 0.0);
  EXPECT_LE(std::abs(residual), bound);

  // The head-disk contact's parts sum to its work at every row, to the rounding of the sums (a
  // few ulps of the parts' size per step).
  double worst_J = 0.0, size_J = 0.0;
  for (const ShockHistoryRow& r : run.history) {
    const EnergyTerms& e = r.energy;
    const double parts = e.work_contact_asperity_J + e.work_contact_elastic_J +
                         e.work_contact_plastic_J + e.work_contact_damping_J +
                         e.work_contact_remainder_J;
    worst_J = std::max(worst_J, std::abs(parts - e.work_contact_J));
    size_J = std::max({size_J, std::abs(e.work_contact_asperity_J), std::abs(e.work_contact_elastic_J),
                       std::abs(e.work_contact_plastic_J), std::abs(e.work_contact_damping_J),
                       std::abs(e.work_contact_J)});
  }
  std::printf("contact work at the end %.4e J: asperity %.4e, elastic %.4e, plastic %.4e, "
              "damping %.4e, remainder %.4e; stored U_el %.4e, U_pl %.4e J; parts against the "
              "total: %.3e J at worst\n",
              b.work_contact_J, b.work_contact_asperity_J, b.work_contact_elastic_J,
              b.work_contact_plastic_J, b.work_contact_damping_J, b.work_contact_remainder_J,
              b.contact_elastic_energy_J, b.contact_plastic_energy_J, worst_J);
  EXPECT_LT(b.work_contact_damping_J, 0.0);
  EXPECT_LE(worst_J, 16.0 * std::numeric_limits<double>::epsilon() * size_J *
                         static_cast<double>(run.history.size()));
  // W_contact -> -W_contact, W_air -> -W_air, D -> -D.
  EXPECT_GT(std::abs(residual - 2.0 * contact), kMutationMargin * bound);
  EXPECT_GT(std::abs(residual + 2.0 * air), kMutationMargin * bound);
  EXPECT_GT(std::abs(residual - 2.0 * damping), kMutationMargin * bound);
}

}  // namespace
}  // namespace opshock
