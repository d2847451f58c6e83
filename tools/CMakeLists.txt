# Process-wide malloc tuning (heap_reuse.hpp): the command and the benchmarks link it, the
# libraries do not.
add_library(opshock_heap_reuse STATIC heap_reuse.cpp)
add_library(opshock::heap_reuse ALIAS opshock_heap_reuse)
target_include_directories(opshock_heap_reuse PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(opshock_heap_reuse PRIVATE opshock::build_flags)

# The `opshock` command: one file per subcommand, registered in opshock_main.cpp.
add_executable(opshock
  opshock_main.cpp
  cli_options.cpp
  results_folder.cpp
  print_default_command.cpp
  check_config_command.cpp
  import_rail_command.cpp
  fly_command.cpp
  modes_command.cpp
  structure_command.cpp
  fit_command.cpp
  run_command.cpp
  sweep_command.cpp
  study_command.cpp
  study_points.cpp
  study_runner.cpp
  study_cluster.cpp
  plot.cpp
)
# What `opshock --version` reports, on opshock_main.cpp alone (kept out of the unity batches,
# so a new commit recompiles that one file).
include(OpshockGitCommit)
set_source_files_properties(opshock_main.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON
  COMPILE_DEFINITIONS "OPSHOCK_VERSION=\"${PROJECT_VERSION}\";OPSHOCK_GIT_COMMIT=\"${OPSHOCK_GIT_COMMIT}\";OPSHOCK_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
# Two unity batches (one per core of a small machine), not one object per file with a
# precompiled header: CLI11 2.1 (Debian 12) is header-only, and each file that uses it compiles
# CLI11's inline functions again at -O3, which a precompiled header does not save (it saves
# their parsing only); the unity build takes about a third of the CPU time (docs/performance.md,
# "Building the opshock command"). The files' local names (in their anonymous namespaces) must
# therefore differ between files.
set_target_properties(opshock PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 9)
target_link_libraries(opshock PRIVATE opshock::analysis opshock::inverse opshock::heap_reuse
                      opshock::build_flags CLI11::CLI11)

# MPI (Debian: libopenmpi-dev) for studies over the ranks of mpirun/srun; on when CMake finds it.
if(OPSHOCK_WITH_MPI)
  target_link_libraries(opshock PRIVATE MPI::MPI_CXX)
  target_compile_definitions(opshock PRIVATE OPSHOCK_WITH_MPI)
endif()
