#!/usr/bin/env bash
# The tuning procedure of the pid, fuzzy and fsmc baselines: builds ipbench_tune and runs it for each controller
# and plant preset on scenarios/impulse_1N.yaml, writing results/tuning/<controller>_<preset>.json (the result,
# the cost breakdown, the sampled closed-loop poles and a default.yaml snippet, printed too). The by_preset
# sections of controllers/{pid,fuzzy,fsmc}/default.yaml hold these values (6 significant digits); the
# controller tests check that they match the committed JSON.
# Usage: scripts/tune_baselines1.sh [--build-dir DIR] [--out DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=build
out=results/tuning
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift ;;
    --out) out="$2"; shift ;;
    *) echo "tune_baselines1.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
[ -d "$build_dir" ] || cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" --target ipbench_tune -j "${JOBS:-1}"
for controller in pid fuzzy fsmc; do
  for preset in paper ctms; do
    "$build_dir/ipbench_tune" --controller "$controller" --preset "$preset" --scenario scenarios/impulse_1N.yaml --out "$out"
  done
done
