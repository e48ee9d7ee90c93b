#!/usr/bin/env bash
# Builds (scripts/setup.sh) and runs the benchmarks; each prints the ratios measured in its own run:
#   bench_step    closed-loop step / raw mj_step
#   bench_table4  wall time of the Table 4 regeneration per preset, speed-up from 1 to 2 workers
#   bench_render  frames/s of ipbench render: one 640x480 tile, a 2x2 grid, whole videos with H.264
#   bench_*       per-controller step costs (when present)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
# bench_python embeds Debian's interpreter and imports the ipbench package built into build/python.
export PYTHONPATH="$PWD/build/python${PYTHONPATH:+:$PYTHONPATH}"
for b in build/bench_*; do
  [ -x "$b" ] || continue
  echo "== $b"
  if [ "$(basename "$b")" = bench_table4 ]; then "$b" "$@"; else "$b" --benchmark_min_time=1 "$@"; fi
done
echo "== bench/bench_python_run.py"
/usr/bin/python3 bench/bench_python_run.py
