# The inverse tool (opshock fit): measured modes, the fit objective with exact eigenvalue and
# eigenvector sensitivities, and its Ipopt problem. The only target that links Ipopt.
add_library(opshock_inverse
  measured_modes.cpp
  suspension_fit_objective.cpp
  suspension_fit.cpp
)
add_library(opshock::inverse ALIAS opshock_inverse)
target_link_libraries(opshock_inverse
  PUBLIC opshock::solvers opshock::models opshock::core
  PRIVATE opshock::build_flags PkgConfig::IPOPT)
