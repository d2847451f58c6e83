add_library(opshock_solvers
  linear_solver.cpp
  umfpack_solver.cpp
  cholmod_solver.cpp
  bordered_solver.cpp
  newton_solver.cpp
  steady_flying.cpp
  solver_setup.cpp
  generalized_eigen.cpp
  suspension_modes.cpp
  modal_response.cpp
  disk_modes.cpp
  modal_structures.cpp
  bdf2_integrator.cpp
  shock_run.cpp
)
target_link_libraries(opshock_solvers
  PUBLIC opshock_core opshock_models
  PRIVATE opshock_build_flags OpshockSuiteSparse::umfpack OpshockSuiteSparse::cholmod)
# The inverse tool: measured modes, the fit objective with exact gradients, and its Ipopt
# problem (solvers/suspension_fit.hpp).
target_sources(opshock_solvers PRIVATE measured_modes.cpp suspension_fit_objective.cpp
               suspension_fit.cpp)
target_link_libraries(opshock_solvers PRIVATE PkgConfig::IPOPT)
# The partitioned coupling scheme of the reference study, kept to be measured against the
# monolithic step: the step-solver interface, subsystem views of one system, the partitioned
# iteration and the shock system's air-bearing / structure split.
target_sources(opshock_solvers PRIVATE subsystem_view.cpp partitioned_step_solver.cpp
               shock_partition.cpp)
