# Generic numerics: linear solvers (UMFPACK, CHOLMOD, the bordered elimination, GMRES), the one
# Newton solver, step solvers (monolithic, partitioned over subsystem views), the BDF2 integrator and
# the generalized eigen solve. They know the core interfaces only: this target links core alone.
add_library(opshock_solvers
  linear_solver.cpp
  umfpack_solver.cpp
  memory_limit.cpp
  cholmod_solver.cpp
  bordered_solver.cpp
  gmres.cpp
  newton_solver.cpp
  subsystem_view.cpp
  partitioned_step_solver.cpp
  bdf2_integrator.cpp
  generalized_eigen.cpp
)
add_library(opshock::solvers ALIAS opshock_solvers)
target_link_libraries(opshock_solvers
  PUBLIC opshock::core
  PRIVATE opshock::build_flags OpshockSuiteSparse::umfpack OpshockSuiteSparse::cholmod)

add_subdirectory(analysis)
add_subdirectory(inverse)
