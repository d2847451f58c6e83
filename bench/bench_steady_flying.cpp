// Steady flying-attitude solve of the embedded default case (default_config()) on square
// grids of 65^2, 129^2 and 257^2 cells, and its two kernels apart at the converged state:
//  - BM_SteadyFlying: solve_flying_attitude from attitude_from_nominal(30 nm, 200 urad, 0)
//    (fixed-attitude pre-solve, coupled Newton solve, load continuation if needed, stiffness);
//    counters: Newton iterations, factorizations, the share of the solve's wall time spent in
//    assembly, symbolic analysis, numeric factorization and triangular solves (summed from the
//    NewtonSummary of each Newton solve), the nominal fly height (checked), the Jacobian's
//    nonzeros and the peak RSS;
//  - BM_SteadyEvaluation: one residual + Jacobian evaluation of the flying system;
//  - BM_SteadyFactorization: one numeric factorization of that Jacobian (analysis outside);
//  - BM_BorderedOrdering: the bordered factorization and one block-elimination solve (a
//    GMRES iteration's preconditioner) with UMFPACK's AMD and METIS orderings on the shock
//    run's grids 128 x 112, 256 x 224 and 512 x 448, with the entries of L and U.
// Their ratio per grid is read from one run. The UMFPACK factor size (Lnz, Unz) is not
// exposed by SparseLinearSolver, so memory is the Jacobian's nnz and the resident set size.
// Run: bench_steady_flying --benchmark_counters_tabular=true ; compare times within one run.

#include "core/config.hpp"
#include "core/csc_matrix.hpp"
#include "models/steady_air_bearing_system.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/steady_flying.hpp"
#include "solvers/bordered_solver.hpp"
#include "solvers/linear_solver.hpp"
#include "solvers/umfpack_solver.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>

namespace opshock {
namespace {

// The configuration, model and (once known) converged solution of one grid, built once per
// grid and shared by the benchmarks (set-up stays out of every timed loop).
struct Fixture {
  Config config;
  std::unique_ptr<AirBearingCase> air_bearing;  // ReynoldsModel refers to its slider: no moves
  SteadyOptions options;
  Attitude start;
  std::optional<SteadySolution> solution;
};

Fixture& fixture(int nx, int ny) {
  static std::map<std::pair<int, int>, std::unique_ptr<Fixture>> cache;
  std::unique_ptr<Fixture>& f = cache[{nx, ny}];
  if (!f) {
    f = std::make_unique<Fixture>();
    f->config = default_config();
    f->config.grid.nx = nx;
    f->config.grid.ny = ny;
    validate_config(f->config);
    f->air_bearing = std::make_unique<AirBearingCase>(air_bearing_params(f->config));
    f->options.newton = newton_options(f->config);
    f->start = generic_start_attitude(f->air_bearing->reynolds);
  }
  return *f;
}

// Empty when the solution is acceptable, else why not.
std::string check_solution(const SteadySolution& s) {
  if (!s.converged) return "flying solve did not converge: " + s.message;
  const double fh_nm = s.nominal_fly_height_m * 1e9;
  if (!(fh_nm >= 5.0 && fh_nm <= 20.0))
    return "nominal fly height " + std::to_string(fh_nm) + " nm outside 5..20 nm";
  return {};
}

// The converged solution of a grid: the one BM_SteadyFlying left, or solved here (untimed)
// when that benchmark was filtered out.
const SteadySolution* converged_solution(Fixture& f, benchmark::State& state) {
  if (!f.solution) {
    f.solution = solve_flying_attitude(f.air_bearing->reynolds,
                                       suspension_statics(f.config), f.start, f.options);
  }
  const std::string problem = check_solution(*f.solution);
  if (!problem.empty()) {
    state.SkipWithError(problem.c_str());
    return nullptr;
  }
  return &*f.solution;
}

// The flying-mode state vector [pressures; z, pitch, roll] of a solution.
Eigen::VectorXd flying_state(const SteadySolution& s) {
  const auto n = s.pressure.size();
  Eigen::VectorXd x(n + 3);
  x.head(n) = s.pressure;
  x.tail(3) << s.attitude.z_m, s.attitude.pitch_rad, s.attitude.roll_rad;
  return x;
}

// Resident set size fields of /proc/self/status (kB), -1 if unreadable.
double status_kB(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.compare(0, key.size() + 1, key + ":") == 0) return std::stod(line.substr(key.size() + 1));
  return -1.0;
}

// Resets VmHWM to the current RSS (Linux >= 4.0, "5" > /proc/self/clear_refs). Returns false
// when not possible; VmHWM is then the cumulative peak of the whole process so far.
bool reset_peak_rss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

void BM_SteadyFlying(benchmark::State& state) {
  Fixture& f = fixture(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const ReynoldsModel& reynolds = f.air_bearing->reynolds;
  const SuspensionStatics suspension = suspension_statics(f.config);
  int jacobian_nnz = 0;
  {
    SteadyAirBearingSystem system(reynolds, AttitudeMode::kFlying, f.start, suspension);
    jacobian_nnz = build_jacobian_pattern(system).nnz();
  }

  const bool peak_reset = reset_peak_rss();
  const double rss_before_kB = status_kB("VmRSS");
  double assembly = 0.0, analysis = 0.0, factorization = 0.0, solve = 0.0, newton_total = 0.0;
  double wall = 0.0;
  SteadySolution s;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    s = solve_flying_attitude(reynolds, suspension, f.start, f.options);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(s.pressure.data());
    for (const NewtonSummary& n : s.solves) {
      assembly += n.assembly_time_s;
      analysis += n.analysis_time_s;
      factorization += n.factorization_time_s;
      solve += n.solve_time_s;
      newton_total += n.total_time_s;
    }
  }
  const double peak_kB = status_kB("VmHWM");

  const std::string problem = check_solution(s);
  if (!problem.empty()) {
    state.SkipWithError(problem.c_str());
    return;
  }
  f.solution = s;

  state.counters["cells"] = reynolds.cells();
  state.counters["newton_iters"] = s.newton_iterations;
  state.counters["factorizations"] = s.factorizations;
  state.counters["newton_solves"] = static_cast<double>(s.solves.size());
  state.counters["cont_stages"] = s.continuation_stages;
  // Shares of the wall time of solve_flying_attitude, from the parts the Newton solves time
  // (summed over s.solves). other_share is the rest: line-search vector work and norms, the
  // pattern building of each Newton solver, and the stiffness at the solution (one more
  // factorization and three solves that no NewtonSummary counts).
  if (wall > 0.0) {
    state.counters["assembly_share"] = assembly / wall;
    state.counters["analysis_share"] = analysis / wall;
    state.counters["factor_share"] = factorization / wall;
    state.counters["trisolve_share"] = solve / wall;
    state.counters["other_share"] = 1.0 - (assembly + analysis + factorization + solve) / wall;
    // The Newton solves' own total_time_s over the wall time (omitted while it reads zero).
    if (newton_total > 0.0) state.counters["newton_share"] = newton_total / wall;
  }
  state.counters["fly_height_nm"] = s.nominal_fly_height_m * 1e9;
  state.counters["jacobian_nnz"] = jacobian_nnz;
  // Peak RSS of the process during the timed solves. With the peak reset it is this
  // benchmark's own peak, and peak_rss_growth_MB its growth over the RSS before the loop (freed
  // heap the allocator kept from earlier benchmarks can hide part of the growth); without the
  // reset VmHWM is cumulative over the whole process and no growth is reported.
  state.counters["peak_rss_MB"] = peak_kB / 1024.0;
  if (peak_reset && peak_kB >= 0.0 && rss_before_kB >= 0.0)
    state.counters["peak_rss_growth_MB"] = (peak_kB - rss_before_kB) / 1024.0;
  std::string label = peak_reset ? "peak RSS of this benchmark" : "peak RSS cumulative";
  if (newton_total <= 0.0 && s.newton_iterations > 0) label += "; NewtonSummary total_time_s = 0";
  state.SetLabel(label);
}

// The flying system at a converged solution with its Jacobian pattern, state and residual
// (evaluated once).
struct FlyingJacobian {
  SteadyAirBearingSystem system;
  CscMatrix jacobian;
  Eigen::VectorXd x;
  Eigen::VectorXd residual;
  FlyingJacobian(Fixture& f, const SteadySolution& s)
      : system(f.air_bearing->reynolds, AttitudeMode::kFlying, s.attitude,
               suspension_statics(f.config)),
        jacobian(build_jacobian_pattern(system)),
        x(flying_state(s)),
        residual(system.size()) {
    system.evaluate(x, residual, &jacobian);
  }
};

void BM_SteadyEvaluation(benchmark::State& state) {
  Fixture& f = fixture(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const SteadySolution* s = converged_solution(f, state);
  if (!s) return;
  FlyingJacobian fj(f, *s);
  SteadyAirBearingSystem& system = fj.system;
  CscMatrix& jacobian = fj.jacobian;
  const Eigen::VectorXd& x = fj.x;
  Eigen::VectorXd& residual = fj.residual;
  const bool with_jacobian = state.range(2) != 0;
  for (auto _ : state) {
    system.evaluate(x, residual, with_jacobian ? &jacobian : nullptr);
    benchmark::DoNotOptimize(residual.data());
    benchmark::DoNotOptimize(jacobian.values.data());
    benchmark::ClobberMemory();
  }
  // At the converged state the scaled residual is near zero and the Jacobian finite.
  const double scaled =
      (residual.array() / system.residual_scale().array()).abs().maxCoeff();
  bool finite = residual.allFinite();
  for (double v : jacobian.values) finite = finite && std::isfinite(v);
  if (!finite) state.SkipWithError("non-finite residual or Jacobian");
  else if (!(scaled < 1e-4)) state.SkipWithError("residual at the converged state too large");
  state.counters["cells"] = f.air_bearing->reynolds.cells();
  state.counters["jacobian_nnz"] = jacobian.nnz();
  state.counters["scaled_residual"] = scaled;
}

void BM_SteadyFactorization(benchmark::State& state) {
  Fixture& f = fixture(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const SteadySolution* s = converged_solution(f, state);
  if (!s) return;
  FlyingJacobian fj(f, *s);
  SteadyAirBearingSystem& system = fj.system;
  CscMatrix& jacobian = fj.jacobian;
  const Eigen::VectorXd& residual = fj.residual;

  // range(2) = 1: as the Newton solver does it, the attitude eliminated as a dense border;
  // 0: UMFPACK on the whole matrix, whose dense border rows and columns fill the factors.
  const int border = state.range(2) ? system.dense_border_size() : 0;
  auto solver = make_linear_solver(f.options.newton.linear_solver, border);
  if (solver->factorize(jacobian) != FactorizationStatus::kSuccess) {  // analysis, untimed
    state.SkipWithError(solver->last_error().c_str());
    return;
  }
  for (auto _ : state) {
    const double before = solver->stats().factorization_time_s;
    if (solver->factorize(jacobian) != FactorizationStatus::kSuccess) {
      state.SkipWithError(solver->last_error().c_str());
      return;
    }
    state.SetIterationTime(solver->stats().factorization_time_s - before);
  }
  if (solver->stats().analyses != 1) {
    state.SkipWithError("symbolic analysis was not reused");
    return;
  }
  // The factorization is checked by one Newton step's linear solve.
  Eigen::VectorXd dx;
  if (!solver->solve(-residual, dx)) {
    state.SkipWithError(solver->last_error().c_str());
    return;
  }
  const double misfit = (jacobian.multiply(dx) + residual).lpNorm<Eigen::Infinity>();
  if (!(misfit <= 1e-8 * (1.0 + residual.lpNorm<Eigen::Infinity>())))
    state.SkipWithError("linear solve residual too large");
  state.counters["cells"] = f.air_bearing->reynolds.cells();
  state.counters["jacobian_nnz"] = jacobian.nnz();
  state.counters["analysis_ms"] = 1e3 * solver->stats().analysis_time_s;
  state.SetLabel(to_string(solver->type()) + (border ? ", bordered" : ", whole matrix"));
}

// range(2): 0 AMD, 1 METIS. Times the numeric factorization (manual time)
// and, apart, the block-elimination solve as GMRES applies it (precondition_ms); the symbolic
// analysis (analysis_ms) outside the loop.
void BM_BorderedOrdering(benchmark::State& state) {
  Fixture& f = fixture(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const SteadySolution* s = converged_solution(f, state);
  if (!s) return;
  FlyingJacobian fj(f, *s);
  const UmfpackOrdering ordering =
      state.range(2) != 0 ? UmfpackOrdering::kMetis : UmfpackOrdering::kAmd;
  auto inner = std::make_unique<UmfpackSolver>(ordering);
  const UmfpackSolver& umfpack = *inner;
  BorderedSolver solver(std::move(inner), fj.system.dense_border_size());
  if (solver.factorize(fj.jacobian) != FactorizationStatus::kSuccess) {  // analysis, untimed
    state.SkipWithError(solver.last_error().c_str());
    return;
  }
  for (auto _ : state) {
    const double before = solver.stats().factorization_time_s;
    if (solver.factorize(fj.jacobian) != FactorizationStatus::kSuccess) {
      state.SkipWithError(solver.last_error().c_str());
      return;
    }
    state.SetIterationTime(solver.stats().factorization_time_s - before);
  }
  constexpr int kSolves = 20;
  Eigen::VectorXd dx;
  const double solve_before = solver.stats().solve_time_s;
  for (int k = 0; k < kSolves; ++k)
    if (!solver.precondition(-fj.residual, dx)) {
      state.SkipWithError(solver.last_error().c_str());
      return;
    }
  const double solve_s = (solver.stats().solve_time_s - solve_before) / kSolves;
  // One Newton step's linear solve (with the refinement) checks the factorization.
  if (!solver.solve(-fj.residual, dx)) {
    state.SkipWithError(solver.last_error().c_str());
    return;
  }
  const double misfit = (fj.jacobian.multiply(dx) + fj.residual).lpNorm<Eigen::Infinity>();
  if (!(misfit <= 1e-8 * (1.0 + fj.residual.lpNorm<Eigen::Infinity>())))
    state.SkipWithError("linear solve residual too large");
  state.counters["cells"] = f.air_bearing->reynolds.cells();
  state.counters["lu_entries"] = umfpack.factor_entries();
  state.counters["analysis_ms"] = 1e3 * solver.stats().analysis_time_s;
  state.counters["precondition_ms"] = 1e3 * solve_s;
  state.SetLabel(ordering == UmfpackOrdering::kMetis ? "METIS" : "AMD");
}

// Full solves: a fixed, small number of iterations per grid (Iterations() holds for a whole
// registration, hence one per grid) so the program runs in minutes on 2 cores.
BENCHMARK(BM_SteadyFlying)->Args({65, 65})->Iterations(5)->ArgNames({"nx", "ny"})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SteadyFlying)->Args({129, 129})->Iterations(2)->ArgNames({"nx", "ny"})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SteadyFlying)->Args({257, 257})->Iterations(1)->ArgNames({"nx", "ny"})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
// One evaluation of the residual with its Jacobian (jacobian:1) and of the residual alone, as
// Newton's line search evaluates it (jacobian:0).
void GridsAndJacobian(benchmark::internal::Benchmark* b) {
  for (long m : {65, 129, 257})
    for (long with_jacobian : {1, 0}) b->Args({m, m, with_jacobian});
  b->ArgNames({"nx", "ny", "jacobian"})->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_SteadyEvaluation)->Apply(GridsAndJacobian)->UseRealTime();
void GridsAndBorder(benchmark::internal::Benchmark* b) {
  for (long m : {65, 129, 257})
    for (long bordered : {0, 1}) b->Args({m, m, bordered});
  b->ArgNames({"nx", "ny", "bordered"})->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_SteadyFactorization)->Apply(GridsAndBorder)->UseManualTime();
void ShockGridsAndOrderings(benchmark::internal::Benchmark* b) {
  for (long m : {128, 256, 512})
    for (long ordering : {0, 1}) b->Args({m, m * 7 / 8, ordering});
  b->ArgNames({"nx", "ny", "metis"})->Unit(benchmark::kMillisecond)->Iterations(3);
}
BENCHMARK(BM_BorderedOrdering)->Apply(ShockGridsAndOrderings)->UseManualTime();

}  // namespace
}  // namespace opshock

// main(): bench/benchmark_main.cpp
