#!/usr/bin/env bash
# Installs ipbench's Debian packages (idempotent) and builds it with CMake (Release) into build/.
# Usage: scripts/setup.sh [--sanitize] [--main] [--build-dir DIR]
#   (default) everything: the program, tests, benchmarks and the Python module (PYTHONPATH=build/python)
#   --main      only what the main job needs: no test or benchmark packages, only the ipbench program is built
#   --sanitize  AddressSanitizer + UBSan build in build-asan/ (tests, no benchmarks)
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=build
cmake_extra=()
targets=()
main_only=0
sanitize=0
while [ $# -gt 0 ]; do
  case "$1" in
    --sanitize) sanitize=1; build_dir=build-asan ;;
    --main) main_only=1; targets=(--target ipbench) ;;
    --build-dir) build_dir="$2"; shift ;;
    *) echo "setup.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

# libqhull-dev: Debian's mujoco CMake config lists /usr/include/libqhull_r in its include path.
# libjs-chart.js: `ipbench report` copies its Chart.js into the site.
# libssl-dev: SHA-256 (OpenSSL's libcrypto) of every plugin library, recorded in shards, journals and provenance.
packages=(
  build-essential cmake pkg-config gfortran git
  libmujoco-dev libqhull-dev libeigen3-dev libslicot-dev liblapack-dev libblas-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  libosmesa6-dev libopencv-dev libgif-dev libfuzzylite-dev libmgl-dev libpagmo-dev
  libjs-chart.js libssl-dev
)
# The tests and benchmarks need these; the main job does not.
# clang: the plugin tests build the example plugin with a second compiler (the C ABI must not care).
[ "$main_only" -eq 1 ] || packages+=(libgtest-dev libgmock-dev libbenchmark-dev clang)
# The Python module (build/python/ipbench) and its tests and examples; the sanitized leg and the main job build no
# Python. Debian's interpreter, /usr/bin/python3, is the one these are installed for.
if [ "$main_only" -eq 0 ] && [ "$sanitize" -eq 0 ]; then
  packages+=(python3 python3-dev pybind11-dev python3-pybind11 python3-numpy python3-scipy python3-pytest
             python3-pandas python3-matplotlib python3-nbclient python3-nbformat python3-ipykernel)
  # The Slurm test (tests/slurm) starts a single-node Slurm with munge (scripts/slurm/local_slurm.sh).
  packages+=(slurm-wlm munge)
  # The report's browser tests (tests/site) open it in headless Chromium through chromedriver and Selenium.
  packages+=(chromium chromium-driver python3-selenium python3-pil)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
if [ "$sanitize" -eq 1 ]; then
  # The sanitized leg runs the tests only: no benchmarks. -O1 -g1 (line tables, enough for ASan's symbolized
  # reports) compiles about twice as fast as -O2 -g here, and the build is most of the leg.
  cmake_extra+=(-DIPBENCH_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIPBENCH_BUILD_TESTS=ON -DIPBENCH_BUILD_BENCH=OFF
                -DIPBENCH_BUILD_PYTHON=OFF
                "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG")
elif [ "$main_only" -eq 0 ]; then
  cmake_extra+=(-DCMAKE_BUILD_TYPE=Release -DIPBENCH_BUILD_TESTS=ON -DIPBENCH_BUILD_BENCH=ON -DIPBENCH_BUILD_PYTHON=ON)
elif [ ! -f "$build_dir/CMakeCache.txt" ]; then
  # A fresh main-job build does not look for GoogleTest or Google Benchmark; an existing build keeps its options.
  cmake_extra+=(-DCMAKE_BUILD_TYPE=Release -DIPBENCH_BUILD_TESTS=OFF -DIPBENCH_BUILD_BENCH=OFF -DIPBENCH_BUILD_PYTHON=OFF)
fi
cmake -S . -B "$build_dir" "${cmake_extra[@]}"
cmake --build "$build_dir" -j "$jobs" "${targets[@]}"
