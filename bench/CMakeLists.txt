add_executable(bench_linear_solvers bench_linear_solvers.cpp benchmark_main.cpp)
target_link_libraries(bench_linear_solvers PRIVATE opshock::solvers opshock::core
                      opshock::heap_reuse opshock::build_flags benchmark::benchmark)

add_executable(bench_steady_flying bench_steady_flying.cpp benchmark_main.cpp)
target_link_libraries(bench_steady_flying PRIVATE opshock::analysis opshock::core
                      opshock::heap_reuse opshock::build_flags benchmark::benchmark)

add_executable(bench_shock_run bench_shock_run.cpp benchmark_main.cpp)
target_link_libraries(bench_shock_run PRIVATE opshock::analysis opshock::core
                      opshock::heap_reuse opshock::build_flags benchmark::benchmark)

# Monolithic vs partitioned coupling on the default run (prints its table; the whole 3 ms
# partitioned takes hours, --duration-s shortens it).
add_executable(bench_coupling bench_coupling.cpp)
target_link_libraries(bench_coupling PRIVATE opshock::analysis opshock::core opshock::heap_reuse
                      opshock::build_flags)

