// The main() of the Google Benchmark programs: BENCHMARK_MAIN's, with the heap set up as the
// opshock command sets it (tools/heap_reuse.hpp), so the benchmarks time what users run.

#include "tools/heap_reuse.hpp"

#include <benchmark/benchmark.h>

int main(int argc, char** argv) {
  opshock::keep_freed_heap_memory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
