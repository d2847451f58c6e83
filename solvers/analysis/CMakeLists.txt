# This application's drivers: the configuration's parameters (case_setup, the one place where a
# Config becomes option and parameter structs), steady flying, the modes of the suspension and
# the disk and their modal structures, the exact modal response, the shock run and the
# partitioned scheme's split of its step system,
# the shock run's energy balance. Models and the generic solvers meet here.
add_library(opshock_analysis
  air_bearing_case.cpp
  case_setup.cpp
  steady_flying.cpp
  suspension_modes.cpp
  disk_modes.cpp
  modal_response.cpp
  structure_builders.cpp
  shock_partition.cpp
  shock_run.cpp
  energy_balance.cpp
  impacts.cpp
  history_difference.cpp
)
add_library(opshock::analysis ALIAS opshock_analysis)
target_link_libraries(opshock_analysis
  PUBLIC opshock::solvers opshock::models opshock::core
  PRIVATE opshock::build_flags)
