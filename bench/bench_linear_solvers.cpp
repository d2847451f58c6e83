// Symbolic analysis, numeric factorization and solve of UMFPACK and CHOLMOD timed apart, on
// 2-D 5-point and 9-point stencil matrices from 64x64 to 512x512 grid points.
// Run: bench_linear_solvers --benchmark_filter=... ; compare times within one run only.

#include "core/sparsity_pattern.hpp"
#include "solvers/linear_solver.hpp"

#include <benchmark/benchmark.h>

#include <stdexcept>

namespace opshock {
namespace {

// SPD stencil matrix on an m x m grid: 5-point Laplacian, or the 9-point (Mehrstellen)
// Laplacian, plus a small diagonal shift. Symmetric, so both backends can take it.
CscMatrix stencil_matrix(int m, int points) {
  const int n = m * m;
  SparsityPatternBuilder b(n, n);
  auto for_each = [&](auto&& f) {
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            if (points == 5 && di != 0 && dj != 0) continue;
            const int ii = i + di, jj = j + dj;
            if (ii < 0 || ii >= m || jj < 0 || jj >= m) continue;
            const double v = (di == 0 && dj == 0) ? (points == 5 ? 4.01 : 20.01 / 6.0)
                             : (di != 0 && dj != 0) ? -1.0 / 6.0
                                                    : (points == 5 ? -1.0 : -4.0 / 6.0);
            f(j * m + i, jj * m + ii, v);
          }
  };
  for_each([&](int r, int c, double) { b.add(r, c); });
  CscMatrix a = b.build();
  for_each([&](int r, int c, double v) { a.values[a.slot(r, c)] = v; });
  return a;
}

void check(FactorizationStatus s, SparseLinearSolver& solver) {
  if (s != FactorizationStatus::kSuccess) throw std::runtime_error(solver.last_error());
}

// range(0): grid side m; range(1): stencil points (5 or 9); range(2): backend.
void BM_Analysis(benchmark::State& state) {
  const CscMatrix a = stencil_matrix(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const auto type = static_cast<LinearSolverKind>(state.range(2));
  for (auto _ : state) {
    // A fresh solver per iteration forces a new analysis; the first factorization is part of
    // it and subtracted below through the solver's own timers.
    auto solver = make_linear_solver(type);
    check(solver->factorize(a), *solver);
    state.SetIterationTime(solver->stats().analysis_time_s);
  }
  state.counters["nnz"] = a.nnz();
  state.SetLabel(to_string(type));
}

void BM_Factorization(benchmark::State& state) {
  CscMatrix a = stencil_matrix(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const auto type = static_cast<LinearSolverKind>(state.range(2));
  auto solver = make_linear_solver(type);
  check(solver->factorize(a), *solver);  // analysis outside the timed loop
  for (auto _ : state) {
    const double before = solver->stats().factorization_time_s;
    check(solver->factorize(a), *solver);
    state.SetIterationTime(solver->stats().factorization_time_s - before);
  }
  if (solver->stats().analyses != 1) state.SkipWithError("symbolic analysis was not reused");
  state.counters["nnz"] = a.nnz();
  state.SetLabel(to_string(type));
}

void BM_Solve(benchmark::State& state) {
  const CscMatrix a = stencil_matrix(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const auto type = static_cast<LinearSolverKind>(state.range(2));
  auto solver = make_linear_solver(type);
  check(solver->factorize(a), *solver);
  const Eigen::VectorXd rhs = Eigen::VectorXd::Ones(a.rows);
  Eigen::VectorXd x;
  for (auto _ : state) {
    if (!solver->solve(rhs, x)) state.SkipWithError(solver->last_error().c_str());
    benchmark::DoNotOptimize(x.data());
  }
  if ((a.multiply(x) - rhs).lpNorm<Eigen::Infinity>() > 1e-8)
    state.SkipWithError("solve residual too large");
  state.counters["nnz"] = a.nnz();
  state.SetLabel(to_string(type));
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (long m : {64, 128, 256, 512})
    for (long points : {5, 9})
      for (long type : {static_cast<long>(LinearSolverKind::kUmfpack),
                        static_cast<long>(LinearSolverKind::kCholmod)})
        b->Args({m, points, type});
  b->ArgNames({"m", "points", "backend"})->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_Analysis)->Apply(Sizes)->UseManualTime();
BENCHMARK(BM_Factorization)->Apply(Sizes)->UseManualTime();
BENCHMARK(BM_Solve)->Apply(Sizes);

}  // namespace
}  // namespace opshock

// main(): bench/benchmark_main.cpp
