#!/usr/bin/env bash
# Bring up a single-node SLURM on this machine, without systemd, for the `cluster` test tier:
# munged, MariaDB, slurmdbd (so that `sacct` works; the executor plugin polls it), slurmctld
# and slurmd, all on loopback, all state under $DMFCFLOW_SLURM_DIR (default /tmp/dmfcflow-slurm).
#
#   tests/cluster/slurm_up.sh          # idempotent: starts only what is not running
#   . /tmp/dmfcflow-slurm/env.sh       # SLURM_CONF for sbatch/sacct/sinfo and for snakemake
#   tests/cluster/slurm_down.sh        # stops the daemons by their recorded PIDs
# Outside the state folder only /etc/slurm/slurm.conf is written: a symbolic link to the
# state folder's slurm.conf (never replacing another SLURM configuration).
#
# Exit 0: the node is idle and a test step ran; `export SLURM_CONF=...` is printed on stdout.
# Exit 77: the cluster cannot be started here; the reason is on stderr as "cannot start: ...".
# Missing Debian packages are installed only when running as root with DMFCFLOW_SLURM_INSTALL=1.
set -euo pipefail

STATE=${DMFCFLOW_SLURM_DIR:-/tmp/dmfcflow-slurm}
CLUSTER=${DMFCFLOW_SLURM_CLUSTER:-dmfcflow}
ACCOUNT=${DMFCFLOW_SLURM_ACCOUNT:-dmfcflow}
PARTITION=${DMFCFLOW_SLURM_PARTITION:-debug}
PORT_CTLD=${DMFCFLOW_SLURM_PORT:-16817}  # slurmctld; slurmd, slurmdbd and MariaDB use the next three
PORT_D=$((PORT_CTLD + 1))
PORT_DBD=$((PORT_CTLD + 2))
PORT_DB=$((PORT_CTLD + 3))
HOST=$(hostname -s)
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
PACKAGES=(slurm-wlm munge slurmdbd mariadb-server)
# `--packages`: print the Debian packages this script installs and exit (.ci/run installs
# them in the background while its first steps run)
[[ ${1:-} == --packages ]] && { echo "${PACKAGES[*]}"; exit 0; }
BINARIES=(munged mungekey mariadbd mariadb-install-db mariadb mariadb-admin slurmdbd slurmctld
  slurmd sbatch srun sacct sacctmgr sinfo scontrol)

cannot() {
  echo "cannot start: $*" >&2
  exit 77
}

log() { echo "slurm_up: $*" >&2; }

alive() { # alive NAME: the daemon whose PID is recorded under $STATE/run runs
  local pidfile="$STATE/run/$1.pid"
  [[ -s $pidfile ]] && kill -0 "$(cat "$pidfile")" 2>/dev/null
}

any_alive() {
  local d
  for d in munged mariadbd slurmdbd slurmctld slurmd; do alive "$d" && return 0; done
  return 1
}

wait_for() { # wait_for SECONDS DESCRIPTION COMMAND...: retry COMMAND every 0.5 s
  local deadline=$((SECONDS + $1)) what=$2
  shift 2
  until "$@" >/dev/null 2>&1; do
    ((SECONDS < deadline)) || cannot "$what did not come up within the timeout (logs: $STATE/log)"
    sleep 0.5
  done
}

install_missing() {
  local missing=()
  for b in "${BINARIES[@]}"; do command -v "$b" >/dev/null || missing+=("$b"); done
  ((${#missing[@]} == 0)) && return 0
  [[ $EUID -eq 0 ]] || cannot "not root and missing ${missing[*]} (Debian: ${PACKAGES[*]})"
  [[ ${DMFCFLOW_SLURM_INSTALL:-0} == 1 ]] ||
    cannot "missing ${missing[*]}; set DMFCFLOW_SLURM_INSTALL=1 to apt-get install ${PACKAGES[*]}"
  command -v apt-get >/dev/null || cannot "missing ${missing[*]} and no apt-get"
  log "installing ${PACKAGES[*]}"
  export DEBIAN_FRONTEND=noninteractive
  if ! apt-get install -y -q "${PACKAGES[@]}" >"$STATE/log/apt.log" 2>&1; then
    apt-get update -q >>"$STATE/log/apt.log" 2>&1 &&
      apt-get install -y -q "${PACKAGES[@]}" >>"$STATE/log/apt.log" 2>&1 ||
      cannot "apt-get install ${PACKAGES[*]} failed (see $STATE/log/apt.log)"
  fi
}

# write_conf FILE MODE: the text on stdin becomes FILE; returns 1 when FILE changed.
write_conf() {
  local new
  new=$(cat)
  if [[ -f $1 ]] && [[ "$(cat "$1")" == "$new" ]]; then return 0; fi
  printf '%s\n' "$new" >"$1.tmp" && chmod "$2" "$1.tmp" && mv "$1.tmp" "$1"
  return 1
}

write_configs() {
  local cpus mem changed=0 line
  line=$(slurmd -C | head -1) || cannot "slurmd -C failed"
  cpus=$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$line")
  mem=$(sed -n 's/.* RealMemory=\([0-9]*\).*/\1/p' <<<"$line")
  [[ -n $cpus && -n $mem ]] || cannot "cannot read CPUs/RealMemory from: $line"
  [[ -s $STATE/etc/dbpass ]] || (umask 077 && head -c 18 /dev/urandom | base64 | tr -d '/+=' \
    >"$STATE/etc/dbpass")
  write_conf "$STATE/etc/slurm.conf" 644 <<EOF || changed=1
# Written by tests/cluster/slurm_up.sh: one node ($HOST), loopback only, no cgroups.
ClusterName=$CLUSTER
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$PORT_CTLD
SlurmdPort=$PORT_D
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$STATE/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$STATE/spool/ctld
SlurmdSpoolDir=$STATE/spool/d
SlurmctldPidFile=$STATE/run/slurmctld.pid
SlurmdPidFile=$STATE/run/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
KillWait=5
InactiveLimit=0
Waittime=0
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=$HOST
AccountingStoragePort=$PORT_DBD
AccountingStoragePass=$STATE/munge/munge.socket
JobCompType=jobcomp/none
AccountingStoreFlags=job_comment
NodeName=$HOST NodeAddr=127.0.0.1 NodeHostname=$HOST CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=$PARTITION Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
  write_conf "$STATE/etc/slurmdbd.conf" 600 <<EOF || changed=1
# Written by tests/cluster/slurm_up.sh
AuthType=auth/munge
AuthInfo=socket=$STATE/munge/munge.socket
DbdHost=$HOST
DbdAddr=127.0.0.1
DbdPort=$PORT_DBD
CommunicationParameters=NoInAddrAny
SlurmUser=root
PidFile=$STATE/run/slurmdbd.pid
LogFile=$STATE/log/slurmdbd.log
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$PORT_DB
StorageUser=slurm
StoragePass=$(cat "$STATE/etc/dbpass")
StorageLoc=slurm_acct_db
EOF
  return "$changed"
}

# The executor plugin's job step drops SLURM_CONF from the environment of the srun it runs
# inside each job, so clients must find the configuration at the default path: link it there,
# unless some other SLURM configuration is in place.
link_default_conf() {
  local etc=/etc/slurm/slurm.conf
  if [[ -e $etc || -L $etc ]] && [[ $(readlink "$etc") != "$SLURM_CONF" ]]; then
    cannot "$etc exists and is not this test cluster's; not replacing it"
  fi
  mkdir -p /etc/slurm && ln -sfn "$SLURM_CONF" "$etc"
}

start_munge() {
  alive munged && return 0
  local key=$STATE/munge-key/munge.key
  [[ -s $key ]] || mungekey -c -k "$key" || cannot "mungekey failed"
  munged --socket="$STATE/munge/munge.socket" --key-file="$key" \
    --pid-file="$STATE/run/munged.pid" --log-file="$STATE/log/munged.log" \
    --seed-file="$STATE/munge-key/munged.seed" || cannot "munged failed (see $STATE/log/munged.log)"
  wait_for 20 munged test -S "$STATE/munge/munge.socket"
}

start_mariadb() {
  local db=(mariadb --no-defaults --socket="$STATE/mysql/mysqld.sock" -u root)
  if ! alive mariadbd; then
    if [[ ! -d $STATE/mysql/data/mysql ]]; then
      mariadb-install-db --no-defaults --datadir="$STATE/mysql/data" --user=root \
        --auth-root-authentication-method=socket --skip-test-db >"$STATE/log/mariadb-install.log" \
        2>&1 || cannot "mariadb-install-db failed (see $STATE/log/mariadb-install.log)"
    fi
    setsid mariadbd --no-defaults --datadir="$STATE/mysql/data" --user=root \
      --socket="$STATE/mysql/mysqld.sock" --pid-file="$STATE/run/mariadbd.pid" \
      --bind-address=127.0.0.1 --port="$PORT_DB" --skip-name-resolve --skip-log-bin \
      --innodb-use-native-aio=0 --innodb-buffer-pool-size=64M \
      --log-error="$STATE/log/mariadbd.log" </dev/null >/dev/null 2>&1 &
    wait_for 60 MariaDB mariadb-admin --no-defaults --socket="$STATE/mysql/mysqld.sock" ping
    wait_for 10 "MariaDB PID file" test -s "$STATE/run/mariadbd.pid"
  fi
  "${db[@]}" <<EOF || cannot "cannot create the slurm database user"
CREATE DATABASE IF NOT EXISTS slurm_acct_db;
CREATE USER IF NOT EXISTS 'slurm'@'127.0.0.1' IDENTIFIED BY '$(cat "$STATE/etc/dbpass")';
ALTER USER 'slurm'@'127.0.0.1' IDENTIFIED BY '$(cat "$STATE/etc/dbpass")';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';
EOF
}

register_accounts() {
  local mgr=(sacctmgr -i -Q)
  [[ -n $(sacctmgr -n -P show cluster "$CLUSTER" format=cluster) ]] ||
    "${mgr[@]}" add cluster "$CLUSTER" >/dev/null || cannot "sacctmgr add cluster failed"
  [[ -n $(sacctmgr -n -P show account "$ACCOUNT" format=account) ]] ||
    "${mgr[@]}" add account "$ACCOUNT" cluster="$CLUSTER" description=dmfcflow-tests \
      organization=dmfcflow >/dev/null || cannot "sacctmgr add account failed"
  [[ -n $(sacctmgr -n -P show assoc where user="$(id -un)" account="$ACCOUNT" format=account) ]] ||
    "${mgr[@]}" add user "$(id -un)" account="$ACCOUNT" cluster="$CLUSTER" >/dev/null ||
    cannot "sacctmgr add user failed"
}

node_idle() { [[ $(sinfo -h -n "$HOST" -o %t) == idle* ]]; }

start_slurm() {
  alive slurmdbd || slurmdbd || cannot "slurmdbd failed (see $STATE/log/slurmdbd.log)"
  wait_for 60 slurmdbd sacctmgr -n show cluster
  register_accounts
  alive slurmctld || slurmctld || cannot "slurmctld failed (see $STATE/log/slurmctld.log)"
  wait_for 30 slurmctld scontrol ping
  alive slurmd || slurmd || cannot "slurmd failed (see $STATE/log/slurmd.log)"
  local deadline=$((SECONDS + 60))
  until node_idle; do
    ((SECONDS < deadline)) || cannot "node $HOST not idle: $(sinfo -h -N -o '%t %E')"
    case $(sinfo -h -n "$HOST" -o %t) in
    down* | drain* | inval*) scontrol update nodename="$HOST" state=resume 2>/dev/null || true ;;
    esac
    sleep 0.5
  done
}

main() {
  [[ $(uname -s) == Linux ]] || cannot "not Linux"
  mkdir -p "$STATE"/{etc,run,log,spool/ctld,spool/d,mysql,munge,munge-key}
  chmod 755 "$STATE" "$STATE/munge" # clients reach the munge socket
  chmod 700 "$STATE/munge-key" "$STATE/etc"
  install_missing
  [[ $EUID -eq 0 ]] || cannot "not root (slurmd must launch jobs as their user)"
  export SLURM_CONF=$STATE/etc/slurm.conf
  if ! write_configs && any_alive; then
    log "configuration changed: restarting the daemons"
    "$HERE/slurm_down.sh" >&2
  fi
  link_default_conf
  start_munge
  start_mariadb
  start_slurm
  timeout 60 srun -N1 -n1 -t 1 true || cannot "a test step did not run (see $STATE/log)"
  printf 'export SLURM_CONF=%q\n' "$SLURM_CONF" | tee "$STATE/env.sh"
}

main "$@"
