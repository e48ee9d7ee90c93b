#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh --main: the runtime's Debian packages and the ipbench program only, no
# tests or benchmarks) and runs the main job: the 1 N scenario's traces on both presets first (results/impulse_1N/,
# seconds), then Table 4 and the paper's figures on both presets (results/table4/), then the README's tables.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
stamp() { echo "run_main: $1 after $((SECONDS - start)) s" >&2; }
scripts/setup.sh --main
stamp "set-up and build done"
for preset in paper ctms; do
  build/ipbench run scenarios/impulse_1N.yaml --preset "$preset" --out "results/impulse_1N/$preset"
done
stamp "results/impulse_1N written"
build/ipbench table4 --preset all --out results/table4
stamp "results/table4 written"
scripts/update_readme_tables.sh
stamp "README tables updated"
