#!/usr/bin/env bash
# deploy/slurm/btrl-sweep.sbatch on a real Slurm: a private Slurm 22.05 cluster of two nodes on
# this machine (tests/slurm/private_cluster.sh: munged, slurmctld and a slurmd per node on
# localhost with their own key, config, state and ports) runs the README's quick sweep
# (deploy/configs/quick.pbtxt: 10 runs, 3000 episodes) with DDS-Security on:
#   1. submitted on two nodes, it finishes (COMPLETED, exit 0): the scheduler on btrl-n0, the
#      learner and workers on btrl-n1 through srun, every run's curve and
#      validation in the database, per-process logs and an identity per process; the scheduler
#      answers the operator's identity and no client without a certificate;
#   2. submitted again on one node and a fresh database and scancel'ed mid-sweep: every btrl process stops
#      (nothing is left running), the database holds part of the sweep; the same command submitted
#      again resumes it (no second sweep) and ends with curves and validation evaluations identical
#      to the uninterrupted run;
#   3. a finished sweep submitted again runs nothing; one of the same name with another config is
#      refused;
#   4. an allocation with fewer cores than the learner slots asked for fails before anything starts,
#      with a message naming the numbers;
#   5. a discovery server together with DDS-Security is refused before anything starts.
# The two-node job discovers by unicast peers (BTRL_DDS_PEERS from the nodes' NodeAddr).
# DDS domains 80..99. Exit 77 (skipped) only when the Slurm or munge binaries are missing.
# SLURM_TEST_KEEP=DIR keeps the job outputs, logs and databases (copied to DIR).
# Usage: slurm_sweep.sh path/to/btrl
set -uo pipefail
BTRL="$(readlink -f "$1")"
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
SBATCH_SCRIPT="$(readlink -f "$HERE/../../deploy/slurm/btrl-sweep.sbatch")"
# shellcheck source=tests/slurm/private_cluster.sh
. "$HERE/private_cluster.sh"

missing=$(cluster_missing)
if [ -n "$missing" ]; then
  echo "SKIP: Slurm / munge binaries missing ($missing); apt-get install slurmctld slurmd slurm-client munge"
  exit 77
fi
[ "$(id -u)" -eq 0 ] || { echo "SKIP: the private Slurm cluster runs slurmd and munged as root / munge"; exit 77; }

T=$(mktemp -d /tmp/btrl-slurm.XXXXXX)
chmod 0755 "$T"  # munged (user munge) must reach its directories below
W="$T/work"
mkdir -p "$W"

# The processes of the jobs: every one names a path under $W (db, PKI, logs) on its command line;
# the Slurm daemons and munged use $T/slurm only.
mine() { pgrep -f -- "$W/"; }
kill_mine() {
  local p
  for p in $(mine); do kill -TERM "$p" 2>/dev/null; done
  sleep 1
  for p in $(mine); do kill -KILL "$p" 2>/dev/null; done
}
cleanup() {
  cluster_stop
  kill_mine
  [ -n "${SLURM_TEST_KEEP:-}" ] && mkdir -p "$SLURM_TEST_KEEP" && cp -r "$W" "$T/slurm/log" "$SLURM_TEST_KEEP/"
  rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 143' TERM INT  # a timeout's SIGTERM still runs cleanup
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }

free_ports() {  # three consecutive free TCP ports (slurmctld, two slurmd), from this shell's pid
  local p
  for ((k = 0; k < 200; k++)); do
    p=$((20000 + (($$ + 3 * k) % 20000)))
    if [ -z "$(ss -Hltn "( sport = :$p or sport = :$((p + 1)) or sport = :$((p + 2)) )" 2>/dev/null)" ]; then
      echo "$p"
      return 0
    fi
  done
  return 1
}
PORT=$(free_ports) || { echo "FAIL no three free ports for slurmctld and slurmd"; exit 1; }
D=$((80 + ($$ % 5) * 4))  # this run uses D..D+3, all in 80..99
CPUS=$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)  # nproc obeys OMP_NUM_THREADS

if ! cluster_start "$T/slurm" "$PORT" 2; then
  echo "FAIL the private Slurm cluster did not start (ports $PORT..$((PORT + 2)))"
  tail -5 "$T/slurm/log/"*.log 2>/dev/null
  exit 1
fi
pass "private Slurm cluster: munged, slurmctld :$PORT, slurmd :$((PORT + 1)) and :$((PORT + 2)), nodes btrl-n0 and btrl-n1 idle with $CPUS CPUs each"

QUICK="$(readlink -f "$HERE/../../deploy/configs/quick.pbtxt")"

# submit DB DOMAIN [sbatch options...] -> job id
submit() {
  local db="$1" domain="$2"
  shift 2
  sbatch --parsable -D "$W" -o "$W/job-%j.out" "$@" \
    --export="ALL,BTRL_BIN=$BTRL,BTRL_DB=$db,BTRL_DDS_DOMAIN=$domain,BTRL_DDS_SECURITY=$W/pki${SUBMIT_EXPORT:-}" \
    "$SBATCH_SCRIPT" "${SUBMIT_CONFIG:-$QUICK}"
}
results() {  # DB -> curve and evaluation rows without run ids
  "$BTRL" sql --db "$1" --format csv \
    "SELECT r.num_contexts, r.seed, c.episode, c.mean_return, c.collisions, c.successes FROM curve c JOIN runs r ON r.id = c.run_id ORDER BY r.num_contexts, r.seed, c.episode"
  "$BTRL" sql --db "$1" --format csv \
    "SELECT r.num_contexts, r.seed, e.context_idx, e.episode_return, e.outcome, e.steps FROM evaluations e JOIN runs r ON r.id = e.run_id ORDER BY r.num_contexts, r.seed, e.context_idx"
}
count() { "$BTRL" sql --db "$1" --format csv "$2" 2>/dev/null | tail -1; }
settle() {  # until the cluster has no job and no process of this test is left (or 40 s)
  for _ in $(seq 1 80); do
    [ -z "$(squeue -h -o %i 2>/dev/null)" ] && [ -z "$(mine)" ] && return 0
    sleep 0.5
  done
  return 1
}

# 1. An uninterrupted sweep on two nodes.
t0=$SECONDS
# Both Slurm nodes are this machine, so the job takes btrl_local (BTRL_DDS_PROFILE) instead of
# the multi-node default btrl_net: with btrl_net under load, a worker's first action request can
# go out before the learner's reader has matched it (DDS-Security handshakes over UDP) and is lost;
# the worker then waits its 30 s --action-timeout (seen here; docs/slurm.md, "btrl_net").
job=$(SUBMIT_EXPORT=",BTRL_DDS_PROFILE=btrl_local" submit "$W/clean.db" "$D" -N2 --ntasks-per-node=1 -c "$CPUS") ||
  fail "sbatch refused the job"
for _ in $(seq 1 300); do  # the scheduler is up once the sweep is in the database
  [ "$(count "$W/clean.db" "SELECT COUNT(*) FROM sweeps")" = 1 ] 2>/dev/null && break
  case "$(job_field "$job" JobState)" in RUNNING|PENDING|CONFIGURING) ;; *) break ;; esac
  sleep 0.2
done
# The same request with the job's operator identity is answered (reachable); without a
# certificate it is not. 45 s: under the full suite at -j2 (netns and service tests beside the
# job) the secure handshake once took longer than 20 s; alone it answers in about a second.
"$BTRL" sweep resume 1 --domain "$D" --timeout 45 --dds-security "$W/pki" \
  --dds-identity operator >"$W/operator.out" 2>"$W/operator.err"
rc_op=$?
"$BTRL" sweep resume 1 --domain "$D" --timeout 3 >"$W/intruder.out" 2>"$W/intruder.err"
rc=$?
if [ "$rc_op" -ne 1 ] && [ "$rc" -eq 1 ] && grep -q "no scheduler answered" "$W/intruder.err"; then
  pass "the job's scheduler answers the operator identity ($(cat "$W/operator.out" "$W/operator.err" | head -1)) and no client without a certificate"
else
  fail "operator exit $rc_op ($(cat "$W/operator.err")), client without a certificate exit $rc ($(cat "$W/intruder.err" "$W/intruder.out"))"
fi
wait_job "$job" 400
state="$JOB_STATE"
t_clean=$((SECONDS - t0))
exit_code=$(job_field "$job" ExitCode)
finished=$(count "$W/clean.db" "SELECT COUNT(*) FROM runs WHERE status = 'finished'")
curve=$(count "$W/clean.db" "SELECT COUNT(*) FROM curve")
evals=$(count "$W/clean.db" "SELECT COUNT(*) FROM evaluations")
logs="$W/clean.db.logs/job-$job"
if [ "$state" = COMPLETED ] && [ "$exit_code" = "0:0" ] && [ "$finished" = 10 ] && [ "$curve" -ge 30 ] 2>/dev/null &&
   [ "$evals" -ge 10 ] && grep -q "scheduler on btrl-n0" "$W/job-$job.out" &&
   grep -q "learner nodes: btrl-n1 ($CPUS cores: $CPUS slots, $((CPUS + 1)) workers)" "$W/job-$job.out" &&
   grep -q "profile btrl_local" "$W/job-$job.out" &&
   grep -q "discovery by unicast announcements to BTRL_DDS_PEERS=127.0.0.1$" "$W/job-$job.out"; then
  pass "sbatch -N2 btrl-sweep.sbatch: job $job COMPLETED in ${t_clean}s (scheduler on btrl-n0, learner + $((CPUS + 1)) workers on btrl-n1 through srun; DDS-Security, discovery by unicast to the nodes' NodeAddr), 10 runs of the quick sweep, $curve curve points, $evals validation episodes"
else
  fail "uninterrupted job $job: state $state, exit $exit_code, runs finished $finished, curve $curve, evals $evals: $(tail -5 "$W/job-$job.out" 2>/dev/null)"
  for f in "$logs/scheduler.log" "$logs/btrl-n1/learner.log" "$logs/btrl-n1/worker-0.log"; do
    echo "     $f, last 25 lines:"
    tail -25 "$f" 2>/dev/null | sed 's/^/     | /'
  done
  # Not left to hold the cluster (and the checks below) to the test's timeout.
  case "$state" in RUNNING*|PENDING*|CONFIGURING*) scancel "$job"; wait_job "$job" 60 ;; esac
fi
if [ -s "$logs/scheduler.log" ] && [ -s "$logs/btrl-n1/learner.log" ] && [ -s "$logs/node-btrl-n1.log" ] &&
   [ "$(find "$logs/btrl-n1" -name 'worker-*.log' | wc -l)" -eq $((CPUS + 1)) ] && [ ! -e "$logs/btrl-n0" ]; then
  pass "logs per process in <db>.logs/job-$job: scheduler, btrl-n1/learner, $((CPUS + 1)) btrl-n1/worker-*, node-btrl-n1"
else
  fail "logs missing under $logs: $(cd "$logs" 2>/dev/null && find . -name '*.log' | tr '\n' ' ')"
fi
ids=$("$BTRL" pki list "$W/pki" 2>&1)
if grep -q "^learner-btrl-n1 .*valid" <<<"$ids" && grep -q "^worker-btrl-n1-0 .*valid" <<<"$ids" &&
   grep -q "^scheduler .*valid" <<<"$ids" && grep -q "DDS-Security on" "$W/job-$job.out"; then
  pass "DDS-Security on: the job made a CA and an identity per process ($(grep -c valid <<<"$ids") valid)"
else
  fail "identities: $ids / $(grep btrl-sweep "$W/job-$job.out" | head -5)"
fi
settle || fail "after job $job: still running: $(squeue -h 2>/dev/null) $(mine | tr '\n' ' ')"
results "$W/clean.db" >"$W/clean.csv"

# 2. scancel mid-sweep, then the same command again.
job=$(submit "$W/cut.db" $((D + 1)) -N1 -w btrl-n0 -c "$CPUS") || fail "sbatch refused the job"
running() { case "$(job_field "$job" JobState)" in RUNNING|PENDING|CONFIGURING) return 0 ;; esac; return 1; }
for _ in $(seq 1 300); do
  [ "$(count "$W/cut.db" "SELECT COUNT(*) FROM episodes")" -ge 40 ] 2>/dev/null && break
  running || break
  sleep 0.2
done
episodes=$(count "$W/cut.db" "SELECT COUNT(*) FROM episodes")
scancel "$job"
wait_job "$job" 60
state="$JOB_STATE"
if settle; then
  pass "scancel of job $job ($episodes of 3000 episodes committed): $state, no btrl process left"
else
  fail "after scancel of $job: still running: $(squeue -h 2>/dev/null) / $(mine | xargs -r ps -o pid,args -p)"
fi
logs="$W/cut.db.logs/job-$job"
if grep -q "stop signal" "$W/job-$job.out" && grep -q "btrl-node btrl-n0: stopped" "$logs/node-btrl-n0.log" &&
   ! grep -q "SIGKILL" "$logs/node-btrl-n0.log" && [ "$(grep -c "stopped (exit 0)" "$logs/node-btrl-n0.log")" -eq $((CPUS + 2)) ] &&
   grep -q "scheduler stopped (exit 0)" "$W/job-$job.out"; then
  pass "on scancel the batch script, the scheduler, the learner and every worker stopped cleanly on SIGTERM (exit 0)"
else
  fail "unclean stop: $(grep -h "btrl-sweep\|btrl-node" "$W/job-$job.out" "$logs/node-btrl-n0.log" | tail -8)"
fi
unfinished=$(count "$W/cut.db" "SELECT COUNT(*) FROM sweeps WHERE finished_at IS NULL")
[ "$unfinished" = 1 ] || fail "the cancelled sweep should be unfinished in the database (got $unfinished unfinished)"

job2=$(submit "$W/cut.db" $((D + 2)) -N1 -w btrl-n0 -c "$CPUS") || fail "sbatch refused the resubmission"
wait_job "$job2" 400
state="$JOB_STATE"
results "$W/cut.db" >"$W/cut.csv"
sweeps=$(count "$W/cut.db" "SELECT COUNT(*) FROM sweeps")
if [ "$state" = COMPLETED ] && [ "$(job_field "$job2" ExitCode)" = "0:0" ] && [ "$sweeps" = 1 ] &&
   grep -q "unfinished" "$W/job-$job2.out" && [ -s "$W/clean.csv" ] && cmp -s "$W/clean.csv" "$W/cut.csv"; then
  pass "resubmitted (job $job2): the sweep resumed and ended identical to the uninterrupted two-node run (curves and validation)"
else
  fail "resumed sweep (job $job2): state $state, sweeps $sweeps: $(diff "$W/clean.csv" "$W/cut.csv" | head -5) $(tail -4 "$W/job-$job2.out")"
fi
settle || fail "after job $job2: still running: $(squeue -h 2>/dev/null) $(mine | tr '\n' ' ')"

# 3. A finished sweep submitted again.
job=$(submit "$W/clean.db" $((D + 3)) -N1 -w btrl-n0 -c "$CPUS")
wait_job "$job" 60
state="$JOB_STATE"
if [ "$state" = COMPLETED ] && grep -q "has already finished; nothing to do" "$W/job-$job.out" &&
   [ ! -d "$W/clean.db.logs/job-$job/btrl-n0" ] && [ ! -d "$W/clean.db.logs/job-$job/btrl-n1" ]; then
  pass "a finished sweep submitted again: nothing runs"
else
  fail "finished sweep resubmitted: $state, $(tail -3 "$W/job-$job.out")"
fi

# ... and the same sweep name with another config is refused.
sed 's/^episodes: 300$/episodes: 301/' "$QUICK" >"$W/quick-changed.pbtxt"
job=$(SUBMIT_CONFIG="$W/quick-changed.pbtxt" submit "$W/clean.db" $((D + 3)) -N1 -w btrl-n0 -c "$CPUS")
wait_job "$job" 60
state="$JOB_STATE"
if [ "$state" = FAILED ] && [ "$(job_field "$job" ExitCode)" = "2:0" ] &&
   grep -q "already holds a sweep 'quick' (id 1) with a different config" "$W/job-$job.out"; then
  pass "the same sweep name with a different config is refused, naming the database and the sweep"
else
  fail "changed config: $state $(job_field "$job" ExitCode): $(cat "$W/job-$job.out")"
fi

# 4. Too few cores.
job=$(SUBMIT_EXPORT=",BTRL_SLOTS_PER_NODE=2" submit "$W/small.db" "$D" -N1 -w btrl-n0 -n1 -c1)
wait_job "$job" 60
state="$JOB_STATE"
if [ "$state" = FAILED ] && [ "$(job_field "$job" ExitCode)" = "2:0" ] &&
   grep -q "node btrl-n0 has 1 allocated core(s), fewer than the job needs there: 2 learner slot(s)" "$W/job-$job.out" &&
   [ ! -e "$W/small.db" ]; then
  pass "an allocation with fewer cores than learner slots: $(grep -o 'error: .*(one core each)' "$W/job-$job.out")"
else
  fail "too few cores: $state $(job_field "$job" ExitCode): $(cat "$W/job-$job.out")"
fi

# 5. A discovery server with DDS-Security on is refused (Fast DDS 2.9's server cannot join the
# security handshake; nothing would be discovered).
job=$(SUBMIT_EXPORT=",BTRL_DDS_PROFILE=btrl_net,BTRL_DDS_DISCOVERY_SERVER=127.0.0.1:11811" submit "$W/ds.db" "$D" -N1 -w btrl-n0 -c "$CPUS")
wait_job "$job" 60
state="$JOB_STATE"
if [ "$state" = FAILED ] && [ "$(job_field "$job" ExitCode)" = "2:0" ] &&
   grep -q "error: a discovery server (127.0.0.1:11811) with DDS-Security on" "$W/job-$job.out" && [ ! -e "$W/ds.db" ]; then
  pass "a discovery server together with DDS-Security is refused before anything starts, naming the ways out"
else
  fail "discovery server + security: $state $(job_field "$job" ExitCode): $(cat "$W/job-$job.out")"
fi

settle
left=$(mine)
if [ -z "$left" ] && [ -z "$(squeue -h 2>/dev/null)" ]; then
  pass "nothing of the sweeps is left running"
else
  fail "left running: $(echo "$left" | xargs -r ps -o pid,args -p)"
fi

if [ "$fails" -gt 0 ]; then
  echo "$fails check(s) failed; job outputs:"
  tail -n 15 "$W"/job-*.out
  exit 1
fi
echo "all Slurm checks passed"
