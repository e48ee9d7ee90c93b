#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh) and runs the main job: the 1 N scenario on both plant presets.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
for preset in paper ctms; do
  build/ipbench run scenarios/impulse_1N.yaml --preset "$preset" --out "results/impulse_1N/$preset"
done
