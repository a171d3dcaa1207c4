#!/usr/bin/env bash
# End to end, a hardware worker over the robot bridge (docs/robot-bridge.md) against
# `btrl robot-sim`, as an operator would run it:
#   1. `btrl up` (scheduler, learner, one simulation worker) runs a small pivoting-hw sweep; with no
#      hardware worker attached nothing runs (the simulation worker never takes a pivoting-hw
#      episode);
#   2. `btrl robot-sim` starts separately, then a hardware worker attaches mid-sweep; a script
#      confirms each box with `btrl hw ready`; episodes flow through the bridge;
#   3. the bridge freezes mid-episode (robot-sim SIGSTOPped 1 s, during the approach AN1): the
#      worker aborts the episode naming the silent bridge and sends a stop, which the robot applies
#      when it wakes up (the motion holds);
#   4. the bridge dies mid-episode, after the policy was asked for the learned motions (robot-sim
#      SIGKILLed): the episode is aborted (its transitions were held back: the learner has none of
#      them and accepts the re-run); a new robot-sim starts 3 s later and the worker goes on;
#   5. the operator aborts an evaluation episode with `btrl hw abort`;
#   6. the second robot-sim cannot see the box (--hide-box-tilt): the worker asks the operator
#      whether the box stands after each episode, and the script answers with `btrl hw judge`
#      (yes on even boxes, no on odd ones), which the evaluations record;
#   7. the run finishes: 4 training episodes once each (nothing of the aborted ones recorded),
#      16 validation boxes, every episode by the hardware worker.
# Domains 200..215, shared memory + loopback only. Usage: hw_e2e.sh path/to/btrl
set -uo pipefail
BTRL="$1"
T=$(mktemp -d)
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -CONT "$p" 2>/dev/null; kill -TERM "$p" 2>/dev/null; done
  for p in "${PIDS[@]}"; do wait "$p" 2>/dev/null; done
  if [ "${KEEP:-0}" = 1 ]; then echo "kept $T"; else rm -rf "$T"; fi
}
trap cleanup EXIT
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }
D=$(( 200 + ($$ % 8) * 2 ))
ROBOT=e2e$$
export BTRL_HW_DIR="$T/signals" OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
# wait_for FILE PATTERN SECONDS: true once PATTERN (grep -E) appears in FILE.
wait_for() {
  local i
  for ((i = 0; i < $3 * 10; ++i)); do
    grep -qE "$2" "$1" 2>/dev/null && return 0
    sleep 0.1
  done
  return 1
}
count() { grep -cE "$2" "$1" 2>/dev/null || true; }
# wait_running N: the N-th "running on" line of the worker (an episode started on the robot).
wait_running() {
  local i
  for ((i = 0; i < 1200; ++i)); do
    [ "$(count "$T/hw.log" ': running on the')" -ge "$1" ] && return 0
    sleep 0.1
  done
  return 1
}

cat >"$T/hw.pbtxt" <<'CFG'
name: "hw-e2e"
task: "pivoting-hw"
methods: ["bt-sac"]
num_contexts: [4]
training_set: "pi_i"
context_order: "cycle"
num_seeds: 1
episodes: 4
checkpoint_every: 2
evaluation { eval_every: 0 }
sac { batch_size: 16 learning_starts: 6 hidden: [32, 32] }
CFG

"$BTRL" up --domain "$D" --db "$T/hw.db" --slots 1 --workers 1 >"$T/up.log" 2>&1 &
PIDS+=($!)
if timeout 60 "$BTRL" sweep launch "$T/hw.pbtxt" --domain "$D" >"$T/launch.out" 2>&1; then
  pass "a pivoting-hw sweep launched on btrl up (domain $D)"
else
  fail "sweep launch: $(cat "$T/launch.out") $(tail -5 "$T/up.log")"
  exit 1
fi
sleep 4
n=$("$BTRL" sql --db "$T/hw.db" --format csv "SELECT count(*) FROM episodes" 2>/dev/null | tail -1)
if [ "${n:-x}" = 0 ]; then pass "without a hardware worker no pivoting-hw episode ran (the simulation worker took none)"
else fail "episodes before a hardware worker attached: '$n'"; fi

"$BTRL" robot-sim --domain "$D" --robot-id "$ROBOT" --report-every 2 >"$T/sim1.log" 2>&1 &
SIM=$!
PIDS+=($SIM)
"$BTRL" worker --hardware --robot "$ROBOT" --id hw-e2e --domain "$D" --no-stdin >"$T/hw.log" 2>&1 &
PIDS+=($!)
# The operator: confirm every box the worker asks for.
# When the robot cannot see the box, judge it: yes on an even evaluation context, no on an odd
# one (training episodes: yes), once per question.
(asked=0
while :; do
  [ -e "$BTRL_HW_DIR/$ROBOT.ready" ] || "$BTRL" hw ready --robot "$ROBOT" 2>/dev/null
  n=$(grep -c 'Does it stand on its end' "$T/hw.log" 2>/dev/null)
  if [ "${n:-0}" -gt "$asked" ]; then
    ctx=$(grep 'Does it stand on its end' "$T/hw.log" | tail -1 | grep -oE 'evaluation on context [0-9]+' | grep -oE '[0-9]+$')
    if [ -n "$ctx" ] && [ $((ctx % 2)) -eq 1 ]; then "$BTRL" hw judge no --robot "$ROBOT"; else "$BTRL" hw judge yes --robot "$ROBOT"; fi
    asked=$n
  fi
  sleep 0.3
done) &
PIDS+=($!)

if wait_for "$T/hw.log" 'training episode 0: (failure|success|safety_stop)' 120; then
  pass "a hardware worker attached mid-sweep ran training episode 0 through the bridge"
else
  fail "no episode finished on the hardware worker: $(tail -5 "$T/hw.log")"
fi
if wait_for "$T/sim1.log" 'box placed: 12.2 cm' 5; then pass "the worker placed training box 12.2 cm (pi_i's first) on the robot"
else fail "no box placement reached robot-sim: $(tail -3 "$T/sim1.log")"; fi

# 3. Freeze the bridge during the approach (AN1: no action asked of the learner yet).
k=$(( $(count "$T/hw.log" ': running on the') + 1 ))
wait_running "$k" || fail "episode $k never started"
sleep 1.0
kill -STOP "$SIM"
if wait_for "$T/hw.log" 'ABORTED \(the robot bridge is silent: the last state of robot .* arrived [0-9.]+ ms ago, the limit is 100.0 ms\); nothing of it is recorded' 5; then
  pass "a frozen bridge aborts the episode naming the silence"
else
  fail "no abort on a frozen bridge: $(tail -5 "$T/hw.log")"
fi
sleep 1
stops=$(count "$T/sim1.log" 'stop from hw-e2e')
kill -CONT "$SIM"
# The worker sent its stops (the silence, the abort) while the robot slept; they are delivered
# reliably when it wakes, the newest applied.
for ((i = 0; i < 50; ++i)); do [ "$(count "$T/sim1.log" 'stop from hw-e2e')" -gt "$stops" ] && break; sleep 0.1; done
if [ "$(count "$T/sim1.log" 'stop from hw-e2e')" -gt "$stops" ]; then
  pass "the robot applied the worker's stop when the link came back (the motion holds): $(grep 'stop from hw-e2e' "$T/sim1.log" | tail -1)"
else
  fail "the robot got no stop: $(tail -5 "$T/sim1.log")"
fi

# 4. Kill the bridge during an episode past its approach (the policy was asked: the learned
# motion lifts the finger), start another 3 s later.
k=$(( $(count "$T/hw.log" ': running on the') + 1 ))
wait_running "$k" || fail "episode $k never started"
lifted=0
for ((i = 0; i < 150; ++i)); do
  tail -1 "$T/hw.log" | grep -qE 'finger \(0\.[0-9]+, 0\.(0[4-9]|[1-9])' && { lifted=1; break; }
  sleep 0.1
done
[ "$lifted" = 1 ] && pass "episode $k reached a learned motion (finger lifted) before the kill" ||
  echo "     (episode $k showed no lift within 15 s; killing anyway)"
kill -KILL "$SIM"
wait "$SIM" 2>/dev/null
aborts=$(count "$T/hw.log" 'ABORTED')
if wait_for "$T/hw.log" 'waiting for robot' 5 && [ "$aborts" -ge 1 ]; then
  sleep 0.5
  [ "$(count "$T/hw.log" 'ABORTED \(the robot bridge is silent')" -ge 2 ] &&
    pass "a killed bridge aborts the episode; the worker waits for the robot" ||
    fail "second abort missing: $(tail -5 "$T/hw.log")"
else
  fail "no abort/wait after the bridge died: $(tail -5 "$T/hw.log")"
fi
sleep 3
"$BTRL" robot-sim --domain "$D" --robot-id "$ROBOT" --report-every 2 --hide-box-tilt >"$T/sim2.log" 2>&1 &
SIM=$!
PIDS+=($SIM)
if wait_for "$T/hw.log" "robot '$ROBOT' is back" 20; then pass "a new bridge is picked up"
else fail "the worker did not see the new bridge: $(tail -5 "$T/hw.log")"; fi

# 5. The operator aborts an evaluation episode past its approach (`btrl hw abort`).
if wait_for "$T/hw.log" 'evaluation on context [0-9]+: running on the' 300; then
  sleep 4
  "$BTRL" hw abort --robot "$ROBOT"
  if wait_for "$T/hw.log" 'ABORTED \(aborted by the operator \(btrl hw abort\)\); nothing of it is recorded' 5; then
    pass "btrl hw abort stops an episode; nothing of it is recorded"
  else
    fail "btrl hw abort had no effect: $(tail -3 "$T/hw.log")"
  fi
else
  fail "no evaluation episode started: $(tail -3 "$T/hw.log")"
fi

# 7. The run finishes.
st=""
for ((i = 0; i < 600; ++i)); do
  st=$("$BTRL" sql --db "$T/hw.db" --format csv "SELECT status FROM runs WHERE id = 1" 2>/dev/null | tail -1)
  [ "$st" = finished ] || [ "$st" = failed ] && break
  sleep 1
done
if [ "$st" = finished ]; then pass "the pivoting-hw run finished"
else fail "run status '$st': $(tail -5 "$T/hw.log") $(grep -i error "$T/hw.db.logs/scheduler.log" | tail -3)"; fi
eps=$("$BTRL" sql --db "$T/hw.db" --format csv "SELECT count(*), count(DISTINCT episode), min(episode), max(episode), sum(worker = 'hw-e2e') FROM episodes WHERE run_id = 1" | tail -1)
if [ "$eps" = "4,4,0,3,4" ]; then pass "4 training episodes recorded once each, all by the hardware worker (the aborted ones not at all)"
else fail "episodes (count, distinct, min, max, by hw-e2e): $eps"; fi
evs=$("$BTRL" sql --db "$T/hw.db" --format csv "SELECT count(*), count(DISTINCT context_idx) FROM evaluations WHERE run_id = 1" | tail -1)
if [ "$evs" = "16,16" ]; then pass "evaluated on all 16 boxes through the bridge"
else fail "evaluations (count, distinct boxes): $evs"; fi
# 6. The evaluations after the second robot-sim came were judged by the operator's script.
judged=$(grep -c 'Does it stand on its end' "$T/hw.log")
bad=$("$BTRL" sql --db "$T/hw.db" --format csv "SELECT count(*) FROM evaluations WHERE run_id = 1 AND context_idx % 2 = 1 AND outcome = 'success'" | tail -1)
if [ "${judged:-0}" -ge 1 ] && [ "$bad" = 0 ]; then
  pass "a robot that cannot see the box: the operator judged $judged episode(s) (btrl hw judge), no odd box recorded as a success"
else
  fail "operator judgement: $judged question(s), $bad odd box(es) recorded as success; $(grep -E 'judg' "$T/hw.log" | tail -2)"
fi
if grep -q 'run 1' "$T/hw.db.logs/worker-0.log" 2>/dev/null; then fail "the simulation worker touched run 1: $(grep 'run 1' "$T/hw.db.logs/worker-0.log" | head -2)"
else pass "the simulation worker ran no pivoting-hw episode"; fi
lat=$(grep -oE 'round trip \(command -> echoed state\) p50 [0-9.]+ ms, p99 [0-9.]+ ms' "$T/hw.log" | tail -1)
echo "     bridge $lat; robot-sim: $(grep -oE 'real-time factor [0-9.]+; step lateness p50 [0-9]+ us, p99 [0-9]+ us' "$T/sim2.log" | tail -1)"
[ "$fails" -eq 0 ] && echo "hw_e2e: all passed" || echo "hw_e2e: $fails failed"
exit $((fails > 0))
