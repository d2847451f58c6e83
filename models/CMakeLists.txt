# Physical models: parameters plus const residual/Jacobian evaluation. No solver includes.
add_library(opshock_models
  annular_plate.cpp
  contact_surface.cpp
  elastic_contact.cpp
  flow_factor.cpp
  frame_beam.cpp
  head_disk_contact.cpp
  modal_import.cpp
  modal_structure.cpp
  reynolds.cpp
  roughness_flow.cpp
  shock_pulse.cpp
  shock_system.cpp
  slider_geometry.cpp
  steady_air_bearing_system.cpp
  suspension.cpp
  suspension_contacts.cpp
)
add_library(opshock::models ALIAS opshock_models)
# std::thread shares the Reynolds evaluation's cells and rows among threads.
find_package(Threads REQUIRED)
target_link_libraries(opshock_models PUBLIC opshock::core PRIVATE opshock::build_flags
                      Threads::Threads)
