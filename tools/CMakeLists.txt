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
target_compile_definitions(opshock PRIVATE OPSHOCK_VERSION="${PROJECT_VERSION}")
target_link_libraries(opshock PRIVATE opshock_analysis opshock_inverse
                      opshock_build_flags CLI11::CLI11)

# MPI (Debian: libopenmpi-dev) for studies over the ranks of mpirun/srun; on when CMake finds it.
if(OPSHOCK_WITH_MPI)
  target_link_libraries(opshock PRIVATE MPI::MPI_CXX)
  target_compile_definitions(opshock PRIVATE OPSHOCK_WITH_MPI)
endif()
