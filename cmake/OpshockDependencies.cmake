# Finds every third-party dependency from Debian packages. A missing one stops configuration
# with the name of the Debian package that provides it.

include(FindPackageHandleStandardArgs)
find_package(PkgConfig QUIET)

macro(opshock_missing what debian_package)
  message(FATAL_ERROR
    "opshock: ${what} not found. Install it with: apt-get install ${debian_package}")
endmacro()

# Eigen: CMake config package shipped by libeigen3-dev.
find_package(Eigen3 3.3 CONFIG QUIET)
if(NOT TARGET Eigen3::Eigen)
  opshock_missing("Eigen 3 (Eigen3Config.cmake)" libeigen3-dev)
endif()

# SuiteSparse 5.x on Debian 12 ships no CMake config: a small find module.
find_package(OpshockSuiteSparse)
if(NOT OpshockSuiteSparse_FOUND)
  opshock_missing("SuiteSparse UMFPACK/CHOLMOD (umfpack.h, cholmod.h and their libraries)"
                  libsuitesparse-dev)
endif()

# Ipopt: pkg-config file shipped by coinor-libipopt-dev.
if(PkgConfig_FOUND)
  pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
endif()
if(NOT IPOPT_FOUND)
  opshock_missing("Ipopt (ipopt.pc via pkg-config)" "pkg-config coinor-libipopt-dev")
endif()

# FFTW 3 (amplitude spectra): pkg-config file shipped by libfftw3-dev.
if(PkgConfig_FOUND)
  pkg_check_modules(FFTW3 QUIET IMPORTED_TARGET fftw3)
endif()
if(NOT FFTW3_FOUND)
  opshock_missing("FFTW 3 (fftw3.pc via pkg-config)" "pkg-config libfftw3-dev")
endif()

find_package(tomlplusplus CONFIG QUIET)
if(NOT TARGET tomlplusplus::tomlplusplus)
  opshock_missing("toml++ (tomlplusplusConfig.cmake)" libtomlplusplus-dev)
endif()

find_package(CLI11 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  opshock_missing("CLI11 (CLI11Config.cmake)" libcli11-dev)
endif()

find_package(nlohmann_json 3 CONFIG QUIET)
if(NOT TARGET nlohmann_json::nlohmann_json)
  opshock_missing("nlohmann JSON (nlohmann_jsonConfig.cmake)" nlohmann-json3-dev)
endif()

# MPI (optional, OPSHOCK_WITH_MPI in the top CMakeLists.txt, which looks for it).
if(OPSHOCK_WITH_MPI AND NOT MPI_CXX_FOUND)
  opshock_missing("MPI (OPSHOCK_WITH_MPI=ON)" "libopenmpi-dev openmpi-bin")
endif()

if(OPSHOCK_BUILD_TESTS)
  find_package(GTest CONFIG QUIET)
  if(NOT TARGET GTest::gtest_main)
    opshock_missing("GoogleTest (GTestConfig.cmake)" "libgtest-dev libgmock-dev")
  endif()
endif()

if(OPSHOCK_BUILD_BENCH)
  find_package(benchmark CONFIG QUIET)
  if(NOT TARGET benchmark::benchmark)
    opshock_missing("Google Benchmark (benchmarkConfig.cmake)" libbenchmark-dev)
  endif()
endif()
