#!/usr/bin/env bash
# Outside participants on a running sweep:
#   - an independent reader (types generated from idl/dds/btrl.idl by fastddsgen for this test, no
#     btrl library) reads episode summaries and learner status;
#   - a hostile peer publishes NaN and wrongly sized observations, a NaN-reward transition, unknown
#     run ids, stale placements, impossible policy versions, another protocol version and a second
#     worker with a taken id. Each is rejected and counted; the sweep's results equal `btrl train`;
#   - the same peer, as a local process of the same user, connects to the learner's same-host
#     channel socket: bytes that are no message get the connection closed, a NaN request a rejection.
# Usage: peers_e2e.sh path/to/btrl path/to/dds_peer
set -uo pipefail
BTRL="$1"
PEER="$2"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
XML="$SRC/deploy/dds/btrl_profiles.xml"
T=$(mktemp -d)
UP=""
trap '[ -n "$UP" ] && kill -TERM $UP 2>/dev/null; wait 2>/dev/null; rm -rf "$T"' EXIT
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }
D=$(( 190 + $$ % 40 ))  # service_e2e.sh uses 100..177

cat >"$T/one.pbtxt" <<'CFG'
name: "peers"
task: "obstacle2d"
methods: ["bt-sac"]
num_contexts: [3]
num_seeds: 1
episodes: 200
checkpoint_every: 50
evaluation { eval_every: 20 num_validation: 4 }
sac { batch_size: 32 learning_starts: 20 hidden: [32, 32] }
CFG
"$BTRL" train --contexts 3 --seed 0 --episodes 200 --validation 4 --eval-every 20 --hidden 32,32 \
  --batch-size 32 --learning-starts 20 --progress-every 0 --db "$T/train.db" >/dev/null 2>&1
results() {
  "$BTRL" sql --db "$1" --format csv "SELECT episode, mean_return, collisions, successes FROM curve ORDER BY episode"
  "$BTRL" sql --db "$1" --format csv "SELECT context_idx, episode_return, outcome, steps FROM evaluations ORDER BY context_idx"
}

"$BTRL" up --domain "$D" --db "$T/svc.db" --slots 1 --workers 2 >"$T/up.log" 2>&1 &
UP=$!
timeout 300 "$BTRL" sweep launch "$T/one.pbtxt" --wait --domain "$D" >"$T/launch.out" 2>"$T/launch.err" &
LAUNCH=$!
"$PEER" read "$D" 10 "$XML" >"$T/read.out" 2>"$T/read.err" &
READ=$!
"$PEER" hostile "$D" 10 "$XML" >"$T/hostile.out" 2>"$T/hostile.err" &
HOSTILE=$!
wait "$READ" "$HOSTILE"
if wait "$LAUNCH"; then
  results "$T/train.db" >"$T/a.csv"
  results "$T/svc.db" >"$T/b.csv"
  if cmp -s "$T/a.csv" "$T/b.csv" && [ "$(wc -l <"$T/a.csv")" -eq 17 ]; then
    pass "results under attack equal btrl train's"
  else
    fail "results differ under attack: $(diff "$T/a.csv" "$T/b.csv" | head -4)"
  fi
else
  fail "the sweep did not finish under attack: $(tail -3 "$T/launch.err"); $(tail -3 "$T/up.log")"
fi
read -r _ summaries _ train _ evals _ learners _ workers _ <"$T/read.out"
if [ "${summaries:-0}" -gt 0 ] && [ "${train:-0}" -gt 0 ] && [ "${evals:-0}" -gt 0 ] && [ "${learners:-0}" -ge 1 ]; then
  pass "an independent fastddsgen reader saw $summaries episode summaries ($train training, $evals evaluation) and learner status"
else
  fail "independent reader: $(cat "$T/read.out" "$T/read.err" | head -5)"
fi
line=$(grep '^learner' "$T/hostile.out" | head -1)
get() { echo "$line" | sed -n "s/.* $1 \([0-9]*\).*/\1/p"; }
if [ -n "$line" ] && [ "$(get malformed)" -ge 1 ] && [ "$(get unknown_run)" -ge 1 ] && [ "$(get stale)" -ge 1 ] &&
   [ "$(get future)" -ge 1 ]; then
  pass "hostile traffic rejected and counted by the learner ($line)"
else
  fail "hostile counters: $(cat "$T/hostile.out" "$T/hostile.err" | head -5)"
fi
local=$(grep '^local' "$T/hostile.out" | head -1)
read -r _ _ sockets _ closed _ nan_rejected <<<"$local"
if [ "${sockets:-0}" -ge 1 ] && [ "$closed" = "$sockets" ] && [ "$nan_rejected" = "$sockets" ]; then
  pass "a hostile local process on the same-host channel: no-message bytes closed, a NaN request rejected ($local)"
else
  fail "same-host channel under attack: ${local:-no line} $(head -3 "$T/hostile.err")"
fi
rejected=$(sed -n 's/.*"rejected_workers":\([0-9]*\).*/\1/p' "$T/svc.db.status.json")
if [ "${rejected:-0}" -ge 1 ]; then
  pass "a second worker with a taken id was refused ($rejected announces)"
else
  fail "taken worker id not refused: $(cat "$T/svc.db.status.json" | head -c 400)"
fi
grep -q "rejected" "$T/svc.db.logs/learner.log" && pass "rejections are logged" || fail "no rejection in the learner log"
[ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
echo "all peer checks passed"
