// The Newton steps of the default operational-shock run (default_config(): 128 x 112 cells,
// +200 G, 0.5 ms half-sine) solved directly with a fresh LU every iteration
// (solver.linear_iteration = "direct", the old path) against GMRES on the current Jacobian
// preconditioned by an LU kept over iterations and steps ("krylov"), over windows of the run
// from its start: 0.3 ms (the first part of the pulse) and 1 ms (the whole pulse and the first
// half millisecond after it). Each run includes the same steady flying solve (direct in both).
// Counters: accepted and rejected steps, Newton iterations, factorizations and linear solves
// per step, the wall time per step. Run: bench_linear_iteration --benchmark_counters_tabular=true
// and compare the two paths within one run (the machine's load changes between runs).

#include "core/config.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/shock_run.hpp"

#include <benchmark/benchmark.h>

#include <string>

namespace opshock {
namespace {

void BM_ShockRunByLinearIteration(benchmark::State& state) {
  Config config = default_config();
  config.shock.duration_s = static_cast<double>(state.range(0)) * 1e-6;
  config.solver.linear_iteration = static_cast<LinearIteration>(state.range(1));
  state.SetLabel(to_string(config.solver.linear_iteration));
  ShockRunResult result;
  for (auto _ : state) {
    result = run_shock(shock_case(config), shock_run_options(config));
    benchmark::DoNotOptimize(result.history.data());
  }
  if (!result.completed) state.SkipWithError(result.message.c_str());
  const Bdf2Summary& s = result.summary.integration;
  const double steps = std::max(1, s.steps);
  state.counters["steps"] = s.steps;
  state.counters["rejected"] = s.rejected();
  state.counters["newton/step"] = s.newton_iterations / steps;
  state.counters["factor/step"] = s.factorizations / steps;
  state.counters["solves/step"] = s.linear_solves / steps;
  state.counters["s/step"] = result.summary.wall_time_s / steps;
  state.counters["max_fh_nm"] = result.summary.max_nominal_fly_height_m * 1e9;
}
BENCHMARK(BM_ShockRunByLinearIteration)
    ->ArgNames({"window_us", "krylov"})
    ->ArgsProduct({{300, 1000},
                   {static_cast<long>(LinearIteration::kDirect),
                    static_cast<long>(LinearIteration::kKrylov)}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace opshock

BENCHMARK_MAIN();
