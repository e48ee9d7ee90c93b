#!/usr/bin/env bash
# Robust tuning against nominal tuning on the paper preset (docs/tuning.md, "Robust tuning"): every built-in
# controller tuned over the variants of scenarios/tuning/robust_1N.yaml (results/tuned_robust/paper/), then the
# default stress ladders and Table 4 with those blocks (results/stress_tuned_robust/impulse_1N/paper/,
# results/table4_tuned_robust/), beside the main job's nominal ones (results/stress_tuned/, results/table4_tuned/).
# About 10 minutes on 2 cores.
# Usage: scripts/robust_tuning.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ -x "$build/ipbench" ] || scripts/setup.sh --main
controllers=()
for c in pid fuzzy lqr hinf fsmc blqg kfmpc smc; do controllers+=(--controller "$c"); done
"$build/ipbench" tune scenarios/tuning/robust_1N.yaml --preset paper "${controllers[@]}" --out results/tuned_robust/paper
"$build/ipbench" stress scenarios/impulse_1N.yaml --preset paper "${controllers[@]}" --tuned results/tuned_robust \
  --out results/stress_tuned_robust/impulse_1N/paper
"$build/ipbench" table4 --preset paper --out results/table4_tuned_robust --tuned results/tuned_robust \
  --stress results/stress_tuned_robust/impulse_1N
