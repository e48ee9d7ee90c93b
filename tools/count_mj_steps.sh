#!/usr/bin/env bash
# Prints how many MuJoCo physics steps a command simulates (its forked workers included).
# Usage: tools/count_mj_steps.sh COMMAND [ARGS...]   e.g. tools/count_mj_steps.sh build/ipbench table4 --preset ctms
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cc -O2 -shared -fPIC -o "$work/libcount_mj_steps.so" "$here/count_mj_steps.c" -ldl
IPBENCH_STEP_COUNTER="$work/count" LD_PRELOAD="$work/libcount_mj_steps.so" "$@" >&2 || rc=$?
python3 -c "import struct,sys; print(struct.unpack('<Q', open(sys.argv[1], 'rb').read())[0])" "$work/count"
exit "${rc:-0}"
