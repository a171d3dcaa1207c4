#!/usr/bin/env bash
# End-to-end tests of the sweep service as a user runs it (`btrl up` + `btrl sweep launch`), at
# tiny budgets:
#   1. equivalence: a one-run sweep with max_policy_lag 0 gives a curve and validation evaluation
#      identical to `btrl train` with the same options, with 1 worker and with 3 workers (their
#      requests on the same-host action channel), and with 3 workers over DDS only;
#   2. failures are invisible: a 3-run sweep during which a worker, the learner and the scheduler
#      are each SIGKILLed (and restarted by `btrl up`) ends with every run finished and results
#      identical to a fault-free sweep; episode counts show nothing lost or counted twice;
#   3. bad input: a malformed config is refused with the field named; no scheduler -> a clear
#      timeout naming the domain;
#   4. max_policy_lag 1: the sweep equals `btrl train --max-policy-lag 1` (2 workers);
#   5. stop / resume: a stopped sweep stays stopped across a scheduler SIGKILL (nothing runs, the
#      status says so), resumes on `btrl sweep resume` and ends identical to the fault-free sweep;
#   6. a lonely link is re-made: a scheduler with a waiting run that hears no learner or worker
#      re-creates its DDS participant after 20 s, a learner that hears no scheduler re-creates its
#      own after 8 s, and the sweep then runs on learner and worker started late, equal to
#      `btrl train`;
#   7. a sweep with observe_budget (the step-based AN also sees the way-point budget) equals
#      `btrl train --observe-budget` (K = 5, obstacle2d-forbidden).
# Each service uses its own DDS domain (shared memory + loopback only).
# Usage: service_e2e.sh path/to/btrl
set -uo pipefail
BTRL="$1"
T=$(mktemp -d)
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${PIDS[@]}"; do wait "$p" 2>/dev/null; done
  rm -rf "$T"
}
trap cleanup EXIT
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }
# Domains 100..177 (peers_e2e.sh uses 190..229), so tests that run in parallel never meet.
BASE_DOMAIN=$(( 100 + ($$ % 5) * 16 ))

cat >"$T/one.pbtxt" <<'CFG'
name: "e2e-one"
task: "obstacle2d"
methods: ["bt-sac"]
num_contexts: [3]
num_seeds: 1
base_seed: 4
episodes: 60
checkpoint_every: 25
evaluation { eval_every: 20 num_validation: 4 }
sac { batch_size: 32 learning_starts: 20 hidden: [32, 32] }
CFG

# The same run in one process.
"$BTRL" train --contexts 3 --seed 4 --episodes 60 --validation 4 --eval-every 20 --hidden 32,32 \
  --batch-size 32 --learning-starts 20 --progress-every 0 --db "$T/train.db" >/dev/null 2>"$T/train.err" ||
  fail "btrl train (reference): $(tail -3 "$T/train.err")"

results() {  # DB RUN_FILTER -> curve and evaluation rows without run ids
  "$BTRL" sql --db "$1" --format csv \
    "SELECT r.num_contexts, r.seed, c.episode, c.mean_return, c.collisions, c.successes FROM curve c JOIN runs r ON r.id = c.run_id ORDER BY r.num_contexts, r.seed, c.episode"
  "$BTRL" sql --db "$1" --format csv \
    "SELECT r.num_contexts, r.seed, e.context_idx, e.episode_return, e.outcome, e.steps FROM evaluations e JOIN runs r ON r.id = e.run_id ORDER BY r.num_contexts, r.seed, e.context_idx"
}

# start_up DOMAIN DB WORKERS [WINDOW [FLAG]]: runs `btrl up` in the background (train window WINDOW,
# default 1 as `btrl up`'s; FLAG one more flag of `btrl up`); echoes nothing, sets UP_PID. The 3-worker equivalence and the fault
# sweep use window 2, so the lease-ahead paths (and their recovery from a lost worker) stay tested.
start_up() {
  "$BTRL" up --domain "$1" --db "$2" --slots 2 --workers "$3" --train-window "${4:-1}" ${5:+"$5"} >"$T/up-$1.log" 2>&1 &
  UP_PID=$!
  PIDS+=("$UP_PID")
}
stop_up() {
  kill -TERM "$UP_PID" 2>/dev/null
  wait "$UP_PID" 2>/dev/null
}

results "$T/train.db" >"$T/train.csv"
# 1 and 3 workers on the same-host action channel, and 3 with every request over DDS
# (--no-local-channel: the path workers on other hosts take).
for setup in 1 3 3-dds; do
  workers=${setup%-dds}
  flag=
  d=$((BASE_DOMAIN + workers))
  if [ "$setup" = 3-dds ]; then
    flag=--no-local-channel
    d=$((BASE_DOMAIN + 2))
  fi
  start_up "$d" "$T/svc$setup.db" "$workers" $(( workers > 1 ? 2 : 1 )) $flag
  if timeout 300 "$BTRL" sweep launch "$T/one.pbtxt" --wait --domain "$d" >"$T/launch$setup.out" 2>"$T/launch$setup.err"; then
    results "$T/svc$setup.db" >"$T/svc$setup.csv"
    if [ -s "$T/train.csv" ] && cmp -s "$T/train.csv" "$T/svc$setup.csv" && [ "$(wc -l <"$T/train.csv")" -eq 10 ]; then
      pass "one-run sweep on btrl up with $workers worker(s)${flag:+ over DDS only} equals btrl train (curve and validation)"
    else
      fail "sweep with $workers worker(s) ${flag} differs from btrl train: $(diff "$T/train.csv" "$T/svc$setup.csv" | head -5)"
    fi
  else
    fail "sweep launch with $workers worker(s) $flag: $(tail -3 "$T/launch$setup.err") $(tail -5 "$T/up-$d.log")"
  fi
  stop_up
done
# The channel was what carried the requests: the learner listened, and no worker fell back for want of it.
if grep -q "same-host action channel" "$T/svc3.db.logs/learner.log" &&
   ! grep -q "over DDS only" "$T"/svc3.db.logs/worker-*.log &&
   ! grep -q "same-host action channel" "$T/svc3-dds.db.logs/learner.log"; then
  pass "workers used the same-host channel by default, and not with --no-local-channel"
else
  fail "same-host channel use: $(grep -h "channel\|DDS only" "$T"/svc3*.db.logs/*.log | head -4)"
fi
# The stored config names the build that ran it, and `btrl query config` gives back the file.
stamp=$("$BTRL" sql --db "$T/svc1.db" --format csv "SELECT substr(config_text, 1, 29) FROM sweeps" | tail -1)
if [ "$stamp" = "# recorded by btrl at commit " ] &&
   "$BTRL" query config --db "$T/svc1.db" --sweep 1 | cmp -s - "$T/one.pbtxt"; then
  pass "the sweep is stamped with its commit and btrl query config prints the file as launched"
else
  fail "commit stamp: '$stamp'; query config: $("$BTRL" query config --db "$T/svc1.db" --sweep 1 | diff - "$T/one.pbtxt" | head -3)"
fi

# 2. Faults.
cat >"$T/three.pbtxt" <<'CFG'
name: "e2e-faults"
task: "obstacle2d"
methods: ["bt-sac"]
num_contexts: [2, 3, 4]
num_seeds: 1
episodes: 150
checkpoint_every: 30
evaluation { eval_every: 20 num_validation: 4 }
sac { batch_size: 32 learning_starts: 20 hidden: [32, 32] }
CFG
d=$((BASE_DOMAIN + 10))
start_up "$d" "$T/clean.db" 2
timeout 300 "$BTRL" sweep launch "$T/three.pbtxt" --wait --domain "$d" >/dev/null 2>"$T/clean.err" ||
  fail "fault-free sweep: $(tail -3 "$T/clean.err")"
stop_up
results "$T/clean.db" >"$T/clean.csv"

d=$((BASE_DOMAIN + 11))
start_up "$d" "$T/faults.db" 2 2
timeout 400 "$BTRL" sweep launch "$T/three.pbtxt" --wait --domain "$d" >/dev/null 2>"$T/faults.err" &
LAUNCH=$!
PIDS+=("$LAUNCH")
pid_of() { pgrep -f -- "$1.*--domain $d( |$)" | head -1; }
sleep 6
kill -KILL "$(pid_of "btrl worker --id [^ ]*worker-0")" 2>/dev/null && echo "     killed a worker"
sleep 4
kill -KILL "$(pid_of "btrl-ml learner")" 2>/dev/null && echo "     killed the learner"
sleep 6
kill -KILL "$(pid_of "btrl scheduler")" 2>/dev/null && echo "     killed the scheduler"
if wait "$LAUNCH"; then
  results "$T/faults.db" >"$T/faults.csv"
  episodes=$("$BTRL" sql --db "$T/faults.db" --format csv "SELECT COUNT(*), COUNT(DISTINCT run_id || '/' || episode) FROM episodes" | tail -1)
  finished=$("$BTRL" sql --db "$T/faults.db" --format csv "SELECT COUNT(*) FROM runs WHERE status = 'finished'" | tail -1)
  restarts=$(grep -c "restarting" "$T/up-$d.log")
  if [ -s "$T/clean.csv" ] && cmp -s "$T/clean.csv" "$T/faults.csv" && [ "$episodes" = "450,450" ] &&
     [ "$finished" = "3" ] && [ "$restarts" -ge 3 ]; then
    pass "a sweep with a worker, the learner and the scheduler SIGKILLed ends identical to a fault-free one ($episodes episodes, $restarts restarts)"
  else
    fail "faulty sweep differs (episodes $episodes, finished $finished, restarts $restarts): $(diff "$T/clean.csv" "$T/faults.csv" | head -5)"
  fi
else
  fail "faulty sweep did not finish: $(tail -3 "$T/faults.err") / $(tail -5 "$T/up-$d.log")"
fi
stop_up

# 3. Bad input.
printf 'name: "bad"\ntask: "obstacle2d"\nmethods: ["ppo"]\nnum_contexts: [1]\n' >"$T/bad.pbtxt"
d=$((BASE_DOMAIN + 12))
start_up "$d" "$T/bad.db" 1
"$BTRL" sweep launch "$T/bad.pbtxt" --domain "$d" >"$T/out" 2>"$T/err"
rc=$?
if [ "$rc" -eq 2 ] && grep -q "methods\[0\]: 'ppo' is not a method" "$T/err"; then
  pass "a malformed sweep config is refused naming the field"
else
  fail "bad config: exit $rc, $(cat "$T/err")"
fi
stop_up
"$BTRL" sweep launch "$T/one.pbtxt" --domain $((BASE_DOMAIN + 13)) --timeout 3 >"$T/out" 2>"$T/err"
rc=$?
if [ "$rc" -eq 1 ] && grep -q "no scheduler answered on DDS domain $((BASE_DOMAIN + 13))" "$T/err"; then
  pass "no scheduler: a clear timeout naming the domain"
else
  fail "no scheduler: exit $rc, $(cat "$T/err")"
fi

# 4. A policy lag of 1, against the in-process loop with the same lag.
sed 's/^name: "e2e-one"/name: "e2e-lag"\nmax_policy_lag: 1/' "$T/one.pbtxt" >"$T/lag.pbtxt"
"$BTRL" train --contexts 3 --seed 4 --episodes 60 --validation 4 --eval-every 20 --hidden 32,32 \
  --batch-size 32 --learning-starts 20 --max-policy-lag 1 --progress-every 0 --db "$T/train-lag.db" \
  >/dev/null 2>"$T/train-lag.err" || fail "btrl train --max-policy-lag 1: $(tail -3 "$T/train-lag.err")"
results "$T/train-lag.db" >"$T/train-lag.csv"
d=$((BASE_DOMAIN + 14))
start_up "$d" "$T/lag.db" 2
if timeout 300 "$BTRL" sweep launch "$T/lag.pbtxt" --wait --domain "$d" >/dev/null 2>"$T/lag.err"; then
  results "$T/lag.db" >"$T/lag.csv"
  if [ -s "$T/train-lag.csv" ] && cmp -s "$T/train-lag.csv" "$T/lag.csv" && ! cmp -s "$T/train.csv" "$T/lag.csv"; then
    pass "max_policy_lag 1: the sweep equals btrl train --max-policy-lag 1 (and differs from lag 0)"
  else
    fail "max_policy_lag 1 differs from btrl train: $(diff "$T/train-lag.csv" "$T/lag.csv" | head -5)"
  fi
else
  fail "lag-1 sweep: $(tail -3 "$T/lag.err") $(tail -5 "$T/up-$d.log")"
fi
stop_up

# 5. Stop, a scheduler SIGKILL while stopped, resume.
d=$((BASE_DOMAIN + 15))
start_up "$d" "$T/stop.db" 1  # one worker: the whole sweep takes about 2 s here
episodes_in() { "$BTRL" sql --db "$T/stop.db" --format csv "SELECT COUNT(*) FROM episodes" 2>/dev/null | tail -1; }
if timeout 60 "$BTRL" sweep launch "$T/three.pbtxt" --domain "$d" >/dev/null 2>"$T/stop.err"; then
  # Stopped right after the launch: on a quiet machine the 450 episodes take about 2 s with one
  # worker (an episode here is 3 actions), so waiting for progress first can miss the sweep.
  "$BTRL" sweep stop 1 --domain "$d" >/dev/null 2>>"$T/stop.err" || fail "sweep stop: $(tail -2 "$T/stop.err")"
  kill -KILL "$(pid_of "btrl scheduler")" 2>/dev/null
  sleep 8  # btrl up restarts the scheduler; a stopped sweep must not move
  before=$(episodes_in)
  sleep 4
  after=$(episodes_in)
  status=$("$BTRL" sweep status 1 --db "$T/stop.db" 2>&1)
  # Its status counts every run's episodes still to come, and no rate.
  if [ "$before" = "$after" ] && grep -q "STOPPED" <<<"$status" && [ "$(grep -c "restarting" "$T/up-$d.log")" -ge 1 ] &&
     grep -Eq "episodes [0-9]+/450 \| 0\.0 episodes/s \| eta -" <<<"$status"; then
    pass "a stopped sweep stays stopped across a scheduler restart ($after episodes, status says STOPPED)"
  else
    fail "stopped sweep moved or status wrong: episodes $before -> $after; $status"
  fi
  "$BTRL" sweep resume 1 --domain "$d" >/dev/null 2>>"$T/stop.err" || fail "sweep resume: $(tail -2 "$T/stop.err")"
  for _ in $(seq 1 600); do
    [ "$("$BTRL" sql --db "$T/stop.db" --format csv "SELECT COUNT(*) FROM runs WHERE status = 'finished'" | tail -1)" = 3 ] && break
    sleep 0.5
  done
  results "$T/stop.db" >"$T/stop.csv"
  if cmp -s "$T/clean.csv" "$T/stop.csv"; then
    pass "the resumed sweep ends identical to the fault-free sweep"
  else
    fail "resumed sweep differs: $(diff "$T/clean.csv" "$T/stop.csv" | head -5)"
    echo "     btrl up's log, last 40 lines:"
    tail -40 "$T/up-$d.log" | sed 's/^/     | /'
  fi
else
  fail "stop/resume sweep launch: $(tail -3 "$T/stop.err")"
fi
stop_up

# 6. Lonely participants re-create themselves. The scheduler and a sweep first, nobody else; on
# another domain a learner alone.
d=$((BASE_DOMAIN + 4))
"$BTRL" scheduler --db "$T/lonely.db" --domain "$d" >"$T/lonely-scheduler.log" 2>&1 &
PIDS+=($!)
SCHED_PID=$!
"$(dirname "$BTRL")/btrl-ml" learner --slots 1 --id alone/learner --domain $((BASE_DOMAIN + 5)) >"$T/alone.log" 2>&1 &
PIDS+=($!)
ALONE_PID=$!
if timeout 60 "$BTRL" sweep launch "$T/one.pbtxt" --domain "$d" >/dev/null 2>"$T/lonely.err"; then
  for _ in $(seq 1 60); do grep -q "re-creating the DDS participant" "$T/lonely-scheduler.log" && break; sleep 0.5; done
  kill -TERM "$ALONE_PID" 2>/dev/null
  wait "$ALONE_PID" 2>/dev/null
  if grep -q "no learner or worker heard in the 2[0-9] s since the DDS participant was made, with 1 run(s) waiting" \
       "$T/lonely-scheduler.log" &&
     grep -q "no sweep status from any scheduler in the [0-9.]* s since the DDS participant was made" "$T/alone.log"; then
    pass "lonely: the scheduler re-created its participant after 20 s with a run waiting, a learner alone after 8 s"
  else
    fail "lonely: scheduler log: $(grep -i "re-creat" "$T/lonely-scheduler.log" | head -2); learner alone: $(tail -2 "$T/alone.log")"
  fi
  "$(dirname "$BTRL")/btrl-ml" learner --slots 2 --id late/learner --domain "$d" >"$T/late-learner.log" 2>&1 &
  PIDS+=($!)
  LATE_LEARNER=$!
  "$BTRL" worker --id late/worker-0 --domain "$d" >"$T/late-worker.log" 2>&1 &
  PIDS+=($!)
  LATE_WORKER=$!
  for _ in $(seq 1 240); do
    [ "$("$BTRL" sql --db "$T/lonely.db" --format csv "SELECT COUNT(*) FROM runs WHERE status = 'finished'" | tail -1)" = 1 ] && break
    sleep 0.5
  done
  results "$T/lonely.db" >"$T/lonely.csv"
  if cmp -s "$T/train.csv" "$T/lonely.csv"; then
    pass "after the re-creation the sweep ran on a learner and worker started late, equal to btrl train"
  else
    fail "late learner and worker: $(diff "$T/train.csv" "$T/lonely.csv" | head -3); scheduler: $(tail -5 "$T/lonely-scheduler.log")"
  fi
  kill -TERM "$LATE_WORKER" "$LATE_LEARNER" 2>/dev/null
  wait "$LATE_WORKER" "$LATE_LEARNER" 2>/dev/null
else
  fail "lonely sweep launch: $(tail -3 "$T/lonely.err")"
fi
kill -TERM "$SCHED_PID" 2>/dev/null
wait "$SCHED_PID" 2>/dev/null

# 7. observe_budget through the service.
sed -e 's/^name: "e2e-one"/name: "e2e-budget"\nobserve_budget: true\nnum_actions: [5]/' \
    -e 's/^task: "obstacle2d"/task: "obstacle2d-forbidden"/' "$T/one.pbtxt" >"$T/budget.pbtxt"
"$BTRL" train --task obstacle2d-forbidden --K 5 --observe-budget --contexts 3 --seed 4 --episodes 60 --validation 4 \
  --eval-every 20 --hidden 32,32 --batch-size 32 --learning-starts 20 --progress-every 0 --db "$T/train-budget.db" \
  >/dev/null 2>"$T/train-budget.err" || fail "btrl train --observe-budget: $(tail -3 "$T/train-budget.err")"
results "$T/train-budget.db" >"$T/train-budget.csv"
d=$((BASE_DOMAIN + 6))
start_up "$d" "$T/budget.db" 1
if timeout 300 "$BTRL" sweep launch "$T/budget.pbtxt" --wait --domain "$d" >/dev/null 2>"$T/budget.err"; then
  results "$T/budget.db" >"$T/budget.csv"
  if [ -s "$T/train-budget.csv" ] && cmp -s "$T/train-budget.csv" "$T/budget.csv"; then
    pass "observe_budget: the sweep equals btrl train --observe-budget (K = 5, obstacle2d-forbidden)"
  else
    fail "observe_budget sweep differs from btrl train: $(diff "$T/train-budget.csv" "$T/budget.csv" | head -5)"
  fi
else
  fail "observe_budget sweep: $(tail -3 "$T/budget.err") $(tail -5 "$T/up-$d.log")"
fi
stop_up

if [ "$fails" -gt 0 ]; then
  echo "$fails check(s) failed"
  exit 1
fi
echo "all service checks passed"
