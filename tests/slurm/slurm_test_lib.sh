#!/usr/bin/env bash
# Sourced by the tests of `ipbench slurm` (test_slurm_<case>.sh): starts a real single-node Slurm
# (scripts/slurm/local_slurm.sh) in a fresh state folder, stops it on every exit, and provides the checks.
# Slurm that does not start is a failure (with the daemons' logs), never a skip.
# The sourcing script is called as: test_slurm_<case>.sh IPBENCH SOURCE_DIR WORK_DIR [FAULTY_PLUGIN]
set -uo pipefail
ipbench="$1"
src="$2"
work="$3"
faulty_plugin="${4:-}"  # tests/cli's deliberately faulty controller plugin
local_slurm="$src/scripts/slurm/local_slurm.sh"
state="$work/slurm-state"

"$local_slurm" stop "$state" >/dev/null 2>&1  # daemons a killed earlier run left behind
rm -rf "$work"
mkdir -p "$work"
stop_slurm() { "$local_slurm" stop "$state" >&2 || echo "slurm test: could not stop the daemons in $state" >&2; }
trap stop_slurm EXIT
if ! started="$("$local_slurm" start "$state")"; then
  echo "FAIL: the local Slurm did not start (its daemons' logs are above)"
  exit 1
fi
eval "$started"
echo "slurm test: $started"

failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

show_job_logs() {
  local f
  for f in "$1"/slurm/logs/* "$1".slurm/slurm/logs/*; do
    [ -f "$f" ] || continue
    echo "---- $f ----"
    tail -n 20 "$f"
  done
}

now_ms() { echo $(( $(date +%s%N) / 1000000 )); }
seconds_since() { local ms=$(( $(now_ms) - $1 )); printf '%d.%03d' $((ms / 1000)) $((ms % 1000)); }

# The files of folder $1 (relative, sorted), leaving out `ipbench slurm`'s own (slurm/, shards/) and wall-time
# files (timing.csv: compute time per step, machine-dependent; docs/table4.md).
outputs() { (cd "$1" && find . -type f ! -path './slurm/*' ! -path './shards/*' ! -name timing.csv | sort); }

# [EXPECT_RC=1] same_as_local NAME SUBCOMMAND ARGS...: `ipbench slurm SUBCOMMAND --tasks 4 --out A -- ARGS` and
# the local `ipbench SUBCOMMAND ARGS --out B` write the same files, byte for byte (provenance too: same binary,
# same tree), and both exit EXPECT_RC (default 0; 1: some runs fail, their results are still written, and
# ipbench slurm names a task that exited 1 and its log).
same_as_local() {
  local name="$1" sub="$2"
  shift 2
  local a="$work/$name/array" b="$work/$name/local" t f n=0 rc expect="${EXPECT_RC:-0}" msg slurm_s
  mkdir -p "$work/$name"
  t=$(now_ms)
  msg="$("$ipbench" slurm "$sub" --tasks 4 --out "$a" -- "$@" 2>&1)"
  rc=$?
  slurm_s=$(seconds_since "$t")
  echo "$msg"
  if [ "$rc" -ne "$expect" ]; then
    fail "$name: ipbench slurm $sub exited $rc, expected $expect"
    show_job_logs "$a"
    return
  fi
  if [ "$expect" -eq 1 ] && ! grep -Eq "array task [0-9]+_[0-9]+ failed \(exit 1: .*\); log: $a/slurm/logs/[0-9]+_[0-9]+\.out" <<< "$msg"; then
    fail "$name: no line naming a task that exited 1 and its log"
  fi
  t=$(now_ms)
  "$ipbench" "$sub" "$@" --out "$b" >"$work/$name/local.log" 2>&1
  rc=$?
  [ "$rc" -eq "$expect" ] || fail "$name: local ipbench $sub exited $rc, expected $expect ($work/$name/local.log)"
  echo "slurm test: $name: wall time $slurm_s s through Slurm (4 tasks + merge), $(seconds_since "$t") s local"
  if [ "$(outputs "$a")" != "$(outputs "$b")" ]; then
    fail "$name: the Slurm run and the local run wrote different files (< Slurm, > local):"
    diff <(outputs "$a") <(outputs "$b")
    return
  fi
  while read -r f; do
    n=$((n + 1))
    cmp -s "$a/$f" "$b/$f" || fail "$name: $f differs between $a and $b"
  done < <(outputs "$a")
  [ "$n" -gt 0 ] || fail "$name: no outputs"
  echo "slurm test: $name: $n files identical"
}

# failing_task NAME SUBCOMMAND ARGS...: ARGS make every task fail with exit 2 (bad input); ipbench slurm must
# exit 1 with one line naming task 1 and its log, the log must hold the task's error, and nothing is merged.
failing_task() {
  local name="$1" sub="$2"
  shift 2
  local out="$work/$name" msg rc line
  msg="$("$ipbench" slurm "$sub" --tasks 2 --out "$out" -- "$@" 2>&1)"
  rc=$?
  echo "$msg"
  [ "$rc" -eq 1 ] || fail "$name: exit $rc, expected 1"
  line="$(grep ' failed ' <<< "$msg")"
  if [[ ! "$line" =~ array\ task\ ([0-9]+)_1\ failed\ \(exit\ 2\)\;\ log:\ ([^ ]+) ]]; then
    fail "$name: no line naming task 1 and its log"
    return
  fi
  grep -q "ipbench: error:" "${BASH_REMATCH[2]}" || fail "$name: ${BASH_REMATCH[2]} does not hold the task's error"
  [ -z "$(outputs "$out")" ] || fail "$name: something was merged: $(outputs "$out")"
}

# Call last: the verdict, with the daemons' logs on failure.
finish() {
  local f
  if [ "$failures" -gt 0 ]; then
    echo "slurm test: $failures failures; the daemons' logs:"
    for f in "$state"/log/*.log; do
      echo "---- $f ----"
      tail -n 20 "$f"
    done
    exit 1
  fi
  echo "slurm test: all passed"
  exit 0
}
