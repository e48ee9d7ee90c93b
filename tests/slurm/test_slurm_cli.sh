#!/usr/bin/env bash
# `ipbench slurm` without a cluster: fake sbatch/squeue/scontrol/scancel record how they are called, so this
# checks the generated scripts, what reaches sbatch, the merge's arguments and bad input (exit 2, nothing
# written). Runs in every test leg. Usage: test_slurm_cli.sh IPBENCH WORK_DIR
set -uo pipefail
ipbench="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work/bin"
export FAKE_SLURM_LOG="$work/sbatch-calls.txt" FAKE_SLURM_ID="$work/last-id"
cat > "$work/bin/sbatch" <<'FAKE'
#!/bin/bash
echo "$*" >> "$FAKE_SLURM_LOG"
case " $* " in *" --test-only "*) cat > /dev/null; echo "sbatch: Job 1 to start at now" >&2; exit 0 ;; esac
n=$(( $(cat "$FAKE_SLURM_ID" 2>/dev/null || echo 41) + 1 ))
echo "$n" > "$FAKE_SLURM_ID"
echo "$n"
FAKE
for t in squeue scontrol scancel; do printf '#!/bin/bash\nexit 0\n' > "$work/bin/$t"; done
chmod +x "$work"/bin/*
export PATH="$work/bin:$PATH"

failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
has() { grep -qF -- "$2" "$1" || fail "$1 lacks: $2"; }

cd "$work"
d="$work/t4"
out="$("$ipbench" --plugin ./p.so slurm table4 --tasks 3 --out t4 --partition p1 --time-limit 7 --cpus-per-task 2 \
  --no-wait -- --preset ctms --spec s.yaml --set 'a=[1, 2]' --no-figures --isolation none 2>&1)" \
  || fail "table4 --no-wait: exit $?: $out"
echo "$out"
grep -q "submitted array job 42 (3 tasks) and merge job 43" <<< "$out" || fail "no line naming the submitted jobs"
a="$d/slurm/array.sbatch" m="$d/slurm/merge.sbatch"
has "$a" "#SBATCH --array=1-3"
has "$a" "#SBATCH --output=$d/slurm/logs/%A_%a.out"
has "$a" "#SBATCH --chdir=$work"
has "$a" "#SBATCH --partition=p1"
has "$a" "#SBATCH --time=7"
has "$a" "#SBATCH --cpus-per-task=2"
has "$a" "'$(realpath "$ipbench")' 'table4' '--preset' 'ctms' '--spec' 's.yaml' '--set' 'a=[1, 2]' '--no-figures' '--isolation' 'none' '--plugin' './p.so' --jobs \"\$cpus\" --shard \"\$k/3\" --out '$d/shards'"
has "$m" "#SBATCH --output=$d/slurm/logs/%j_merge.out"
# The shards record their study (spec, --set, --plugin, ...): the merge needs only where controller code runs.
has "$m" "merge '$d/shards' --out '$d' '--isolation' 'none'"
grep "merge '" "$m" | grep -qF -- "--set" && fail "the merge repeats options the shards record"
grep "merge '" "$m" | grep -qF -- "--preset" && fail "the merge got the tasks' --preset"
has "$FAKE_SLURM_LOG" "--parsable $a"
has "$FAKE_SLURM_LOG" "--parsable --dependency=afterok:42 --kill-on-invalid-dep=yes $m"
[ "$(cat "$d/slurm/jobs.txt")" = "42 43" ] || fail "jobs.txt: $(cat "$d/slurm/jobs.txt")"
# The scripts run as written: task 2 of 3 with one CPU gets --jobs 1 (a stand-in ipbench echoes its arguments).
sed "s|'$(realpath "$ipbench")'|echo|" "$a" > "$work/echo.sbatch"
got="$(SLURM_ARRAY_TASK_ID=2 SLURM_JOB_CPUS_PER_NODE='1(x2)' bash "$work/echo.sbatch")"
[[ "$got" == *"--jobs 1 --shard 2/3 --out $d/shards" ]] || fail "array.sbatch ran: $got"
[ "$(cat "$d/slurm/status/task-2.rc")" = "0" ] || fail "task 2 wrote no exit status 0"

# sweep: the shards record the sweep file's path, so the merge needs no --sweep.
"$ipbench" slurm sweep --tasks 2 --out sw --no-wait -- --preset ctms my_sweep.yaml >/dev/null 2>&1 || fail "sweep --no-wait: exit $?"
has "$work/sw.slurm/slurm/array.sbatch" "'sweep' '--preset' 'ctms' 'my_sweep.yaml' --jobs"
has "$work/sw.slurm/slurm/merge.sbatch" "merge '$work/sw.slurm/shards' --out '$work/sw'"
grep -qF -- "--sweep" "$work/sw.slurm/slurm/merge.sbatch" && fail "the sweep merge got --sweep"
# tune: shards of optimizer runs beside DIR; the merge runs the test seeds.
"$ipbench" slurm tune --tasks 2 --out tu --no-wait -- my_scenario.yaml --front >/dev/null 2>&1 || fail "tune --no-wait: exit $?"
has "$work/tu.slurm/slurm/array.sbatch" "'tune' 'my_scenario.yaml' '--front' --jobs"
has "$work/tu.slurm/slurm/merge.sbatch" "merge '$work/tu.slurm/shards' --out '$work/tu'"
# stress: shards of ladders beside DIR; the merge concludes and writes the outputs.
"$ipbench" slurm stress --tasks 2 --out st --no-wait -- my_scenario.yaml --preset ctms --seeds 4 >/dev/null 2>&1 || fail "stress --no-wait: exit $?"
has "$work/st.slurm/slurm/array.sbatch" "'stress' 'my_scenario.yaml' '--preset' 'ctms' '--seeds' '4' --jobs"
has "$work/st.slurm/slurm/merge.sbatch" "merge '$work/st.slurm/shards' --out '$work/st'"

# Bad input: exit 2, one line, nothing written.
bad() {
  local name="$1"
  shift
  local msg rc
  msg="$("$@" 2>&1)"
  rc=$?
  [ "$rc" -eq 2 ] || fail "$name: exit $rc, expected 2: $msg"
  [ "$(wc -l <<< "$msg")" -eq 1 ] || fail "$name: not one line: $msg"
  [ ! -e "$work/bad" ] || fail "$name: $work/bad was written"
  echo "$name: $msg"
}
bad "unknown subcommand" "$ipbench" slurm run --tasks 2 --out bad
bad "no tasks" "$ipbench" slurm table4 --tasks 0 --out bad
bad "--out in ARGS" "$ipbench" slurm table4 --tasks 2 --out bad -- --out elsewhere
bad "--shard= in ARGS" "$ipbench" slurm table4 --tasks 2 --out bad -- --shard=1/2
bad "tune without a file" "$ipbench" slurm tune --tasks 2 --out bad -- --front
bad "sweep without a file" "$ipbench" slurm sweep --tasks 2 --out bad -- --preset ctms
bad "space in --out" "$ipbench" slurm table4 --tasks 2 --out "bad/a b"
bad "no sbatch" env PATH=/nonexistent "$(realpath "$ipbench")" slurm table4 --tasks 2 --out bad
printf '#!/bin/bash\ncat >/dev/null; echo "sbatch: error: invalid partition specified: nope" >&2; exit 1\n' > "$work/bin/sbatch"
bad "sbatch refuses" "$ipbench" slurm table4 --tasks 2 --out bad --partition nope

if [ "$failures" -gt 0 ]; then
  echo "test_slurm_cli: $failures failures"
  exit 1
fi
echo "test_slurm_cli: all passed"
