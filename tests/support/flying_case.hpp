#pragma once
// Helpers of the flying-attitude tests (test_flying_attitude*.cpp): the default case on a
// chosen grid, its solver options, the generic start, and the observed order of convergence
// of a quantity computed on three grids each refined twice over.

#include "core/config.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/steady_flying.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

namespace opshock::test_support {

inline constexpr double kGramForce_N = 9.80665e-3;  // 1 gf

// The embedded default case with grid.nx x grid.ny cells.
inline Config default_case_on_grid(int nx, int ny) {
  Config c = default_config();
  c.grid.nx = nx;
  c.grid.ny = ny;
  return c;
}

// Wall-clock seconds since `start`.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A flying solve of `config` from the generic start, timed.
struct FlyingRun {
  SteadySolution solution;
  double seconds = 0.0;
};
inline FlyingRun fly(const Config& config) {
  const auto t0 = std::chrono::steady_clock::now();
  const AirBearingCase c(air_bearing_params(config));
  FlyingRun run;
  run.solution = solve_flying_attitude(c.reynolds, suspension_statics(config),
                                       generic_start_attitude(c.reynolds), steady_options(config));
  run.seconds = seconds_since(t0);
  return run;
}

// The same with the head-disk contact model of `config` ([contact]), as opshock fly runs it.
inline FlyingRun fly_with_contact(const Config& config) {
  const auto t0 = std::chrono::steady_clock::now();
  const AirBearingCase c(air_bearing_params(config));
  const HeadDiskContact contact(contact_params(config), c.reynolds);
  FlyingRun run;
  run.solution = solve_flying_attitude(c.reynolds, suspension_statics(config),
                                       generic_start_attitude(c.reynolds), steady_options(config),
                                       &contact);
  run.seconds = seconds_since(t0);
  return run;
}

// Observed order p = log2(|f1 - f2| / |f2 - f3|) of values on grids refined by 2 each time.
inline double observed_order(double f1, double f2, double f3) {
  return std::log2(std::abs(f1 - f2) / std::abs(f2 - f3));
}

}  // namespace opshock::test_support
