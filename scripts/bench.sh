#!/usr/bin/env bash
# Builds (scripts/setup.sh) and runs the closed-loop benchmark; prints closed-loop / raw mj_step ratios.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
build/bench/bench_step --benchmark_min_time=1 --benchmark_repetitions=1 "$@"
