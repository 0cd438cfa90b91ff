#!/usr/bin/env bash
# Stop the single-node SLURM that tests/cluster/slurm_up.sh started, by the PIDs it recorded
# under $DMFCFLOW_SLURM_DIR/run (default /tmp/dmfcflow-slurm/run), and remove the link
# /etc/slurm/slurm.conf that points into that folder. Nothing else is touched.
#   tests/cluster/slurm_down.sh           # stop the daemons, keep the state (database, logs)
#   tests/cluster/slurm_down.sh --purge   # also delete the state folder
set -uo pipefail

STATE=${DMFCFLOW_SLURM_DIR:-/tmp/dmfcflow-slurm}
export SLURM_CONF=$STATE/etc/slurm.conf

stop() { # stop NAME: TERM the recorded PID if it is still that daemon, KILL after 20 s
  local pidfile="$STATE/run/$1.pid" pid
  [[ -s $pidfile ]] || return 0
  pid=$(cat "$pidfile")
  if kill -0 "$pid" 2>/dev/null && [[ $(cat "/proc/$pid/comm" 2>/dev/null) == "$1" ]]; then
    kill -TERM "$pid"
    for _ in $(seq 40); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.5
    done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid"
    echo "slurm_down: stopped $1 ($pid)"
  fi
  rm -f "$pidfile"
}

# Running jobs first, while slurmctld can still cancel them.
if [[ -s $STATE/run/slurmctld.pid ]] && kill -0 "$(cat "$STATE/run/slurmctld.pid")" 2>/dev/null; then
  scancel --user="$(id -un)" 2>/dev/null || true
fi
for daemon in slurmd slurmctld slurmdbd mariadbd munged; do
  stop "$daemon"
done
if [[ $(readlink /etc/slurm/slurm.conf 2>/dev/null) == "$SLURM_CONF" ]]; then
  rm -f /etc/slurm/slurm.conf
fi
if [[ ${1:-} == --purge ]]; then
  rm -rf -- "$STATE"
  echo "slurm_down: removed $STATE"
fi
