#!/usr/bin/env bash
# End-to-end checks of `btrl train`, `btrl rollout` and `btrl bench` at tiny budgets: results are
# byte-identical for the same seed, and bad input fails with a clear message and exit code 2.
# Usage: cli_e2e.sh path/to/btrl
set -uo pipefail
BTRL="$1"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }

# expect_error NAME EXPECTED_CODE PATTERN -- command...
expect_error() {
  local name="$1" code="$2" pattern="$3"
  shift 4
  "$@" >"$T/out" 2>"$T/err"
  local rc=$?
  if [ "$rc" -eq "$code" ] && grep -q -- "$pattern" "$T/err"; then
    pass "$name"
  else
    fail "$name (exit $rc, stderr: $(head -c 300 "$T/err"))"
  fi
}

TINY=(--contexts 3 --episodes 60 --validation 4 --hidden 32,32 --batch-size 32 --learning-starts 20
      --progress-every 0)

# Determinism: the same command and seed twice -> byte-identical curve and evaluation output.
for method in bt-sac sac bt-sac-episode bt-bo; do
  "$BTRL" train --method "$method" "${TINY[@]}" --format jsonl --out "$T/a_$method" >"$T/a.jsonl" 2>/dev/null
  "$BTRL" train --method "$method" "${TINY[@]}" --format jsonl --out "$T/b_$method" >"$T/b.jsonl" 2>/dev/null
  if cmp -s "$T/a.jsonl" "$T/b.jsonl" && cmp -s "$T/a_$method/curve.csv" "$T/b_$method/curve.csv" &&
     cmp -s "$T/a_$method/evaluation.csv" "$T/b_$method/evaluation.csv" &&
     [ "$(grep -c '"type":"curve"' "$T/a.jsonl")" -eq 4 ] && [ "$(grep -c '"type":"eval"' "$T/a.jsonl")" -eq 4 ]; then
    pass "train --method $method is byte-identical for the same seed"
  else
    fail "train --method $method is not deterministic"
  fi
done
"$BTRL" train "${TINY[@]}" --seed 1 --format jsonl >"$T/c.jsonl" 2>/dev/null
"$BTRL" train "${TINY[@]}" --seed 0 --format jsonl >"$T/d.jsonl" 2>/dev/null
if cmp -s "$T/c.jsonl" "$T/d.jsonl"; then fail "different seeds gave identical output"; else pass "different seeds differ"; fi

# Text output names the summary figures.
"$BTRL" train "${TINY[@]}" >"$T/text.out" 2>"$T/text.err"
if grep -q "^summary validation_mean_return=" "$T/text.out" && grep -q "episodes/s" "$T/text.err"; then
  pass "train prints the summary and its speed"
else
  fail "train text output"
fi

# Rollout: a path over the obstacle succeeds with the return computed by hand in
# workers/sim/obstacle2d_episode_test.cc; CSV lists every way-point.
"$BTRL" rollout --context 0.2,0.1,0.4 --theta 0.3,0.25,0.3,0,0.2,-0.25 >"$T/roll.out" 2>&1
if grep -q "outcome=success steps=123" "$T/roll.out" && grep -q "^transition 3 " "$T/roll.out"; then
  pass "rollout prints the AN sequence, transitions and outcome"
else
  fail "rollout trace: $(cat "$T/roll.out")"
fi
"$BTRL" rollout --context 0.2,0.1,0.4 --theta 0.3,0.25,0.3,0,0.2,-0.25 --csv >"$T/roll.csv"
if [ "$(head -1 "$T/roll.csv")" = "step,x,z,d,reward,an" ] && [ "$(wc -l <"$T/roll.csv")" -eq 124 ]; then
  pass "rollout --csv lists the 123 way-points"
else
  fail "rollout --csv"
fi
"$BTRL" rollout --context 0.2,0.1,0.4 --theta 0.9,0.25,0.3,0,0.2,-0.25 >"$T/clip.out" 2>"$T/clip.err"
if [ $? -eq 0 ] && grep -q "theta 1.dx = 0.9 is outside \[-0.5, 0.5\]; clipped to 0.5" "$T/clip.err"; then
  pass "a theta outside its bounds is clipped with a warning"
else
  fail "theta clipping: $(cat "$T/clip.err")"
fi

# Bad input: clear message, exit 2.
expect_error "unknown task" 2 "unknown task 'maze'" -- "$BTRL" train --task maze
expect_error "unknown method" 2 "unknown method 'ppo'" -- "$BTRL" train --method ppo
expect_error "unknown flag" 2 "unknown flag --contxts" -- "$BTRL" train --contxts 3
expect_error "a flat time limit on bt-sac" 2 "--flat-time-limit is for --method sac" -- "$BTRL" train --flat-time-limit observed
expect_error "an unknown flat time limit" 2 "--flat-time-limit must be bootstrap or observed" -- "$BTRL" train --method sac --flat-time-limit never
expect_error "a flat action bound on bt-sac" 2 "--flat-action-bound is for --method sac" -- "$BTRL" train --flat-action-bound 0.5
expect_error "bad number" 2 "--episodes: expected an integer" -- "$BTRL" train --episodes lots
expect_error "K out of range" 2 "K = 3..6" -- "$BTRL" train --K 9
expect_error "out-of-range context" 2 "context w_o = 0.5 is outside \[0.05, 0.3\]" -- "$BTRL" rollout --context 0.2,0.5,0.4
expect_error "wrong theta count" 2 "--theta needs 6 values (1.dx,1.dz,2.dx,2.dz,3.dx,3.dz), got 2" -- "$BTRL" rollout --context 0.2,0.1,0.4 --theta 0.1,0.2
expect_error "non-numeric theta" 2 "'abc' is not a finite number" -- "$BTRL" rollout --context 0.2,0.1,0.4 --theta abc
expect_error "flat sac on the forbidden task" 2 "has no flat (BT-free) environment" -- "$BTRL" train --method sac --task obstacle2d-forbidden
printf '<root BTCPP_format="4"><BehaviorTree ID="T"><Sequence><MoveRelativ dx="1"/></Sequence></BehaviorTree></root>' >"$T/bad.xml"
expect_error "malformed tree file" 2 "bad.xml:1" -- "$BTRL" rollout --tree "$T/bad.xml" --context 0.2,0.1,0.4
expect_error "unknown command" 2 "unknown command 'trian'" -- "$BTRL" trian
printf 'task: "obstacle2d"\nmethods: ["bt-sac", "ppo"]\nnum_contexts: [5]\n' >"$T/bad_method.pbtxt"
expect_error "sweep config: bad method" 2 "methods\[1\]: 'ppo' is not a method" -- "$BTRL" config "$T/bad_method.pbtxt"
printf 'task: "obstacle2d"\nnum_contexts: [5\n' >"$T/bad_syntax.pbtxt"
expect_error "sweep config: syntax error" 2 "bad_syntax.pbtxt:3:1" -- "$BTRL" config "$T/bad_syntax.pbtxt"
expect_error "nothing to resume" 2 "nothing to resume" -- "$BTRL" train "${TINY[@]}" --db "$T/none.db" --resume
expect_error "resume needs a database" 2 "need --db" -- "$BTRL" train --resume
"$BTRL" train "${TINY[@]}" --db "$T/one.db" >/dev/null 2>&1
expect_error "unknown run id" 2 "run 42" -- "$BTRL" train "${TINY[@]}" --db "$T/one.db" --resume --run 42
expect_error "query an unknown run" 2 "run 42 does not exist" -- "$BTRL" query curves --db "$T/one.db" --run 42
printf 'not a database at all, just some bytes that are long enough to look like a header......' >"$T/junk.db"
cp "$T/junk.db" "$T/junk.orig"
expect_error "a corrupted file" 1 "is not a btrl results database" -- "$BTRL" query runs --db "$T/junk.db"
cmp -s "$T/junk.db" "$T/junk.orig" && pass "the corrupted file is untouched" || fail "the corrupted file changed"
"$BTRL" config "$SRC/deploy/configs/table1.pbtxt" >"$T/table1.out" 2>&1
if grep -q "ok, 50 runs" "$T/table1.out"; then
  pass "the Table 1 BT-SAC sweep config expands into 50 runs"
else
  fail "table1.pbtxt"
fi

# Bench runs end to end at tiny budgets (its figures are for `btrl bench`, not for tests).
if "$BTRL" bench --seconds 0.2 --sac-steps 6 >"$T/bench.out" 2>&1 &&
   grep -q "sac.explicit_gradients" "$T/bench.out" && grep -q "rollout.waypoints_per_s" "$T/bench.out" &&
   grep -q "replay.bytes_per_transition   61.0" "$T/bench.out"; then
  pass "bench prints every figure"
else
  fail "bench: $(cat "$T/bench.out")"
fi

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
