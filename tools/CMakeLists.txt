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
  sweep_command.cpp
  study_command.cpp
  study_points.cpp
  study_runner.cpp
  study_cluster.cpp
  plot.cpp
)
# CLI11 2.1 (Debian 12) is header-only and costs each file that includes it about 11 s of
# compilation at -O3; compiled as two unity batches (one per core of a small machine), the
# tool builds in 0.3 of the CPU time (91 s against 305 s, measured in one session). The
# files' local names (in their anonymous namespaces) must therefore differ between files.
set_target_properties(opshock_frontend PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 9)
target_link_libraries(opshock_frontend PUBLIC opshock_analysis opshock_inverse
                      opshock_build_flags CLI11::CLI11)

add_executable(opshock opshock_main.cpp)
target_compile_definitions(opshock PRIVATE OPSHOCK_VERSION="${PROJECT_VERSION}")
target_link_libraries(opshock PRIVATE opshock_frontend)

# MPI (Debian: libopenmpi-dev) for studies over the ranks of mpirun/srun; on when CMake finds it.
if(OPSHOCK_WITH_MPI)
  target_link_libraries(opshock_frontend PUBLIC MPI::MPI_CXX)
  target_compile_definitions(opshock_frontend PRIVATE OPSHOCK_WITH_MPI)
endif()

add_subdirectory(python)
