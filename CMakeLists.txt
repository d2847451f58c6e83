cmake_minimum_required(VERSION 3.18)
project(opshock VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the simulator is numerically heavy and tests run it for real.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OPSHOCK_WERROR "Treat compiler warnings as errors" ON)
option(OPSHOCK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OPSHOCK_BUILD_BENCH "Build the Google Benchmark programs" ON)
# MPI (Debian: libopenmpi-dev, and openmpi-bin for mpirun) for studies and sweeps over the ranks
# of mpirun/srun. The option defaults to whether CMake finds MPI; ON insists (configuration
# stops with the package to install when it is missing).
set(MPI_CXX_SKIP_MPICXX TRUE)  # the C API only, not the deprecated C++ bindings' library
find_package(MPI COMPONENTS CXX QUIET)
option(OPSHOCK_WITH_MPI "Build studies over MPI ranks (needs libopenmpi-dev)" ${MPI_CXX_FOUND})
set(OPSHOCK_SANITIZE "" CACHE STRING
    "Semicolon-separated sanitizers to build with, e.g. address;undefined")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(OpshockDependencies)

# One interface target carries the warning and sanitizer flags to every opshock target.
add_library(opshock_build_flags INTERFACE)
add_library(opshock::build_flags ALIAS opshock_build_flags)
target_compile_options(opshock_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion)
if(OPSHOCK_WERROR)
  target_compile_options(opshock_build_flags INTERFACE -Werror)
endif()
if(OPSHOCK_SANITIZE)
  string(REPLACE ";" "," _san "${OPSHOCK_SANITIZE}")
  target_compile_options(opshock_build_flags INTERFACE -fsanitize=${_san} -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(opshock_build_flags INTERFACE -fsanitize=${_san})
  # GCC 12's -Wmaybe-uninitialized gives false positives inside std::variant and std::string
  # when instrumented (GCC bug 105562); the release build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(opshock_build_flags INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

add_subdirectory(core)
add_subdirectory(models)
add_subdirectory(solvers)
add_subdirectory(tools)

if(OPSHOCK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OPSHOCK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
