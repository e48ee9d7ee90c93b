#!/usr/bin/env bash
# Best cost against budget (docs/tuning.md, "Budget against dimension"): every built-in controller tuned on ctms with
# 3840 episodes, its best candidate within 240, 480, 960, 1920 and 3840 evaluated on the test seeds
# (results/tuned_budget/ctms/budget.md, budget.csv, budget.png). About 12 minutes on 2 cores.
# Usage: scripts/budget_curve.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ -x "$build/ipbench" ] || scripts/setup.sh --main
controllers=()
for c in pid fuzzy lqr hinf fsmc blqg kfmpc smc; do controllers+=(--controller "$c"); done
"$build/ipbench" tune scenarios/impulse_1N.yaml --preset ctms "${controllers[@]}" --budget 3840 \
  --set 'tuning.budget_curve=[240, 480, 960, 1920, 3840]' --out results/tuned_budget/ctms
