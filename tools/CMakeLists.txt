# Process-wide malloc tuning (heap_reuse.hpp): the command and the benchmarks link it, the
# libraries do not.
add_library(opshock_heap_reuse STATIC heap_reuse.cpp)
add_library(opshock::heap_reuse ALIAS opshock_heap_reuse)
target_include_directories(opshock_heap_reuse PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(opshock_heap_reuse PRIVATE opshock::build_flags)

# The `opshock` command: one file per subcommand, registered in command_line.cpp. Everything but
# main() is the library opshock_frontend, which the Python module (python/) links too, so both
# front ends run the same code.
add_library(opshock_frontend STATIC
  command_line.cpp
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
  impacts_table.cpp
  sweep_command.cpp
  study_command.cpp
  study_points.cpp
  study_runner.cpp
  study_cluster.cpp
  plot.cpp
  convergence_check.cpp
)
# Two unity batches (one per core of a small machine), not one object per file with a
# precompiled header: CLI11 2.1 (Debian 12) is header-only, and each file that uses it compiles
# CLI11's inline functions again at -O3, which a precompiled header does not save (it saves
# their parsing only); the unity build takes about a third of the CPU time (docs/performance.md,
# "Building the opshock command"). The files' local names (in their anonymous namespaces) must
# therefore differ between files.
set_target_properties(opshock_frontend PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 9)
target_link_libraries(opshock_frontend PUBLIC opshock::analysis opshock::inverse
                      opshock::build_flags CLI11::CLI11)

add_executable(opshock opshock_main.cpp)
# What `opshock --version` reports; the commit is read at configure time, and CMake
# reconfigures when HEAD moves (cmake/OpshockGitCommit.cmake).
include(OpshockGitCommit)
target_compile_definitions(opshock PRIVATE OPSHOCK_VERSION="${PROJECT_VERSION}"
                           OPSHOCK_GIT_COMMIT="${OPSHOCK_GIT_COMMIT}"
                           OPSHOCK_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(opshock PRIVATE opshock_frontend opshock::heap_reuse)

# MPI (Debian: libopenmpi-dev) for studies over the ranks of mpirun/srun; on when CMake finds it.
if(OPSHOCK_WITH_MPI)
  target_link_libraries(opshock_frontend PUBLIC MPI::MPI_CXX)
  target_compile_definitions(opshock_frontend PRIVATE OPSHOCK_WITH_MPI)
  target_compile_definitions(opshock PRIVATE OPSHOCK_WITH_MPI)
endif()

add_subdirectory(python)
