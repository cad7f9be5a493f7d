#!/usr/bin/env bash
# A throw-away Slurm cluster on localhost without systemd, for tests/slurm.rs and by hand:
# munged (unless one already answers), slurmctld and one slurmd (NODES=2: two emulated
# nodes), with a minimal slurm.conf kept out of /etc via SLURM_CONF. Adapted from the
# project guide slurm-local-cluster.sh (Debian 12, Slurm 22.05).
#
# Usage:  scripts/slurm-local-cluster.sh start WORKDIR   # WORKDIR is wiped and recreated
#         scripts/slurm-local-cluster.sh stop WORKDIR    # stops what start started, by PID
# After start: export SLURM_CONF=WORKDIR/slurm.conf (also in WORKDIR/env); the PIDs of the
# daemons it started are in WORKDIR/pids. Needs root; installs nothing (scripts/test.sh and
# .ci/run install Debian's slurmd slurmctld slurm-client munge).
set -euo pipefail
cmd=${1:-}; W=${2:-}
[ -n "$cmd" ] && [ -n "$W" ] || { echo "usage: $0 start|stop WORKDIR" >&2; exit 2; }
W=$(realpath -m "$W")

stop() {
  [ -s "$W/pids" ] || { echo "$W/pids: nothing recorded, nothing to stop"; return 0; }
  PIDS=$(cat "$W/pids")
  # shellcheck disable=SC2086
  kill $PIDS 2>/dev/null || true
  for _ in $(seq 100); do   # slurmctld saves state on SIGTERM: allow ~10 s
    alive=0; for p in $PIDS; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && { rm -f "$W/pids"; echo "stopped $PIDS"; return 0; }
    sleep 0.1
  done
  # shellcheck disable=SC2086
  kill -9 $PIDS 2>/dev/null || true
  rm -f "$W/pids"; echo "killed $PIDS"
}

case "$cmd" in
  stop) stop; exit 0 ;;
  start) ;;
  *) echo "usage: $0 start|stop WORKDIR" >&2; exit 2 ;;
esac

T0=$(date +%s.%N)
[ "$(id -u)" -eq 0 ] || { echo "$0: needs root (munged, slurmd)" >&2; exit 1; }
for c in sbatch slurmctld slurmd munged munge unmunge scontrol sinfo; do
  command -v "$c" >/dev/null || {
    echo "$0: $c not found: apt-get install slurmd slurmctld slurm-client munge" >&2; exit 1; }
done
NODES=${NODES:-1}
rm -rf "$W"; mkdir -p "$W"/{state,log}
started=()
fail() {   # stop whatever was started so far, show the logs
  echo "$0: $*" >&2
  tail -n 20 "$W"/log/*.log "$W"/munge/*.log 2>/dev/null >&2 || true
  [ ${#started[@]} -gt 0 ] && echo "${started[*]}" > "$W/pids" && stop >&2
  exit 1
}

# ---- munge, Slurm's authentication (the package's postinst made the key) ----
if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  echo "munged already running: using it (not stopped by stop)"
else
  [ -s /etc/munge/munge.key ] || mungekey --create --force
  chown munge:munge /etc/munge/munge.key; chmod 400 /etc/munge/munge.key
  install -d -o munge -g munge -m 0755 /run/munge
  install -d -o munge -g munge -m 0700 "$W/munge"   # munged must own its log dir
  rm -f "$W/munge/munged.pid"
  runuser -u munge -- /usr/sbin/munged --pid-file="$W/munge/munged.pid" \
    --log-file="$W/munge/munged.log" || fail "munged did not start"
  for _ in $(seq 50); do [ -s "$W/munge/munged.pid" ] && break; sleep 0.1; done
  [ -s "$W/munge/munged.pid" ] || fail "munged wrote no pid file"
  started+=("$(cat "$W/munge/munged.pid")")
  munge -n | unmunge >/dev/null || fail "munge round trip failed"
fi

# ---- a minimal slurm.conf ----------------------------------------------------
HOST=$(hostname -s)
export SLURM_CONF="$W/slurm.conf"
if [ "$NODES" = 1 ]; then   # the box's real line: NodeName=host CPUs=2 ... RealMemory=...
  NODE_LINES="$(slurmd -C | head -1) NodeAddr=127.0.0.1 State=UNKNOWN"; NODE_NAMES=$HOST
else                        # NODES slurmd's on one host, one port each
  NODE_LINES=""; NODE_NAMES=""
  for i in $(seq "$NODES"); do
    NODE_LINES+="NodeName=n$i NodeHostname=$HOST NodeAddr=127.0.0.1 Port=$((17000+i)) CPUs=1 State=UNKNOWN"$'\n'
    NODE_NAMES+="${NODE_NAMES:+,}n$i"
  done
fi
for n in ${NODE_NAMES//,/ }; do mkdir -p "$W/spool-$n"; done
cat > "$SLURM_CONF" <<CONF
ClusterName=ci
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
AuthType=auth/munge
CryptoType=crypto/munge
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool-%n
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd-%n.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd-%n.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
InactiveLimit=0
MinJobAge=300
KillWait=5
$NODE_LINES
PartitionName=debug Nodes=$NODE_NAMES Default=YES MaxTime=INFINITE State=UP
CONF
echo "export SLURM_CONF=$SLURM_CONF" > "$W/env"

# ---- the daemons (each daemonizes; PIDs from their pid files) ----------------
slurmctld -i || fail "slurmctld did not start"      # -i: ignore old state
for _ in $(seq 100); do [ -s "$W/slurmctld.pid" ] && break; sleep 0.1; done
[ -s "$W/slurmctld.pid" ] && started+=("$(cat "$W/slurmctld.pid")")
for _ in $(seq 100); do scontrol ping 2>/dev/null | grep -q UP && break; sleep 0.1; done
scontrol ping 2>/dev/null | grep -q UP || fail "slurmctld does not answer"
if [ "$NODES" = 1 ]; then slurmd || fail "slurmd did not start"
else for n in ${NODE_NAMES//,/ }; do slurmd -N "$n" || fail "slurmd $n did not start"; done; fi
for n in ${NODE_NAMES//,/ }; do
  for _ in $(seq 100); do [ -s "$W/slurmd-$n.pid" ] && break; sleep 0.1; done
  [ -s "$W/slurmd-$n.pid" ] && started+=("$(cat "$W/slurmd-$n.pid")")
done
echo "${started[*]}" > "$W/pids"
for _ in $(seq 150); do
  [ "$(sinfo -h -N -o %T 2>/dev/null | sort -u)" = idle ] && break; sleep 0.2
done
[ "$(sinfo -h -N -o %T 2>/dev/null | sort -u)" = idle ] || fail "the nodes are not idle: $(sinfo -N 2>&1)"
sinfo -N
awk -v a="$T0" -v b="$(date +%s.%N)" 'BEGIN { printf "slurm up in %.1f s; PIDs in '"$W"'/pids: ", b-a }'
cat "$W/pids"
