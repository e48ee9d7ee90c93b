#!/usr/bin/env bash
# Builds ipbench (scripts/setup.sh), runs the kfmpc parameter sweep behind controllers/kfmpc/default.yaml
# (results/kfmpc_sweep/{estimator,laguerre,period,lqr_limit}.csv and summary.json, with provenance), then the
# acceptance runs and designs at the defaults on both presets (results/kfmpc/<scenario>/<preset>/, design_<preset>.json).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
build/kfmpc_sweep "$@"
for preset in paper ctms; do
  for scenario in impulse_1N impulse_1N_noisefree track_square; do
    build/ipbench run "scenarios/$scenario.yaml" --preset "$preset" --controller kfmpc --controller lqr \
      --out "results/kfmpc/$scenario/$preset"
  done
  # The tracking scenarios list kfmpc with and without reference preview, and lqr.
  for scenario in track_step_0p2m track_sine; do
    build/ipbench run "scenarios/$scenario.yaml" --preset "$preset" --out "results/kfmpc/$scenario/$preset"
  done
  # kfmpc with binding bounds beside the unconstrained one (the scenario's own controller list).
  build/ipbench run scenarios/impulse_1N_constrained.yaml --preset "$preset" \
    --out "results/kfmpc/impulse_1N_constrained/$preset"
  build/ipbench design scenarios/impulse_1N.yaml --preset "$preset" --controller kfmpc --json \
    > "results/kfmpc/design_$preset.json"
done
