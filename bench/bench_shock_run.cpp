// Windows of the default operational-shock run (default_config(): 128 x 112 cells, +200 G,
// 0.5 ms half-sine) from its start: 0.1 ms, 0.3 ms (the first part of the pulse) and 1 ms (the
// whole pulse and half a millisecond after it), each with the Newton steps solved directly
// with a fresh LU every iteration (solver.linear_iteration = "direct") and by GMRES on the
// current Jacobian preconditioned by an LU kept over iterations and steps ("krylov", the
// default). Each run includes the steady flying solve that starts it (direct in
// both), which is also timed alone, so the difference is the time stepping. Counters: accepted
// and rejected steps, Newton iterations, factorizations and linear solves per step, unknowns,
// the wall time per step and the largest nominal fly height.
// BM_DefaultRun: the whole default run at +200 G and +600 G, with the default time stepping
// and with the trapezoidal blend's (blend = 1).
// BM_GridCost: the first 1 ms of the +200 G run on 64 x 56 to 512 x 448 cells at 1 and 2
// threads (solver.threads), with the cost per step split into residual and Jacobian assembly,
// factorization and solves (the docs/performance.md table by grid); filter the 512 x 448 runs
// (minutes each) in or out with --benchmark_filter.
// Run: bench_shock_run --benchmark_counters_tabular=true ; compare times within one run (the
// machine's load changes between runs).

#include "core/config.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/shock_run.hpp"
#include "solvers/analysis/steady_flying.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>

namespace opshock {
namespace {

// The shock run of `config`, timed by the benchmark's loop, with the counters both benchmarks
// report (steps, rejected steps, the largest nominal fly height).
ShockRunResult timed_run(benchmark::State& state, const Config& config) {
  ShockRunResult result;
  for (auto _ : state) {
    result = run_shock(shock_case(config), shock_run_options(config));
    benchmark::DoNotOptimize(result.history.data());
  }
  if (!result.completed) state.SkipWithError(result.message.c_str());
  state.counters["steps"] = result.summary.integration.steps;
  state.counters["rejected"] = result.summary.integration.rejected();
  state.counters["max_fh_nm"] = result.summary.max_nominal_fly_height_m * 1e9;
  return result;
}

void BM_ShockRunWindow(benchmark::State& state) {
  Config config = default_config();
  config.shock.duration_s = static_cast<double>(state.range(0)) * 1e-6;
  config.solver.linear_iteration = static_cast<LinearIteration>(state.range(1));
  state.SetLabel(to_string(config.solver.linear_iteration));
  const ShockRunResult result = timed_run(state, config);
  const Bdf2Summary& s = result.summary.integration;
  const double steps = std::max(1, s.steps);
  state.counters["newton/step"] = s.newton_iterations / steps;
  state.counters["factor/step"] = s.factorizations / steps;
  state.counters["solves/step"] = s.linear_solves / steps;
  state.counters["unknowns"] = result.unknowns;
  state.counters["s/step"] = result.summary.wall_time_s / steps;
}
BENCHMARK(BM_ShockRunWindow)
    ->ArgNames({"window_us", "krylov"})
    ->ArgsProduct({{100, 300, 1000},
                   {static_cast<long>(LinearIteration::kDirect),
                    static_cast<long>(LinearIteration::kKrylov)}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The whole default run (3 ms, the default Krylov steps) at +200 G (the bearing holds) and at
// +600 G (it breaks, the slider flies off and slaps back): the runs the performance targets
// name. Counters as above, with the factorizations, GMRES iterations and the peak impact.
// Filter them in or out with --benchmark_filter=BM_DefaultRun (the +600 G run takes minutes).
// blend = 1: the time stepping docs/numerics.md measures against the default at
// the same accuracy: BDF2 blended with the trapezoidal rule at weight 1/2, the local-error
// tolerances doubled.
void BM_DefaultRun(benchmark::State& state) {
  Config config = default_config();
  config.shock.amplitude_G = static_cast<double>(state.range(0));
  if (state.range(1) == 1) {
    config.solver.trapezoidal_weight = 0.5;
    config.solver.time_rtol *= 2.0;
    config.solver.time_atol_m *= 2.0;
  }
  const ShockRunResult result = timed_run(state, config);
  const Bdf2Summary& s = result.summary.integration;
  state.counters["newton"] = s.newton_iterations;
  state.counters["factorizations"] = s.factorizations;
  state.counters["gmres"] = s.krylov_iterations;
  state.counters["impact_mN"] = result.summary.max_impact_force_N * 1e3;
}
BENCHMARK(BM_DefaultRun)
    ->ArgNames({"shock_G", "blend"})
    ->Args({200, 0})
    ->Args({200, 1})
    ->Args({600, 0})
    ->Args({600, 1})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

void BM_GridCost(benchmark::State& state) {
  Config config = default_config();
  config.grid.nx = static_cast<int>(state.range(0));
  config.grid.ny = config.grid.nx * 7 / 8;
  config.shock.duration_s = 1e-3;
  config.solver.threads = static_cast<int>(state.range(1));
  const ShockRunResult result = timed_run(state, config);
  const Bdf2Summary& s = result.summary.integration;
  const double steps = std::max(1, s.steps);
  state.counters["unknowns"] = result.unknowns;
  state.counters["assembly_ms/step"] = 1e3 * s.assembly_time_s / steps;
  state.counters["factor_ms/step"] = 1e3 * s.factorization_time_s / steps;
  state.counters["solve_ms/step"] = 1e3 * s.solve_time_s / steps;
  state.counters["newton_ms/step"] = 1e3 * s.newton_time_s / steps;
  state.counters["gmres/step"] = s.krylov_iterations / steps;
}
BENCHMARK(BM_GridCost)
    ->ArgNames({"nx", "threads"})
    ->ArgsProduct({{64, 128, 256, 512}, {1, 2}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

void BM_SteadyStart(benchmark::State& state) {
  const Config config = default_config();
  const AirBearingCase ab(air_bearing_params(config));
  const SteadyOptions o = steady_options(config);
  for (auto _ : state) {
    const SteadySolution s = solve_flying_attitude(
        ab.reynolds, suspension_statics(config),
        generic_start_attitude(ab.reynolds), o);
    benchmark::DoNotOptimize(s.nominal_fly_height_m);
  }
}
BENCHMARK(BM_SteadyStart)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace opshock

// main(): bench/benchmark_main.cpp
