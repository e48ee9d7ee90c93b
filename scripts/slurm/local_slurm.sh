#!/usr/bin/env bash
# A real single-node Slurm (Debian's slurm-wlm 22.05 and munge) for tests and trying `ipbench slurm`, without
# systemd: every file it needs (config, munge key and socket, state, spool, pid files, logs) lives in STATE_DIR.
# Usage: scripts/slurm/local_slurm.sh start|stop|status [STATE_DIR]     (default STATE_DIR /tmp/ipbench-slurm)
#   start   writes STATE_DIR/slurm.conf and cgroup.conf, starts munged, slurmctld and slurmd, waits until the node
#           is idle and prints the line to use on stdout: export SLURM_CONF=STATE_DIR/slurm.conf
#           (so `eval "$(scripts/slurm/local_slurm.sh start)"` works); progress goes to stderr
#   stop    stops the daemons this script started there (by their pid files) and waits until they have exited
#   status  says which daemons run and what sinfo shows; exit 0 only when the node is usable
# Exit 0 only when Slurm is usable (start, status) or stopped (stop); otherwise 1 with the daemons' log tails on
# stderr. Ports: the first free pair from 6817/6818 (IPBENCH_SLURM_PORT=P picks P and P+1), so two state folders
# can run side by side.
set -uo pipefail

cmd="${1:-}"
state="${2:-/tmp/ipbench-slurm}"
case "$cmd" in
  start|stop|status) ;;
  *) echo "usage: $0 start|stop|status [STATE_DIR]" >&2; exit 2 ;;
esac
mkdir -p "$state" 2>/dev/null || { echo "local_slurm: cannot create $state" >&2; exit 1; }
state="$(cd "$state" && pwd)"
conf="$state/slurm.conf"
munge_dir="$state/munge"
socket="$munge_dir/munge.socket"
# Stop order: slurmd first (it reports to slurmctld), munged last (both daemons authenticate through it).
daemons=(slurmd slurmctld munged)
pid_file() {
  case "$1" in
    munged) echo "$munge_dir/munged.pid" ;;
    *) echo "$state/$1.pid" ;;
  esac
}
log_file() {
  case "$1" in
    munged) echo "$munge_dir/munged.log" ;;
    *) echo "$state/log/$1.log" ;;
  esac
}

say() { echo "local_slurm: $*" >&2; }

# The pid of daemon $1 if its pid file names a live process of that program started for this STATE_DIR
# (a stale pid file or a reused pid is never ours).
running_pid() {
  local f pid
  f="$(pid_file "$1")"
  [ -s "$f" ] || return 1
  pid="$(tr -dc '0-9' < "$f")"
  [ -n "$pid" ] && [ -r "/proc/$pid/cmdline" ] || return 1
  local argv
  argv="$(tr '\0' '\n' < "/proc/$pid/cmdline")"
  [ "$(basename "$(head -n 1 <<< "$argv")")" = "$1" ] && grep -qF -- "$state/" <<< "$argv" || return 1
  echo "$pid"
}

show_logs() {
  local d
  for d in "${daemons[@]}"; do
    if [ -s "$(log_file "$d")" ]; then
      echo "---- last lines of $(log_file "$d") ----" >&2
      tail -n 25 "$(log_file "$d")" >&2
    else
      echo "---- $(log_file "$d"): empty or missing ----" >&2
    fi
  done
}

stop_all() {
  local d pid i failed=0
  for d in "${daemons[@]}"; do
    pid="$(running_pid "$d")" || { rm -f "$(pid_file "$d")"; continue; }
    kill -TERM "$pid" 2>/dev/null
    for i in $(seq 300); do
      [ -d "/proc/$pid" ] || break
      sleep 0.1
    done
    if [ -d "/proc/$pid" ]; then
      say "$d (pid $pid) did not exit within 30 s of SIGTERM; sending SIGKILL"
      kill -KILL "$pid" 2>/dev/null
      sleep 0.5
    fi
    if [ -d "/proc/$pid" ]; then
      say "$d (pid $pid) is still running"
      failed=1
    else
      say "stopped $d (pid $pid)"
      rm -f "$(pid_file "$d")"
    fi
  done
  return $failed
}

fail() {
  say "$*"
  show_logs
  stop_all >/dev/null 2>&1
  exit 1
}

port_in_use() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

# What `sinfo` shows for the node, e.g. "idle"; "" when slurmctld does not answer.
node_state() { SLURM_CONF="$conf" sinfo -h -n localhost -o %T 2>/dev/null | head -n 1; }

usable() { [ "$(node_state)" = "idle" ] || [ "$(node_state)" = "mixed" ] || [ "$(node_state)" = "allocated" ]; }

if [ "$cmd" = "stop" ]; then
  stop_all
  exit $?
fi

if [ "$cmd" = "status" ]; then
  ok=0
  for d in "${daemons[@]}"; do
    if pid="$(running_pid "$d")"; then say "$d running (pid $pid)"; else say "$d not running"; ok=1; fi
  done
  if [ "$ok" -eq 0 ] && usable; then
    say "node localhost: $(node_state)"
    echo "export SLURM_CONF=$conf"
    exit 0
  fi
  say "Slurm in $state is not usable (node: '$(node_state)')"
  exit 1
fi

# start
for tool in munged munge unmunge mungekey slurmctld slurmd sinfo scontrol; do
  command -v "$tool" >/dev/null || { say "$tool not found: install the Debian packages slurm-wlm and munge"; exit 1; }
done
any=0
for d in "${daemons[@]}"; do running_pid "$d" >/dev/null && any=1; done
if [ "$any" -eq 1 ]; then
  if usable; then
    say "already running in $state"
    echo "export SLURM_CONF=$conf"
    exit 0
  fi
  say "daemons of an earlier start run in $state but the node is not usable (node: '$(node_state)'); run: $0 stop $state"
  show_logs
  exit 1
fi

# munged checks that every folder on the way to its socket is searchable by all and writable only by its owner.
mkdir -p "$munge_dir" "$state/log" "$state/spool/slurmctld" "$state/spool/slurmd" || fail "cannot create folders in $state"
chmod 0755 "$state" "$munge_dir" || fail "cannot set the modes of $state"
rm -f "$state"/log/*.log "$munge_dir/munged.log"
[ -s "$munge_dir/munge.key" ] || mungekey -c -k "$munge_dir/munge.key" || fail "mungekey could not create $munge_dir/munge.key"
chmod 0600 "$munge_dir/munge.key"

# Node size: what slurmd sees (slurmd -C), so the node registers without a "configuration differs" drain.
hw="$(slurmd -C 2>/dev/null | head -n 1)"
field() { sed -n "s/.*[[:space:]]$1=\([0-9]*\).*/\1/p" <<< " $hw"; }
cpus="$(field CPUs)"; boards="$(field Boards)"; sockets="$(field SocketsPerBoard)"
cores="$(field CoresPerSocket)"; threads="$(field ThreadsPerCore)"; memory="$(field RealMemory)"
if [ -z "$cpus" ] || [ -z "$memory" ]; then
  say "slurmd -C said '$hw'; using nproc and /proc/meminfo"
  cpus="$(nproc)"; boards=1; sockets=1; cores="$cpus"; threads=1
  memory="$(( $(sed -n 's/^MemTotal: *\([0-9]*\).*/\1/p' /proc/meminfo) / 1024 ))"
fi
# RealMemory a little below what slurmd measures (it changes by a few MiB between boots); memory is not a
# consumable here (CR_CPU), so it only has to be plausible.
memory=$(( memory * 9 / 10 ))

if [ -n "${IPBENCH_SLURM_PORT:-}" ]; then
  port="$IPBENCH_SLURM_PORT"
else
  port=6817
  while port_in_use "$port" || port_in_use "$((port + 1))"; do
    port=$((port + 2))
    [ "$port" -lt 6917 ] || fail "no free port pair between 6817 and 6917"
  done
fi

cat > "$conf" <<EOF
# Written by scripts/slurm/local_slurm.sh: a single-node Slurm for tests, everything inside $state.
ClusterName=ipbench-local
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$state/spool/slurmctld
SlurmdSpoolDir=$state/spool/slurmd
SlurmctldPidFile=$(pid_file slurmctld)
SlurmdPidFile=$(pid_file slurmd)
SlurmctldLogFile=$(log_file slurmctld)
SlurmdLogFile=$(log_file slurmd)
# No systemd, no usable cgroups: processes are tracked through /proc, tasks are not bound (cgroup.conf too).
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
# No accounting storage (so no sacct): ipbench slurm reads its jobs' exit codes from files the jobs write.
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
# Array tasks share the node by CPUs (select/linear, or memory as a consumable, would run them one at a time).
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
# Tests: a node smaller than the hardware is fine, and so is one slightly bigger.
SlurmdParameters=config_overrides
NodeName=localhost CPUs=$cpus Boards=${boards:-1} SocketsPerBoard=${sockets:-1} CoresPerSocket=${cores:-$cpus} ThreadsPerCore=${threads:-1} RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
cat > "$state/cgroup.conf" <<EOF
# slurmd always loads a cgroup plugin; the autodetected cgroup/v2 needs dbus and systemd, cgroup/v1's init does
# nothing when cgroups are not usable (22.05 has no "disabled").
CgroupPlugin=cgroup/v1
EOF

munged --socket="$socket" --key-file="$munge_dir/munge.key" --pid-file="$(pid_file munged)" \
  --log-file="$(log_file munged)" --seed-file="$munge_dir/munged.seed" 2>>"$(log_file munged)" \
  || fail "munged did not start"
for i in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
munge -S "$socket" -n 2>/dev/null | unmunge -S "$socket" >/dev/null 2>&1 \
  || fail "munge -n | unmunge failed on $socket"
say "munged runs (pid $(running_pid munged)), credentials check out"

export SLURM_CONF="$conf"
slurmctld -f "$conf" 2>>"$(log_file slurmctld)" || fail "slurmctld did not start"
for i in $(seq 100); do
  scontrol ping 2>/dev/null | grep -q "is UP" && break
  [ "$i" -gt 10 ] && ! running_pid slurmctld >/dev/null && fail "slurmctld exited"
  sleep 0.2
done
scontrol ping 2>/dev/null | grep -q "is UP" || fail "slurmctld does not answer scontrol ping within 20 s"
say "slurmctld runs (pid $(running_pid slurmctld)) on port $port"
slurmd -f "$conf" 2>>"$(log_file slurmd)" || fail "slurmd did not start"
for i in $(seq 300); do
  [ "$(node_state)" = "idle" ] && break
  [ "$i" -gt 10 ] && ! running_pid slurmd >/dev/null && fail "slurmd exited"
  sleep 0.2
done
[ "$(node_state)" = "idle" ] || fail "the node is not idle after 60 s (sinfo says '$(node_state)')"
for d in "${daemons[@]}"; do running_pid "$d" >/dev/null || fail "$d exited"; done
say "slurmd runs (pid $(running_pid slurmd)); node localhost idle with $cpus CPUs"
echo "export SLURM_CONF=$conf"
