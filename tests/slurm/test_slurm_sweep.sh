#!/usr/bin/env bash
# `ipbench slurm sweep` on a real single-node Slurm: a small sweep (4 pole masses x 2 noise levels x 2 controllers
# x 2 seeds = 32 runs) in 4 array tasks and the merge writes the same files as a local `ipbench sweep`.
# Usage: test_slurm_sweep.sh IPBENCH SOURCE_DIR WORK_DIR [FAULTY_PLUGIN]
. "$(dirname "$0")/slurm_test_lib.sh"

mkdir -p "$work/input"
cat > "$work/input/small_sweep.yaml" <<YAML
base_scenario: $src/scenarios/impulse_1N.yaml
preset: ctms
controllers: [lqr, pid]
seeds: [1, 2]
set: [duration_s=3.0]
axes:
  plant.pole_mass_kg: {from: 0.1, to: 0.4, num: 4}
  sensors.noise_percent: [0, 5]
YAML
same_as_local sweep-small sweep "$work/input/small_sweep.yaml"
finish
