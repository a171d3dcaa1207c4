#!/usr/bin/env bash
# A sweep with DDS-Security on, as a user runs it: `btrl pki init`, `btrl up --dds-security DIR`
# (which issues each child's identity with its role's permissions), `btrl sweep launch` as the
# operator identity. Checks: (d) the sweep finishes with a curve and validation identical to
# `btrl train`; (a) a client without a certificate cannot reach the scheduler; (b) a worker's
# identity may not publish sweep requests (access control refuses the writer). DDS domain 232.
# Usage: secure_sweep.sh path/to/btrl
set -uo pipefail
BTRL="$1"
T=$(mktemp -d)
UP=""
cleanup() {
  [ -n "$UP" ] && kill -TERM "$UP" 2>/dev/null && wait "$UP" 2>/dev/null
  rm -rf "$T"
}
trap cleanup EXIT
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }
D=232

"$BTRL" pki init "$T/pki" >/dev/null || { echo "FAIL btrl pki init"; exit 1; }
cat >"$T/one.pbtxt" <<'CFG'
name: "secure-one"
task: "obstacle2d"
methods: ["bt-sac"]
num_contexts: [3]
num_seeds: 1
base_seed: 2
episodes: 40
checkpoint_every: 20
evaluation { eval_every: 20 num_validation: 4 }
sac { batch_size: 32 learning_starts: 20 hidden: [32, 32] }
CFG
results() {
  "$BTRL" sql --db "$1" --format csv \
    "SELECT c.episode, c.mean_return, c.collisions FROM curve c ORDER BY c.episode"
  "$BTRL" sql --db "$1" --format csv \
    "SELECT e.context_idx, e.episode_return, e.outcome, e.steps FROM evaluations e ORDER BY e.context_idx"
}
"$BTRL" train --contexts 3 --seed 2 --episodes 40 --validation 4 --eval-every 20 --hidden 32,32 \
  --batch-size 32 --learning-starts 20 --progress-every 0 --db "$T/train.db" >/dev/null 2>"$T/train.err" ||
  fail "btrl train (reference): $(tail -3 "$T/train.err")"
results "$T/train.db" >"$T/train.csv"

"$BTRL" up --domain $D --db "$T/svc.db" --slots 1 --workers 2 --dds-security "$T/pki" >"$T/up.log" 2>&1 &
UP=$!
for _ in $(seq 1 100); do [ -s "$T/pki/identities/operator/permissions.p7s" ] && break; sleep 0.1; done  # up issues them
if timeout 240 "$BTRL" sweep launch "$T/one.pbtxt" --wait --domain $D --dds-security "$T/pki" \
     --dds-identity operator >/dev/null 2>"$T/launch.err"; then
  results "$T/svc.db" >"$T/svc.csv"
  if [ -s "$T/train.csv" ] && cmp -s "$T/train.csv" "$T/svc.csv"; then
    pass "a sweep with DDS-Security on equals btrl train (authenticated, encrypted, access-controlled)"
  else
    fail "secure sweep differs from btrl train: $(diff "$T/train.csv" "$T/svc.csv" | head -5)"
  fi
else
  fail "secure sweep: $(tail -3 "$T/launch.err") / $(tail -5 "$T/svc.db.logs/scheduler.log" 2>/dev/null)"
fi
"$BTRL" pki list "$T/pki" >"$T/ids" 2>&1
if grep -q "worker-1" "$T/ids" && grep -q "operator" "$T/ids"; then
  pass "btrl up issued an identity per child (scheduler, learner, workers, operator)"
else
  fail "identities: $(cat "$T/ids")"
fi

"$BTRL" sweep launch "$T/one.pbtxt" --domain $D --timeout 4 >"$T/out" 2>"$T/err"
rc=$?
if [ "$rc" -eq 1 ] && grep -q "no scheduler answered" "$T/err"; then
  pass "a client without a certificate cannot reach the secure scheduler"
else
  fail "unauthenticated client: exit $rc, $(cat "$T/err")"
fi
"$BTRL" sweep launch "$T/one.pbtxt" --domain $D --timeout 4 --dds-security "$T/pki" --dds-identity worker-0 \
  >"$T/out" 2>"$T/err"
rc=$?
if [ "$rc" -ne 0 ] && grep -q "permissions may not grant" "$T/err"; then
  pass "a worker identity may not publish sweep requests"
else
  fail "worker identity launching: exit $rc, $(cat "$T/err")"
fi
"$BTRL" sweep launch "$T/one.pbtxt" --domain $D --dds-security "$T/pki" --dds-identity nobody >"$T/out" 2>"$T/err"
rc=$?
if [ "$rc" -ne 0 ] && grep -q "identities/nobody" "$T/err"; then
  pass "a missing certificate file is named"
else
  fail "missing identity: exit $rc, $(cat "$T/err")"
fi

if [ "$fails" -gt 0 ]; then
  echo "$fails check(s) failed"
  exit 1
fi
echo "all secure-sweep checks passed"
