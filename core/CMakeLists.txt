add_library(opshock_core
  csc_matrix.cpp
  sparsity_pattern.cpp
  nonlinear_system.cpp
  transient_system.cpp
  quadratic_interpolation.cpp
  jacobian_check.cpp
  polygon.cpp
  number_format.cpp
  config_enums.cpp
  config_error.cpp
  config_schema.cpp
  config.cpp
  config_reader.cpp
  input_file.cpp
  rail_file.cpp
  config_writer.cpp
  config_validation.cpp
  output.cpp
  slip_model.cpp
  state_layout.cpp
  modal_basis.cpp
  tensor_grid.cpp
  quadrature.cpp
  amplitude_spectrum.cpp
  thread_count.cpp
)
add_library(opshock::core ALIAS opshock_core)
target_include_directories(opshock_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(opshock_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE opshock::build_flags tomlplusplus::tomlplusplus PkgConfig::FFTW3)
