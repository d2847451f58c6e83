# The Python package `opshock` (docs/python.md): the pure-Python half (opshock/) and the compiled
# module opshock/_opshock, together in this build folder, which PYTHONPATH names. Built for
# Debian's own Python 3 (/usr/bin/python3, the one python3-numpy, python3-pytest and
# python3-pandas are for), not whichever python3 comes first on PATH; -DPython3_EXECUTABLE=...
# picks another. Skipped, with a message, without pybind11 (pybind11-dev) or the Python headers
# (python3-dev), and in a sanitized build (python3 would need the sanitizers' runtime preloaded).
if(OPSHOCK_SANITIZE)
  message(STATUS "opshock: the Python module is not built with OPSHOCK_SANITIZE (${OPSHOCK_SANITIZE})")
  return()
endif()
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
    "The Python 3 the opshock module is built for (default: Debian's)")
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)  # pybind11's configuration looks for a Python itself otherwise, and fails
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "opshock: the Python module is not built: it needs ${Python3_EXECUTABLE} with "
                 "its headers and pybind11 (apt-get install python3-dev pybind11-dev)")
  return()
endif()
message(STATUS "opshock: the Python module is built for ${Python3_EXECUTABLE} "
               "(Python ${Python3_VERSION}); -DPython3_EXECUTABLE=... picks another")

# A shared module: every library it links is position-independent.
set_target_properties(opshock_frontend opshock_analysis opshock_inverse opshock_solvers
                      opshock_models opshock_core opshock_heap_reuse
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/opshock)
# NO_EXTRAS: no link-time optimization (the libraries are not LTO objects; it only slows the link).
pybind11_add_module(_opshock NO_EXTRAS opshock_module.cpp)
target_link_libraries(_opshock PRIVATE opshock_frontend opshock::heap_reuse)
# The `opshock` executable that sweeps' and studies' points run (OPSHOCK_EXECUTABLE overrides).
target_compile_definitions(_opshock PRIVATE OPSHOCK_EXECUTABLE_PATH="$<TARGET_FILE:opshock>"
                           OPSHOCK_VERSION="${PROJECT_VERSION}")
set_target_properties(_opshock PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir}
                      CXX_VISIBILITY_PRESET hidden)

set(python_sources opshock/__init__.py)
set(copied)
foreach(source ${python_sources})
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${source}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${source}
                             ${CMAKE_CURRENT_BINARY_DIR}/${source}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  list(APPEND copied ${CMAKE_CURRENT_BINARY_DIR}/${source})
endforeach()
add_custom_target(opshock_python ALL DEPENDS _opshock opshock ${copied})
