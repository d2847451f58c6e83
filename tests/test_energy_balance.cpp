// The shock run's energy balance (solvers/analysis/energy_balance.hpp): the structures' energy
// against the works of the shock, the air bearing, the head-disk and the suspension contacts
// and the modal damping closes within the bound derived from the trapezoidal rule's and BDF2's
// local errors, through a moderate shock and through a slap; computed with a mis-signed term
// it misses the bound by far.

#include "core/config.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/energy_balance.hpp"
#include "solvers/analysis/shock_run.hpp"
#include "support/shock_case.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

namespace opshock {
namespace {

void print_balance(const char* name, const ShockRunResult& run) {
  const ShockRunSummary& s = run.summary;
  const EnergyTerms& e = run.history.back().energy;
  std::printf("%s: %d steps; largest term %s %.4e J; residual max %.4e J (%.3e of it), "
              "bound at the end %.4e J (%.3e)\n",
              name, s.integration.steps, s.energy_largest_term.c_str(), s.energy_largest_term_J,
              s.energy_residual_max_J, s.energy_residual_max_relative(),
              s.energy_residual_bound_J, s.energy_residual_bound_relative());
  std::printf("  at the end: kinetic %.4e, strain %.4e, shock %.4e, air bearing %.4e, contact "
              "%.4e, suspension contacts %.4e, damping %.4e, residual %.4e J\n",
              e.kinetic_J, e.strain_J, e.work_shock_J, e.work_air_bearing_J, e.work_contact_J,
              e.work_suspension_contacts_J, e.dissipated_damping_J, e.residual_J);
}

// Every row's residual within its bound (the bound grows with the steps, so each row's).
void expect_closes(const std::vector<ShockHistoryRow>& history) {
  int outside = 0;
  for (const ShockHistoryRow& r : history)
    if (!(std::abs(r.energy.residual_J) <= r.energy.residual_bound_J)) ++outside;
  EXPECT_EQ(outside, 0) << "rows whose residual exceeds its bound";
}

// The balance with a term mis-signed misses the bound at the end by at least this multiple
// (the end: early rows' bounds are at the rounding level, where any change would miss them).
constexpr double kMutationMargin = 3.0;

double end_over_bound(const std::vector<ShockHistoryRow>& history,
                      const std::function<double(const EnergyTerms&)>& residual) {
  const EnergyTerms& e = history.back().energy;
  return std::abs(residual(e)) / e.residual_bound_J;
}

class EnergyBalanceRun : public ::testing::Test {
 protected:
  // +200 G on 32 x 28 cells, through 0.4 ms of the pulse.
  static void SetUpTestSuite() {
    Config config = test_support::small_shock_case(32, 28);
    config.shock.amplitude_G = 200.0;
    config.shock.duration_s = 0.4e-3;
    run_ = new ShockRunResult(run_shock(shock_case(config), shock_run_options(config)));
  }
  static void TearDownTestSuite() {
    delete run_;
    run_ = nullptr;
  }
  static ShockRunResult* run_;
};
ShockRunResult* EnergyBalanceRun::run_ = nullptr;

TEST_F(EnergyBalanceRun, ClosesWithinTheDerivedBound) {
  ASSERT_TRUE(run_->completed) << run_->message;
  print_balance("+200 G, 32 x 28, 0.4 ms", *run_);
  ASSERT_GT(run_->summary.energy_largest_term_J, 0.0);
  EXPECT_EQ(run_->history.front().energy.residual_J, 0.0);
  expect_closes(run_->history);
}

// The shock's work and the modal damping's dissipation mis-signed (W -> -W: the residual
// grows by 2 W; D -> -D: it falls by 2 D).
TEST_F(EnergyBalanceRun, MisSignedTermsMissTheBound) {
  ASSERT_TRUE(run_->completed) << run_->message;
  const double shock = end_over_bound(run_->history, [](const EnergyTerms& e) {
    return e.residual_J + 2.0 * e.work_shock_J;
  });
  const double damping = end_over_bound(run_->history, [](const EnergyTerms& e) {
    return e.residual_J - 2.0 * e.dissipated_damping_J;
  });
  std::printf("|residual| / bound at the end, mis-signed: shock work %.1f, damping %.1f\n",
              shock, damping);
  EXPECT_GT(shock, kMutationMargin);
  EXPECT_GT(damping, kMutationMargin);
}

}  // namespace
}  // namespace opshock
