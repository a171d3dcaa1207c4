# shellcheck shell=bash
# A private Slurm 22.05 cluster on this machine for tests, sourced by slurm_sweep.sh: munged as user
# munge with a fresh key, slurmctld and one slurmd per node in the foreground (-D) as this shell's
# children, all state, spool, sockets and logs under one directory, localhost only, no accounting.
# The nodes are btrl-n0, btrl-n1, ... (NodeAddr 127.0.0.1, a slurmd port each), each with this
# machine's CPUs: one machine, several Slurm nodes, so multi-node jobs run for real (srun to
# another node's slurmd) while every process stays on this host.
#
#   cluster_start DIR PORT [NODES]   slurmctld on PORT, node i's slurmd on PORT+1+i (NODES default
#                                    1); exports SLURM_CONF; waits until every node is idle
#   cluster_stop             cancels every job of the cluster, waits for them, stops the daemons
#   job_field JOBID FIELD    one field of `scontrol show job` (JobState, ExitCode, ...)
#   wait_job JOBID SECONDS   until the job has ended (or SECONDS passed); sets JOB_STATE
#
# Everything is stopped by the pids this shell started; nothing else on the machine is touched.

CLUSTER_DIR=""
MUNGED_PID=""
SLURMCTLD_PID=""
SLURMD_PIDS=()

cluster_missing() {  # prints the missing binaries, if any
  local b missing=""
  for b in munged mungekey slurmctld slurmd sbatch scontrol sinfo scancel squeue srun; do
    command -v "$b" >/dev/null 2>&1 || [ -x "/usr/sbin/$b" ] || missing="$missing $b"
  done
  echo "${missing# }"
}

cluster_start() {
  CLUSTER_DIR="$1"
  local port="$2" count="${3:-1}" cpus n
  cpus=$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)  # nproc obeys OMP_NUM_THREADS
  export PATH="$PATH:/usr/sbin"
  mkdir -p "$CLUSTER_DIR"/{munge,munge-run,state,log}
  for ((n = 0; n < count; n++)); do mkdir -p "$CLUSTER_DIR/spool/btrl-n$n"; done
  # munged refuses a key or a socket directory others may write; the key is fresh for this cluster.
  chown munge:munge "$CLUSTER_DIR/munge" "$CLUSTER_DIR/munge-run"
  chmod 0700 "$CLUSTER_DIR/munge"
  chmod 0755 "$CLUSTER_DIR/munge-run"
  setpriv --reuid=munge --regid=munge --init-groups mungekey --create --keyfile="$CLUSTER_DIR/munge/munge.key" || return 1
  setpriv --reuid=munge --regid=munge --init-groups munged --foreground --key-file="$CLUSTER_DIR/munge/munge.key" \
    --socket="$CLUSTER_DIR/munge-run/munge.socket.2" --pid-file="$CLUSTER_DIR/munge-run/munged.pid" \
    --seed-file="$CLUSTER_DIR/munge/munged.seed" --log-file="$CLUSTER_DIR/log/munged.log" \
    >>"$CLUSTER_DIR/log/munged.out" 2>&1 &
  MUNGED_PID=$!
  for _ in $(seq 1 50); do [ -S "$CLUSTER_DIR/munge-run/munge.socket.2" ] && break; sleep 0.1; done
  [ -S "$CLUSTER_DIR/munge-run/munge.socket.2" ] || { echo "munged did not start: $(tail -3 "$CLUSTER_DIR/log/munged.log")"; return 1; }

  cat >"$CLUSTER_DIR/slurm.conf" <<CONF
ClusterName=btrltest
SlurmctldHost=$(hostname -s)(127.0.0.1)
SlurmctldPort=$port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$CLUSTER_DIR/munge-run/munge.socket.2
CredType=cred/munge
StateSaveLocation=$CLUSTER_DIR/state
SlurmdSpoolDir=$CLUSTER_DIR/spool/%n
SlurmctldPidFile=$CLUSTER_DIR/slurmctld.pid
SlurmdPidFile=$CLUSTER_DIR/slurmd-%n.pid
SlurmctldLogFile=$CLUSTER_DIR/log/slurmctld.log
SlurmdLogFile=$CLUSTER_DIR/log/slurmd-%n.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
KillWait=15
SlurmdTimeout=120
InactiveLimit=0
PartitionName=debug Nodes=btrl-n[0-$((count - 1))] Default=YES MaxTime=INFINITE State=UP
CONF
  for ((n = 0; n < count; n++)); do
    echo "NodeName=btrl-n$n NodeAddr=127.0.0.1 Port=$((port + 1 + n)) CPUs=$cpus State=UNKNOWN" >>"$CLUSTER_DIR/slurm.conf"
  done
  export SLURM_CONF="$CLUSTER_DIR/slurm.conf"
  slurmctld -D -c -f "$SLURM_CONF" >>"$CLUSTER_DIR/log/slurmctld.out" 2>&1 &
  SLURMCTLD_PID=$!
  for ((n = 0; n < count; n++)); do
    slurmd -D -N "btrl-n$n" -f "$SLURM_CONF" >>"$CLUSTER_DIR/log/slurmd-btrl-n$n.out" 2>&1 &
    SLURMD_PIDS+=($!)
  done
  for _ in $(seq 1 150); do
    [ "$(sinfo -h -o %t 2>/dev/null | sort -u)" = "idle" ] &&
      [ "$(sinfo -h -N -o %N 2>/dev/null | sort -u | wc -l)" -eq "$count" ] && return 0
    sleep 0.2
  done
  echo "the private Slurm did not come up idle: sinfo '$(sinfo -h -o %t 2>&1)'; $(tail -3 "$CLUSTER_DIR/log/slurmctld.log" 2>/dev/null) $(tail -3 "$CLUSTER_DIR"/log/slurmd-*.log 2>/dev/null)"
  return 1
}

job_field() {
  scontrol show job "$1" 2>/dev/null | tr ' ' '\n' | sed -n "s/^$2=//p" | head -1
}

wait_job() {  # sets JOB_STATE (no command substitution: a SIGTERM to the test is handled at once)
  local id="$1" limit="$2" t0=$SECONDS
  JOB_STATE=""
  while [ $((SECONDS - t0)) -lt "$limit" ]; do
    JOB_STATE=$(job_field "$id" JobState)
    case "$JOB_STATE" in
      PENDING|RUNNING|CONFIGURING|COMPLETING|SUSPENDED|"") ;;
      *) return 0 ;;
    esac
    sleep 0.5
  done
  JOB_STATE="${JOB_STATE:-UNKNOWN}(timeout)"
  return 1
}

cluster_stop() {
  local jobs
  if [ -n "$SLURMCTLD_PID" ] && kill -0 "$SLURMCTLD_PID" 2>/dev/null; then
    jobs=$(squeue -h -o %i 2>/dev/null | tr '\n' ' ')
    # shellcheck disable=SC2086
    [ -n "$jobs" ] && scancel --quiet $jobs 2>/dev/null
    for _ in $(seq 1 60); do [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break; sleep 0.5; done
  fi
  local p
  for p in "${SLURMD_PIDS[@]}" "$SLURMCTLD_PID" "$MUNGED_PID"; do
    [ -n "$p" ] && kill -TERM "$p" 2>/dev/null
  done
  for p in "${SLURMD_PIDS[@]}" "$SLURMCTLD_PID" "$MUNGED_PID"; do
    [ -n "$p" ] || continue
    for _ in $(seq 1 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null
    wait "$p" 2>/dev/null
  done
  SLURMD_PIDS=() SLURMCTLD_PID="" MUNGED_PID=""
}
