#!/usr/bin/env bash
# Builds ipbench (scripts/setup.sh) and runs the kfmpc parameter sweep behind controllers/kfmpc/default.yaml:
# writes results/kfmpc_sweep/{estimator,laguerre,period,lqr_limit}.csv and summary.json (with provenance).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
build/kfmpc_sweep "$@"
