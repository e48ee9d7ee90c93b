#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh) and runs the main job: Table 4 and the paper's figures regenerated on
# both plant presets (results/table4/), plus the 1 N scenario's traces (results/impulse_1N/).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/ipbench table4 --preset all --out results/table4
for preset in paper ctms; do
  build/ipbench run scenarios/impulse_1N.yaml --preset "$preset" --out "results/impulse_1N/$preset"
done
scripts/update_readme_tables.sh
