#!/usr/bin/env bash
# Installs ipbench's Debian packages (idempotent) and builds it with CMake (Release) into build/.
# Usage: scripts/setup.sh [--sanitize] [--build-dir DIR]
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=build
cmake_extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --sanitize) cmake_extra+=(-DIPBENCH_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIPBENCH_BUILD_BENCH=OFF); build_dir=build-asan ;;
    --build-dir) build_dir="$2"; shift ;;
    *) echo "setup.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

# libqhull-dev: Debian's mujoco CMake config lists /usr/include/libqhull_r in its include path.
packages=(
  build-essential cmake pkg-config gfortran git
  libmujoco-dev libqhull-dev libeigen3-dev libslicot-dev liblapack-dev libblas-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  libosmesa6-dev libopencv-dev libgif-dev libfuzzylite-dev libmgl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
)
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
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${cmake_extra[@]}"
cmake --build "$build_dir" -j "$jobs"
