# A single-node Slurm on this machine, for the workflow's tests: munge, slurmctld and slurmd on
# localhost with their config, state and logs in a temporary folder. Sourced by a test:
#   source tests/workflow/slurm_cluster.sh; start_slurm_cluster DIR || exit 77; ...; stop_slurm_cluster
# start_slurm_cluster returns 1 (and says why) where the machine cannot run one: not root, or
# Slurm/munge not installed. The daemons it started are stopped by stop_slurm_cluster (also on
# exit, through the trap it sets).

SLURM_TEST_PORTS=(16817 16818)  # slurmctld, slurmd: off Slurm's defaults (6817, 6818), beside a real one

slurm_missing_reason() {
  [ "$(id -u)" -eq 0 ] || { echo "not root: slurmd and munged need root here"; return 0; }
  local tool
  for tool in munged mungekey slurmctld slurmd sbatch srun scontrol sinfo; do
    command -v "$tool" >/dev/null 2>&1 || [ -x "/usr/sbin/$tool" ] || { echo "$tool is not installed (Debian: slurm-wlm, munge)"; return 0; }
  done
  return 1
}

write_slurm_conf() {
  local dir=$1 node cpus mem
  node=$(hostname -s)
  cpus=$(nproc)
  mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))  # MiB, 1 GiB left to the system
  cat > "$dir/slurm.conf" <<CONF
ClusterName=plantrec-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=${SLURM_TEST_PORTS[0]}
SlurmdPort=${SLURM_TEST_PORTS[1]}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MinJobAge=3600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
}

start_munge() {
  local dir=$1
  mkdir -p "$dir/munge" && chmod 700 "$dir/munge"
  /usr/sbin/mungekey --create --keyfile "$dir/munge/munge.key" --force >/dev/null 2>&1 || return 1
  chmod 600 "$dir/munge/munge.key"
  /usr/sbin/munged --force --key-file "$dir/munge/munge.key" --socket "$dir/munge/munge.socket" \
    --pid-file "$dir/munge/munged.pid" --log-file "$dir/munge/munged.log" --seed-file "$dir/munge/munged.seed" || return 1
}

wait_for_idle_node() {
  local i
  for i in $(seq 1 60); do
    sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix)' && return 0
    sleep 1
  done
  return 1
}

start_slurm_cluster() {
  local dir=$1 why
  if why=$(slurm_missing_reason); then echo "SKIP: no local Slurm: $why"; return 1; fi
  SLURM_TEST_DIR=$dir
  mkdir -p "$dir/state" "$dir/spool"
  write_slurm_conf "$dir"
  export SLURM_CONF=$dir/slurm.conf
  trap stop_slurm_cluster EXIT
  start_munge "$dir" || { echo "FAIL: munged did not start:"; cat "$dir/munge/munged.log" 2>/dev/null; return 2; }
  /usr/sbin/slurmctld -c -f "$SLURM_CONF" || { echo "FAIL: slurmctld did not start"; cat "$dir/slurmctld.log"; return 2; }
  /usr/sbin/slurmd -f "$SLURM_CONF" || { echo "FAIL: slurmd did not start"; cat "$dir/slurmd.log"; return 2; }
  wait_for_idle_node || { echo "FAIL: the node never came up"; sinfo; tail -20 "$dir/slurmctld.log" "$dir/slurmd.log"; return 2; }
  return 0
}

stop_slurm_cluster() {
  local dir=${SLURM_TEST_DIR:-} pidfile
  [ -n "$dir" ] || return 0
  for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    [ -f "$pidfile" ] && kill "$(cat "$pidfile")" 2>/dev/null
  done
  sleep 1
  SLURM_TEST_DIR=
}
