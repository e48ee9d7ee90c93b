#!/usr/bin/env bash
# Measures what docs/scale.md's projection needs, on this machine, and writes results/scale/scale.md and
# scale.json: the cost of a run (episode) and of a work item's fixed part, wall time against workers (1, 2) and
# Slurm array tasks (1, 2, 4, on the local single-node Slurm of scripts/slurm/local_slurm.sh), the merge time,
# and the projection for 10,000 Monte Carlo plants x 8 controllers on a cluster of N nodes.
# Run it on an otherwise idle machine: wall times are what it reports.
# Usage: scripts/measure_scale.sh [--no-slurm]
set -euo pipefail
cd "$(dirname "$0")/.."
slurm=1
[ "${1:-}" = "--no-slurm" ] && slurm=0
ipbench="$PWD/build/ipbench"
[ -x "$ipbench" ] || scripts/setup.sh >/dev/null
probe=scenarios/sweeps/scale_probe.yaml
work=$(mktemp -d)
chmod 755 "$work"  # munged wants its socket folder reachable by everyone
state="$work/slurm-state"
cleanup() {
  [ "$slurm" -eq 1 ] && scripts/slurm/local_slurm.sh stop "$state" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }'; }

runs=$(awk '/count:/ {c=$2} /controllers:/ {n=split($0, a, ","); } END {print c * n}' "$probe")
t=$(now); "$ipbench" sweep "$probe" --jobs 1 --no-figures --out "$work/j1" >/dev/null 2>&1; wall_j1=$(elapsed "$t")
t=$(now); "$ipbench" sweep "$probe" --jobs 2 --no-figures --out "$work/j2" >/dev/null 2>&1; wall_j2=$(elapsed "$t")
# The fixed part of an item (scenario, model, configure, worker hand-over): the same items, 0.05 s simulated.
cp "$probe" "$work/short.yaml"
sed -i "s|^base_scenario: ../impulse_1N.yaml|base_scenario: $PWD/scenarios/impulse_1N.yaml\nset: [duration_s=0.05, metrics.steady_window_s=0.01]|" "$work/short.yaml"
t=$(now); "$ipbench" sweep "$work/short.yaml" --jobs 1 --no-figures --out "$work/short" >/dev/null 2>&1; wall_short=$(elapsed "$t")
# Shards and their merge, without Slurm: the merge's cost alone.
for k in 1 2 3 4; do "$ipbench" sweep "$probe" --jobs 1 --no-figures --shard "$k/4" --out "$work/shards" >/dev/null 2>&1; done
t=$(now); "$ipbench" merge "$work/shards" --sweep "$probe" --no-figures --out "$work/merged" >/dev/null 2>&1; wall_merge=$(elapsed "$t")
# The merge's fixed part: starting the program (libraries, provenance), what `ipbench --version` costs.
t=$(now); "$ipbench" --version >/dev/null; wall_start=$(elapsed "$t")
cmp -s "$work/merged/runs.csv" "$work/j1/runs.csv" || { echo "measure_scale: merged shards differ from one run" >&2; exit 1; }

declare -A wall_slurm
if [ "$slurm" -eq 1 ]; then
  eval "$(scripts/slurm/local_slurm.sh start "$state")"
  for tasks in 1 2 4; do
    t=$(now)
    "$ipbench" slurm sweep --tasks "$tasks" --cpus-per-task 1 --out "$work/slurm$tasks" -- "$probe" --no-figures >/dev/null 2>&1
    wall_slurm[$tasks]=$(elapsed "$t")
    cmp -s "$work/slurm$tasks/runs.csv" "$work/j1/runs.csv" || { echo "measure_scale: Slurm ($tasks tasks) differs" >&2; exit 1; }
  done
fi

cores=$(nproc)
mkdir -p results/scale
awk -v runs="$runs" -v j1="$wall_j1" -v j2="$wall_j2" -v short="$wall_short" -v merge="$wall_merge" -v start="$wall_start" -v cores="$cores" \
    -v s1="${wall_slurm[1]:-}" -v s2="${wall_slurm[2]:-}" -v s4="${wall_slurm[4]:-}" \
    -v rev="$("$ipbench" --version)" -v date="$(date -u +%Y-%m-%dT%H:%MZ)" -v cpu="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')" '
BEGIN {
  item = j1 / runs; fixed = short / runs; episode = item - fixed; eff = j1 / (2 * j2)
  plants = 10000; controllers = 8; total = plants * controllers
  printf "# Scale: measured on this machine, projected to a cluster\n\n" > "results/scale/scale.md"
  printf "Written by `scripts/measure_scale.sh` (%s, %s; %s, %d cores). Work: `%s`, %d runs (8 plants x 8 controllers, impulse_1N, 6 s simulated).\n\n", rev, date, cpu, cores, "scenarios/sweeps/scale_probe.yaml", runs >> "results/scale/scale.md"
  printf "| measured | value |\n|---|---|\n" >> "results/scale/scale.md"
  printf "| wall time, 1 worker | %.2f s |\n| wall time, 2 workers | %.2f s (speed-up %.2f, efficiency %.2f) |\n", j1, j2, j1 / j2, eff >> "results/scale/scale.md"
  printf "| cost of a work item (1 worker) | %.1f ms |\n| of which fixed (scenario, model, configure, hand-over; 0.05 s simulated) | %.1f ms |\n| of which the episode (6 s simulated) | %.1f ms |\n", 1000 * item, 1000 * fixed, 1000 * episode >> "results/scale/scale.md"
  printf "| merge of 4 shards (%d runs, no figures) | %.2f s, of which %.2f s starting the program (`ipbench --version`) |\n", runs, merge, start >> "results/scale/scale.md"
  if (s1 != "") printf "| Slurm array, 1 / 2 / 4 tasks (1 CPU each) + merge | %.2f / %.2f / %.2f s |\n", s1, s2, s4 >> "results/scale/scale.md"
  printf "\n## Projection: %d Monte Carlo plants x %d controllers = %d runs\n\n", plants, controllers, total >> "results/scale/scale.md"
  per_run_merge = (merge - start) / runs; if (per_run_merge < 0) per_run_merge = 0
  printf "T(N nodes of c cores) = runs x t_item / (N x c x e) + T_merge(runs) + T_queue, with t_item = %.1f ms and e = %.2f measured here, T_merge(R) = %.2f s + R x %.2f ms (start-up, then linear in runs, from the merge above), T_queue the cluster'"'"'s (not measured).\n\n", 1000 * item, eff, start, 1000 * per_run_merge >> "results/scale/scale.md"
  printf "| nodes x cores | compute | merge | total (without queueing) |\n|---|---|---|---|\n" >> "results/scale/scale.md"
  n_list = "1 4 16 64"
  split(n_list, ns, " ")
  m = start + per_run_merge * total
  printf "| 1 x %d (this machine) | %.0f s | %.0f s | %.1f min |\n", cores, total * item / (cores * eff), m, (total * item / (cores * eff) + m) / 60 >> "results/scale/scale.md"
  for (i = 1; i <= 4; i++) { n = ns[i]; c = 32; comp = total * item / (n * c * eff)
    printf "| %d x %d | %.0f s | %.0f s | %.1f min |\n", n, c, comp, m, (comp + m) / 60 >> "results/scale/scale.md" }
  printf "{\"runs\": %d, \"wall_jobs1_s\": %s, \"wall_jobs2_s\": %s, \"wall_short_s\": %s, \"merge_s\": %s, \"start_s\": %s, \"slurm_s\": {\"1\": %s, \"2\": %s, \"4\": %s}, \"item_s\": %.6f, \"fixed_s\": %.6f, \"episode_s\": %.6f, \"efficiency\": %.4f, \"revision\": \"%s\", \"date\": \"%s\", \"cores\": %d}\n", runs, j1, j2, short, merge, start, (s1 == "" ? "null" : s1), (s2 == "" ? "null" : s2), (s4 == "" ? "null" : s4), item, fixed, episode, eff, rev, date, cores > "results/scale/scale.json"
}'
cat results/scale/scale.md
