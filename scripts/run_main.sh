#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh --main: the runtime's Debian packages and the ipbench program only, no
# tests or benchmarks) and runs the main job:
#   1. the 1 N scenario's traces of every built-in controller on the three presets (paper, ctms and the Quanser IP02
#      driven in volts; results/impulse_1N/, seconds);
#   2. every built-in controller tuned by one optimizer, budget and cost, with its effort front, on the three presets
#      (results/tuned/<preset>/, about 5 minutes a preset on 2 cores);
#   3. the default stress ladders (docs/stress.md) of every controller, defaults and tuned, on the three presets
#      (results/stress/impulse_1N/<preset>/ and results/stress_tuned/impulse_1N/<preset>/);
#   4. Table 4 and the paper's figures with the defaults, the equal-budget tables and the stress rows beside them
#      (results/table4/); the same table with the tuned blocks (results/table4_tuned/); and with the other reading of
#      "1 N impulsive", an ideal 1 N s impulse (results/table4_ideal_impulse/);
#   5. the example video (results/videos/render_example.mp4, scripts/render_example.sh) and the pole-mass sweep
#      (results/sweeps/pole_mass/, seconds);
#   6. the report site over all of it (results/report/index.html; open it in a browser) and the README's tables.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
stamp() { echo "run_main: $1 after $((SECONDS - start)) s" >&2; }
scripts/setup.sh --main
stamp "set-up and build done"
controllers=()
for c in pid fuzzy lqr hinf fsmc blqg kfmpc smc; do controllers+=(--controller "$c"); done
for preset in paper ctms ip02; do
  build/ipbench run scenarios/impulse_1N.yaml --preset "$preset" "${controllers[@]}" --out "results/impulse_1N/$preset"
done
stamp "results/impulse_1N written"
for preset in paper ctms ip02; do
  build/ipbench tune scenarios/impulse_1N.yaml --preset "$preset" --front "${controllers[@]}" --out "results/tuned/$preset"
done
stamp "results/tuned written"
for preset in paper ctms ip02; do
  build/ipbench stress scenarios/impulse_1N.yaml --preset "$preset" "${controllers[@]}"
  build/ipbench stress scenarios/impulse_1N.yaml --preset "$preset" "${controllers[@]}" --tuned results/tuned
done
stamp "results/stress and results/stress_tuned written"
build/ipbench table4 --preset all --out results/table4 --tuning-tables results/tuned --stress results/stress/impulse_1N
build/ipbench table4 --preset all --out results/table4_tuned --tuned results/tuned --stress results/stress_tuned/impulse_1N
build/ipbench table4 --preset all --out results/table4_ideal_impulse --no-figures \
  --set 'disturbances=[{type: impulse, time_s: 1.0, impulse_Ns: 1.0}]'
stamp "results/table4, results/table4_tuned and results/table4_ideal_impulse written"
scripts/render_example.sh build
build/ipbench sweep scenarios/sweeps/pole_mass.yaml --out results/sweeps/pole_mass
stamp "results/videos and results/sweeps/pole_mass written"
build/ipbench report results --out results/report
stamp "results/report written"
scripts/update_readme_tables.sh
stamp "README tables updated"
