#!/usr/bin/env bash
# One learner node of a btrl sweep on Slurm: started by btrl-sweep.sbatch as one `srun` task per
# node. Runs `btrl learner` (SLOTS slots) and WORKERS `btrl worker` processes on this node as its
# children, each logging to LOG_DIR/<node>/<process>.log; restarts a child that dies unexpectedly
# (at most 10 times within a minute, as `btrl up` does); on SIGTERM or SIGINT (scancel, the end of the
# sweep, the time limit) stops the workers, then the learner, each with SIGTERM, and exits 0 once
# they have all exited (SIGKILL after 20 s).
#
# Usage (from btrl-sweep.sbatch): btrl-node.sh LOG_DIR, the rest from the environment it exports:
#   BTRL_BIN            the btrl binary (btrl-ml beside it)
#   BTRL_NODE_SLOTS     learner slots on this node
#   BTRL_NODE_WORKERS   workers on this node
#   BTRL_JOB_DDS_ARGS   the DDS flags every process gets (--domain D --dds-profile P)
#   BTRL_JOB_PKI        a `btrl pki` directory, or empty for no DDS-Security; identities
#                       learner-<node> and worker-<node>-<i> must exist in it
set -uo pipefail

node="${SLURMD_NODENAME:-$(hostname -s)}"
[ "$#" -eq 1 ] || { echo "usage: btrl-node.sh LOG_DIR (the job's log directory)" >&2; exit 2; }
: "${BTRL_BIN:?}" "${BTRL_NODE_SLOTS:?}" "${BTRL_NODE_WORKERS:?}" "${BTRL_JOB_DDS_ARGS:?}"
log_dir="$1/$node"
mkdir -p "$log_dir" || { echo "btrl-node $node: cannot create $log_dir" >&2; exit 1; }
read -r -a dds_args <<<"$BTRL_JOB_DDS_ARGS"
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}" OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
# The processes get their identity by flag; a stray $BTRL_DDS_SECURITY must not override it.
unset BTRL_DDS_SECURITY BTRL_DDS_IDENTITY

names=() cmds=() pids=() starts=() restarts=()
add() {  # NAME IDENTITY ARGS...
  local name="$1" identity="$2"
  shift 2
  local sec=()
  [ -n "${BTRL_JOB_PKI:-}" ] && sec=(--dds-security "$BTRL_JOB_PKI" --dds-identity "$identity")
  names+=("$name")
  cmds+=("$(printf '%q ' "$BTRL_BIN" "$@" "${dds_args[@]}" "${sec[@]}")")
  pids+=("")
  starts+=(0)
  restarts+=(0)
}
spawn() {  # INDEX
  local i="$1"
  eval "exec ${cmds[$i]}" >>"$log_dir/${names[$i]}.log" 2>&1 &
  pids[$i]=$!
  starts[$i]=$SECONDS
  echo "btrl-node $node: started ${names[$i]} (pid ${pids[$i]})"
}

add learner "learner-$node" learner --slots "$BTRL_NODE_SLOTS" --id "$node/learner"
for ((w = 0; w < BTRL_NODE_WORKERS; w++)); do
  add "worker-$w" "worker-$node-$w" worker --id "$node/worker-$w"
done

stopping=0
on_signal() { stopping=1; }
trap on_signal TERM INT

for i in "${!names[@]}"; do spawn "$i"; done
echo "btrl-node $node: learner ($BTRL_NODE_SLOTS slots) and $BTRL_NODE_WORKERS workers; logs in $log_dir"

status=0
while [ "$stopping" -eq 0 ]; do
  sleep 1 &
  wait $! 2>/dev/null
  [ "$stopping" -eq 0 ] || break
  for i in "${!names[@]}"; do
    p="${pids[$i]}"
    [ -n "$p" ] && ! kill -0 "$p" 2>/dev/null || continue
    wait "$p"
    rc=$?
    pids[$i]=""
    [ "$stopping" -eq 0 ] || break
    if [ "$rc" -eq 0 ]; then
      # A clean exit is a stop someone asked for (a SIGTERM straight to the process): leave it.
      echo "btrl-node $node: ${names[$i]} exited cleanly; not restarting it"
      continue
    fi
    [ $((SECONDS - starts[i])) -gt 60 ] && restarts[$i]=0
    restarts[$i]=$((restarts[i] + 1))
    if [ "${restarts[$i]}" -gt 10 ]; then
      echo "btrl-node $node: ${names[$i]} keeps dying (10 restarts within a minute); see $log_dir/${names[$i]}.log" >&2
      status=1
      stopping=1
      break
    fi
    echo "btrl-node $node: ${names[$i]} exited with $rc; restarting it (see $log_dir/${names[$i]}.log)" >&2
    sleep 0.2
    spawn "$i"
  done
done

# Workers first, then the learner.
for ((i = ${#names[@]} - 1; i >= 0; i--)); do
  [ -n "${pids[$i]}" ] && kill -TERM "${pids[$i]}" 2>/dev/null
done
deadline=$((SECONDS + 20))
for i in "${!names[@]}"; do
  p="${pids[$i]}"
  [ -n "$p" ] || continue
  while kill -0 "$p" 2>/dev/null && [ "$SECONDS" -lt "$deadline" ]; do sleep 0.1; done
  if kill -0 "$p" 2>/dev/null; then
    echo "btrl-node $node: ${names[$i]} (pid $p) did not stop within 20 s of SIGTERM; SIGKILL" >&2
    kill -KILL "$p" 2>/dev/null
    status=1
  fi
  wait "$p"
  rc=$?
  echo "btrl-node $node: ${names[$i]} stopped (exit $rc)"
done
echo "btrl-node $node: stopped"
exit "$status"
