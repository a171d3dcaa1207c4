#!/usr/bin/env bash
# A btrl sweep on a Slurm allocation.
#
#   sbatch [sbatch options] deploy/slurm/btrl-sweep.sbatch CONFIG.pbtxt
#
# Placement: the scheduler (the only writer of the SQLite results database, which lives on its
# node's path BTRL_DB) runs in the batch step on the first node of the allocation. Every other node
# runs one `btrl learner` and its workers (deploy/slurm/btrl-node.sh, one `srun` task per node); on a
# single-node allocation the learner and workers share the first node with the scheduler.
#
# Defaults (environment variables; sbatch passes the submitting shell's environment on):
#   BTRL_BIN               btrl binary (default: `btrl` on PATH, else
#                          $SLURM_SUBMIT_DIR/build/services/cli/btrl); btrl-ml must sit beside it
#   BTRL_DB                results database (default $SLURM_SUBMIT_DIR/btrl-results/<sweep name>.db)
#   BTRL_LOG_DIR           logs (default <db>.logs/job-<job id>): scheduler.log, sweep.log and
#                          <node>/learner.log, <node>/worker-<i>.log, node-<node>.log
#   BTRL_SLOTS_PER_NODE    learner slots per learner node (default: the node's allocated cores)
#   BTRL_WORKERS_PER_NODE  workers per learner node (default: slots + 1, as `btrl up`)
#   BTRL_DDS_DOMAIN        DDS domain (default 1 + job id mod 232)
#   BTRL_DDS_PROFILE       btrl_local on one node (shared memory + loopback), btrl_net otherwise
#   BTRL_DDS_SECURITY      a `btrl pki` directory (default $SLURM_SUBMIT_DIR/btrl-pki, created with
#                          `btrl pki init` if missing; the identities this job needs are issued
#                          there); `off` disables DDS-Security
#   BTRL_DDS_PEERS         IP[,IP]: discovery by unicast announcements to these hosts instead of
#                          multicast; with DDS-Security on several nodes, the default is the
#                          allocation's node addresses (see "Discovery across nodes" below)
#   BTRL_DDS_DISCOVERY_SERVER  IP:PORT[,IP:PORT] of Fast DDS discovery servers, without security only
#   ROS_DISCOVERY_SERVER   IP:PORT of a Fast DDS discovery server, for btrl_net without multicast;
#                          read by Fast DDS in every process; without security only
#
# Resume: the scheduler reloads every unfinished sweep from the database when it starts. A job
# that finds the config's sweep (same name, same text) unfinished in BTRL_DB therefore does not
# launch it again: it starts the processes and waits, and the sweep continues from its last
# checkpoints (a sweep stopped with `btrl sweep stop` is resumed with `btrl sweep resume`, since
# resubmitting is asking for it to run). A finished sweep is reported and nothing runs. So after a
# scancel, a time limit, a node failure or `scontrol requeue`, submitting the same command again
# finishes the sweep with the results an uninterrupted run gives (max_policy_lag 0).
#
# Stop: scancel sends SIGTERM to this script and to every process of the job; each btrl process
# stops cleanly on it and this script waits for them. --signal below asks for the same 120 s before
# the time limit. Exit status: 0 when the sweep finished with every run done, 1 when a run failed or
# the job was stopped before the end, 2 for bad input (nothing started).
#
#SBATCH --job-name=btrl-sweep
#SBATCH --signal=B:TERM@120
#SBATCH --requeue
#SBATCH --open-mode=append
set -uo pipefail

say() { echo "btrl-sweep: $*"; }
die() {  # MESSAGE [EXIT]
  echo "btrl-sweep: error: $1" >&2
  exit "${2:-2}"
}

[ -n "${SLURM_JOB_ID:-}" ] || die "run me with sbatch (SLURM_JOB_ID is not set)"
[ "$#" -eq 1 ] || die "usage: sbatch [options] btrl-sweep.sbatch CONFIG.pbtxt (got $# arguments)"
cd "${SLURM_SUBMIT_DIR:-.}" || die "cannot enter the submit directory ${SLURM_SUBMIT_DIR:-}"
config="$1"
[ -r "$config" ] || die "$config: cannot read the sweep config"
config="$(readlink -f "$config")"

# This script runs from Slurm's spool; the node script sits beside the submitted copy.
script_dir="${BTRL_SLURM_DIR:-}"
if [ -z "$script_dir" ]; then
  cmd=$(scontrol show job -o "$SLURM_JOB_ID" 2>/dev/null | tr ' ' '\n' | sed -n 's/^Command=//p' | head -1)
  script_dir="$(dirname "$cmd")"
fi
node_script="$script_dir/btrl-node.sh"
[ -r "$node_script" ] || die "$node_script: not found (set BTRL_SLURM_DIR to the deploy/slurm directory)"

btrl="${BTRL_BIN:-$(command -v btrl 2>/dev/null || echo "$PWD/build/services/cli/btrl")}"
[ -x "$btrl" ] || die "$btrl: no btrl binary (set BTRL_BIN)"
btrl="$(readlink -f "$btrl")"
[ -x "$(dirname "$btrl")/btrl-ml" ] || die "$(dirname "$btrl")/btrl-ml: missing (the learner runs in it)"

# --- the allocation --------------------------------------------------------------------------
mapfile -t nodes < <(scontrol show hostnames "$SLURM_JOB_NODELIST")
[ "${#nodes[@]}" -ge 1 ] || die "no nodes in SLURM_JOB_NODELIST='${SLURM_JOB_NODELIST:-}'"
cpus=()  # per node, from SLURM_JOB_CPUS_PER_NODE ("4(x2),2")
IFS=',' read -r -a groups <<<"${SLURM_JOB_CPUS_PER_NODE:?}"
for g in "${groups[@]}"; do
  if [[ "$g" =~ ^([0-9]+)\(x([0-9]+)\)$ ]]; then
    for ((k = 0; k < BASH_REMATCH[2]; k++)); do cpus+=("${BASH_REMATCH[1]}"); done
  elif [[ "$g" =~ ^[0-9]+$ ]]; then
    cpus+=("$g")
  else
    die "cannot read SLURM_JOB_CPUS_PER_NODE='$SLURM_JOB_CPUS_PER_NODE'"
  fi
done
[ "${#cpus[@]}" -eq "${#nodes[@]}" ] ||
  die "SLURM_JOB_CPUS_PER_NODE='$SLURM_JOB_CPUS_PER_NODE' names ${#cpus[@]} nodes, the node list ${#nodes[@]}"
first="${nodes[0]}"
if [ "${#nodes[@]}" -eq 1 ]; then
  learner_idx=(0)
else
  mapfile -t learner_idx < <(seq 1 $((${#nodes[@]} - 1)))
fi

is_count() { [[ "$1" =~ ^[0-9]+$ ]]; }
[ -z "${BTRL_SLOTS_PER_NODE:-}" ] || is_count "$BTRL_SLOTS_PER_NODE" ||
  die "BTRL_SLOTS_PER_NODE='$BTRL_SLOTS_PER_NODE' is not a number"
[ -z "${BTRL_WORKERS_PER_NODE:-}" ] || is_count "$BTRL_WORKERS_PER_NODE" ||
  die "BTRL_WORKERS_PER_NODE='$BTRL_WORKERS_PER_NODE' is not a number"
slots=() workers=()
total_slots=0 total_workers=0
for i in "${learner_idx[@]}"; do
  s="${BTRL_SLOTS_PER_NODE:-${cpus[$i]}}"
  w="${BTRL_WORKERS_PER_NODE:-$((s + 1))}"
  [ "$s" -ge 1 ] || die "BTRL_SLOTS_PER_NODE=$s: a learner node needs at least 1 slot"
  [ "$w" -ge 1 ] || die "BTRL_WORKERS_PER_NODE=$w: a learner node needs at least 1 worker"
  # A slot is a training thread: it needs a core of its own. Its worker and the extra evaluation
  # worker alternate with it at max_policy_lag 0 (the learner waits while a worker simulates).
  if [ "$s" -gt "${cpus[$i]}" ]; then
    die "node ${nodes[$i]} has ${cpus[$i]} allocated core(s), fewer than the job needs there: $s learner slot(s) (one core each) + $w worker(s); ask for more cores (sbatch --cpus-per-task / --ntasks-per-node / --exclusive) or set BTRL_SLOTS_PER_NODE <= ${cpus[$i]}"
  fi
  slots+=("$s")
  workers+=("$w")
  total_slots=$((total_slots + s))
  total_workers=$((total_workers + w))
done

# --- names, paths, DDS -----------------------------------------------------------------------
name=$(sed -n 's/^[[:space:]]*name:[[:space:]]*"\([^"]*\)".*/\1/p' "$config" | head -1)
[ -n "$name" ] || die "$config: no name: \"...\" line (the sweep's name names its database)"
db="${BTRL_DB:-$PWD/btrl-results/$name.db}"
mkdir -p "$(dirname "$db")" || die "cannot create the directory of BTRL_DB=$db"
db="$(readlink -f "$db")"
log_dir="${BTRL_LOG_DIR:-$db.logs/job-$SLURM_JOB_ID}"
[ "${SLURM_RESTART_COUNT:-0}" -gt 0 ] && [ -z "${BTRL_LOG_DIR:-}" ] && log_dir="$log_dir.restart-$SLURM_RESTART_COUNT"
mkdir -p "$log_dir" || die "cannot create the log directory $log_dir"
log_dir="$(readlink -f "$log_dir")"

domain="${BTRL_DDS_DOMAIN:-$((1 + SLURM_JOB_ID % 232))}"
is_count "$domain" && [ "$domain" -le 232 ] || die "BTRL_DDS_DOMAIN='$domain' must be a DDS domain id in 0..232"
if [ "${#nodes[@]}" -eq 1 ]; then profile="${BTRL_DDS_PROFILE:-btrl_local}"; else profile="${BTRL_DDS_PROFILE:-btrl_net}"; fi
dds=(--domain "$domain" --dds-profile "$profile")
pki="${BTRL_DDS_SECURITY:-$PWD/btrl-pki}"
unset BTRL_DDS_SECURITY BTRL_DDS_IDENTITY  # every process gets its identity by flag
[ "$pki" = off ] && pki=""
# Discovery across nodes (deploy/dds/README.md). Without security: multicast, or a Fast DDS discovery
# server (BTRL_DDS_DISCOVERY_SERVER through btrl's option, which fails naming the address when no
# server answers; or ROS_DISCOVERY_SERVER, read by Fast DDS itself and silent when nothing
# answers), or unicast peers (BTRL_DDS_PEERS). With DDS-Security: multicast or unicast peers only.
# Fast DDS 2.9's discovery server cannot take part in the security handshake (a secure discovery
# server came with Fast DDS 2.10): the secure participants refuse a plain `fastdds discovery`
# and nothing is discovered (measured), so that combination is refused here. On several nodes
# with security on, the peers default to the allocation's node addresses, so discovery needs no
# multicast. srun passes the variables on to every task.
if [ -n "${BTRL_DDS_DISCOVERY_SERVER:-}" ] && [ -n "${BTRL_DDS_PEERS:-}" ]; then
  say "error: both BTRL_DDS_DISCOVERY_SERVER and BTRL_DDS_PEERS are set; they are two ways to discover, set one"
  exit 2
fi
if [ -n "${BTRL_DDS_DISCOVERY_SERVER:-}" ] && [ "$profile" = btrl_local ]; then
  say "error: BTRL_DDS_DISCOVERY_SERVER is set but profile btrl_local only reaches this node; use BTRL_DDS_PROFILE=btrl_net"
  exit 2
fi
if [ -n "$pki" ] && { [ -n "${BTRL_DDS_DISCOVERY_SERVER:-}" ] || { [ -n "${ROS_DISCOVERY_SERVER:-}" ] && [ "$profile" != btrl_local ]; }; }; then
  say "error: a discovery server (${BTRL_DDS_DISCOVERY_SERVER:-$ROS_DISCOVERY_SERVER}) with DDS-Security on: Fast DDS 2.9's discovery server cannot join the security handshake (that came with Fast DDS 2.10) and nothing would be discovered; unset it to discover by unicast peers (BTRL_DDS_PEERS, default: the allocation's nodes), or set BTRL_DDS_SECURITY=off"
  exit 2
fi
node_addr() {  # NODE -> its IPv4 address (Slurm's NodeAddr, resolved)
  local a
  a=$(scontrol show node -o "$1" 2>/dev/null | grep -o 'NodeAddr=[^ ]*' | cut -d= -f2)
  [ -n "$a" ] || a="$1"
  if ! [[ "$a" =~ ^[0-9]+\.[0-9]+\.[0-9]+\.[0-9]+$ ]]; then a=$(getent ahostsv4 "$a" | awk 'NR == 1 { print $1 }'); fi
  echo "$a"
}
if [ -n "$pki" ] && [ "${#nodes[@]}" -gt 1 ] && [ -z "${BTRL_DDS_PEERS:-}" ]; then
  peers=""
  for n in "${nodes[@]}"; do
    a=$(node_addr "$n")
    [ -n "$a" ] || die "cannot find the IPv4 address of node $n (scontrol show node $n; getent ahostsv4 $n) for BTRL_DDS_PEERS; set BTRL_DDS_PEERS"
    case ",$peers," in *",$a,"*) ;; *) peers="${peers:+$peers,}$a" ;; esac
  done
  export BTRL_DDS_PEERS="$peers"
fi
if [ -n "${BTRL_DDS_PEERS:-}" ]; then
  say "discovery by unicast announcements to BTRL_DDS_PEERS=$BTRL_DDS_PEERS"
elif [ -n "${BTRL_DDS_DISCOVERY_SERVER:-}" ]; then
  say "discovery through the discovery server BTRL_DDS_DISCOVERY_SERVER=$BTRL_DDS_DISCOVERY_SERVER"
elif [ -n "${ROS_DISCOVERY_SERVER:-}" ]; then
  if [ "$profile" = btrl_local ]; then
    say "note: ROS_DISCOVERY_SERVER is set but profile btrl_local ignores it (one node: shared memory + loopback)"
  else
    say "discovery through the discovery server ROS_DISCOVERY_SERVER=$ROS_DISCOVERY_SERVER"
  fi
fi
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}" OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"

sql() { "$btrl" sql --db "$db" --format csv "$1" 2>/dev/null | tail -n +2; }

# --- the sweep already in the database? --------------------------------------------------------
sweep_id="" resume_stopped=0
if [ -s "$db" ]; then
  qname=${name//\'/\'\'}
  row=$(sql "SELECT id, finished_at IS NOT NULL, stopped_at IS NOT NULL FROM sweeps WHERE name = '$qname' ORDER BY id DESC LIMIT 1") ||
    die "$db: cannot read the sweeps table"
  if [ -n "$row" ]; then
    IFS=',' read -r id finished stopped <<<"$row"
    if ! "$btrl" query config --sweep "$id" --db "$db" 2>/dev/null | cmp -s - "$config"; then
      die "$db already holds a sweep '$name' (id $id) with a different config than $config; use another BTRL_DB or rename the sweep"
    fi
    if [ "$finished" = 1 ]; then
      say "sweep $id ($name) in $db has already finished; nothing to do"
      "$btrl" sweep status "$id" --db "$db" 2>/dev/null
      exit 0
    fi
    sweep_id="$id"
    [ "$stopped" = 1 ] && resume_stopped=1
  fi
fi

# --- DDS-Security identities -----------------------------------------------------------------
identity_names=(scheduler operator)
identity_roles=(scheduler scheduler)
for n in "${!learner_idx[@]}"; do
  node="${nodes[${learner_idx[$n]}]}"
  identity_names+=("learner-$node")
  identity_roles+=(learner)
  for ((w = 0; w < workers[n]; w++)); do
    identity_names+=("worker-$node-$w")
    identity_roles+=(worker)
  done
done
if [ -n "$pki" ]; then
  if [ ! -e "$pki/ca.cert.pem" ]; then
    "$btrl" pki init "$pki" >/dev/null || die "btrl pki init $pki failed"
    say "made a CA for DDS-Security in $pki"
  fi
  listing=$("$btrl" pki list "$pki" 2>&1) || die "btrl pki list $pki: $listing"
  for k in "${!identity_names[@]}"; do
    id_name="${identity_names[$k]}"
    state=$(awk -v n="$id_name" '$1 == n { s = $NF } END { print s }' <<<"$listing")
    [ "$state" = valid ] && continue
    [ -e "$pki/ca.key.pem" ] ||
      die "$pki has no valid identity '$id_name' and no CA key to issue it (issue it where ca.key.pem is: btrl pki issue $pki $id_name --role ${identity_roles[$k]})"
    [ "$state" = expired ] && { "$btrl" pki revoke "$pki" "$id_name" >/dev/null || die "cannot revoke the expired $id_name"; }
    out=$("$btrl" pki issue "$pki" "$id_name" --role "${identity_roles[$k]}" 2>&1) || die "btrl pki issue $id_name: $out"
  done
  say "DDS-Security on: ${#identity_names[@]} identities in $pki"
fi
sec() {  # IDENTITY: sets sec_flags to that identity's security flags (none without security)
  sec_flags=()
  if [ -n "$pki" ]; then sec_flags=(--dds-security "$pki" --dds-identity "$1"); fi
}

# --- start -----------------------------------------------------------------------------------
say "job $SLURM_JOB_ID: sweep '$name' ($config)"
say "scheduler on $first, results in $db, logs in $log_dir"
say "learner nodes: $(for n in "${!learner_idx[@]}"; do printf '%s (%s cores: %s slots, %s workers) ' "${nodes[${learner_idx[$n]}]}" "${cpus[${learner_idx[$n]}]}" "${slots[$n]}" "${workers[$n]}"; done)"
say "DDS domain $domain, profile $profile"

stopping=0
on_signal() {
  stopping=1
  say "got a stop signal; stopping the sweep's processes (the sweep resumes when this job is submitted again)"
}
trap on_signal TERM INT

sched_pid="" sched_starts=0 sched_t0=0
start_scheduler() {
  sec scheduler
  "$btrl" scheduler --db "$db" "${dds[@]}" "${sec_flags[@]}" >>"$log_dir/scheduler.log" 2>&1 &
  sched_pid=$!
  sched_starts=$((sched_starts + 1))
  sched_t0=$SECONDS
}
start_scheduler

step_pids=()
for n in "${!learner_idx[@]}"; do
  i="${learner_idx[$n]}"
  BTRL_BIN="$btrl" BTRL_NODE_SLOTS="${slots[$n]}" BTRL_NODE_WORKERS="${workers[$n]}" \
    BTRL_JOB_DDS_ARGS="${dds[*]}" BTRL_JOB_PKI="$pki" \
    srun --overlap --export=ALL --nodes=1 --ntasks=1 --ntasks-per-node=1 --cpus-per-task="${cpus[$i]}" \
      --nodelist="${nodes[$i]}" --kill-on-bad-exit=0 --job-name="btrl-node-${nodes[$i]}" \
      --output="$log_dir/node-${nodes[$i]}.log" bash "$node_script" "$log_dir" &
  step_pids+=($!)
done

stop_all() {
  local p
  # SIGTERM to the tasks of every step (scancel --signal leaves the batch step alone). Not to srun:
  # srun takes a SIGTERM as "kill the step" and the tasks get SIGKILL.
  scancel --signal=TERM "$SLURM_JOB_ID" 2>/dev/null
  local deadline=$((SECONDS + 30))
  for p in "${step_pids[@]}"; do
    while kill -0 "$p" 2>/dev/null && [ "$SECONDS" -lt "$deadline" ]; do sleep 0.2; done
    kill -0 "$p" 2>/dev/null && kill -TERM "$p" 2>/dev/null
    wait "$p" 2>/dev/null
  done
  if [ -n "$sched_pid" ]; then
    kill -TERM "$sched_pid" 2>/dev/null  # on scancel Slurm has sent it one already
    wait "$sched_pid"
    say "scheduler stopped (exit $?)"
    sched_pid=""
  fi
}

sweep_op() {  # launch CONFIG | resume ID: the operator's request, retried while the scheduler comes up
  sec operator
  "$btrl" sweep "$@" --timeout 120 "${dds[@]}" "${sec_flags[@]}" 2>>"$log_dir/sweep.log"
}
if [ -z "$sweep_id" ]; then
  out=$(sweep_op launch "$config")
  rc=$?
  echo "$out" >>"$log_dir/sweep.log"
  sweep_id=$(sed -n 's/^sweep \([0-9]*\) launched$/\1/p' <<<"$out")
  if [ "$rc" -ne 0 ] || [ -z "$sweep_id" ]; then
    echo "btrl-sweep: error: the sweep could not be launched (exit $rc): $(tail -3 "$log_dir/sweep.log")" >&2
    stop_all
    exit "$([ "$rc" -eq 2 ] && echo 2 || echo 1)"
  fi
  say "launched sweep $sweep_id"
else
  say "sweep $sweep_id is unfinished in $db: the scheduler resumes it from its last checkpoints"
  if [ "$resume_stopped" -eq 1 ]; then
    sweep_op resume "$sweep_id" >>"$log_dir/sweep.log" || say "warning: btrl sweep resume $sweep_id failed (see $log_dir/sweep.log)"
  fi
fi

# --- wait --------------------------------------------------------------------------------------
result=1
last_report=$SECONDS
while :; do
  sleep 2 &
  wait $! 2>/dev/null
  [ "$stopping" -eq 0 ] || break
  row=$(sql "SELECT finished_at IS NOT NULL, stopped_at IS NOT NULL FROM sweeps WHERE id = $sweep_id")
  if [ "$row" = "1,0" ] || [ "$row" = "1,1" ]; then
    result=0
    break
  fi
  if [ "$row" = "0,1" ]; then
    say "sweep $sweep_id was stopped (btrl sweep stop); ending the job, nothing is lost"
    break
  fi
  if ! kill -0 "$sched_pid" 2>/dev/null; then
    wait "$sched_pid"
    rc=$?
    [ "$stopping" -eq 0 ] || { say "scheduler stopped (exit $rc)"; sched_pid=""; break; }
    if [ "$rc" -eq 0 ]; then
      say "the scheduler stopped (exit 0: someone sent it SIGTERM); stopping"
      sched_pid=""
      break
    fi
    [ $((SECONDS - sched_t0)) -gt 60 ] && sched_starts=0
    if [ "$sched_starts" -ge 10 ]; then
      echo "btrl-sweep: error: the scheduler keeps dying (exit $rc); see $log_dir/scheduler.log" >&2
      break
    fi
    say "the scheduler exited with $rc; restarting it (it resumes from the database)"
    start_scheduler
  fi
  alive=0
  for p in "${step_pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=$((alive + 1)); done
  if [ "$alive" -eq 0 ]; then
    echo "btrl-sweep: error: every learner node's step has ended; see $log_dir/node-*.log" >&2
    break
  fi
  if [ $((SECONDS - last_report)) -ge 30 ]; then
    "$btrl" sweep status "$sweep_id" --db "$db" 2>/dev/null | head -2
    last_report=$SECONDS
  fi
done

stop_all
if [ "$result" -eq 0 ]; then
  failed=$(sql "SELECT COUNT(*) FROM runs WHERE sweep_id = $sweep_id AND status = 'failed'")
  done_runs=$(sql "SELECT COUNT(*) FROM runs WHERE sweep_id = $sweep_id AND status = 'finished'")
  say "sweep $sweep_id finished: $done_runs runs done, ${failed:-?} failed; results in $db"
  [ "${failed:-1}" = 0 ] || exit 1
  exit 0
fi
say "sweep $sweep_id not finished; submit the same command again to resume it (a stopped sweep is resumed too)"
exit 1
