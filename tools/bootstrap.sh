#!/usr/bin/env bash
# Installs opshock's Debian build dependencies if any is missing, builds opshock, then
#   tools/bootstrap.sh run    runs the main job (the default case) into results/default/
#   tools/bootstrap.sh test   runs the whole test suite; exits non-zero on any failure
#   tools/bootstrap.sh build  only builds
# Environment: OPSHOCK_BUILD_DIR (default: build), OPSHOCK_JOBS (default: all cores),
# OPSHOCK_CMAKE_ARGS (extra arguments for the CMake configure step).
set -euo pipefail

mode=${1:-build}
case "$mode" in run|test|build) ;; *) echo "usage: $0 run|test|build" >&2; exit 2 ;; esac

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${OPSHOCK_BUILD_DIR:-$here/build}
jobs=${OPSHOCK_JOBS:-$(nproc)}

# Every Debian package opshock builds, tests and plots with. libopenblas0-serial: OpenBLAS's
# single-threaded build, which Debian's alternatives then select (in automatic mode, and unless
# libopenblas0-pthread, of higher priority, is installed too) for UMFPACK's dense kernels instead
# of the reference BLAS: faster factorizations, one thread per run. OpenBLAS picks its kernels
# by CPU, so histories may differ in the last bits from one host to another. pybind11-dev to
# python3-matplotlib: the Python module (docs/python.md), its tests and its example.
packages=(build-essential cmake pkg-config libeigen3-dev libsuitesparse-dev
          coinor-libipopt-dev libgtest-dev libgmock-dev libbenchmark-dev
          libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfftw3-dev gnuplot-nox
          libopenmpi-dev openmpi-bin libopenblas0-serial
          pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "opshock: installing missing Debian packages: ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends \
    "${missing[@]}"
fi

# shellcheck disable=SC2086
cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release ${OPSHOCK_CMAKE_ARGS:-}
cmake --build "$build_dir" -j "$jobs"

case "$mode" in
  run)
    out="$here/results/default"
    # The main job: the operational-shock run of the embedded default case (+200 G, 0.5 ms
    # half-sine on the 1-inch drive), with its history, summary and plots.
    "$build_dir/tools/opshock" run --out "$out"
    echo "opshock: results in $out"
    ;;
  test)
    ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
    ;;
esac
