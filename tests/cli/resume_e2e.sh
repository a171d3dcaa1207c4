#!/usr/bin/env bash
# Exact resume through the command a user runs: `btrl train --db` is killed with SIGKILL at a
# random moment after its first checkpoint, `btrl train --db --resume` finishes it, and its curve,
# evaluation and episode rows equal an uninterrupted run's byte for byte.
# Usage: resume_e2e.sh path/to/btrl
set -uo pipefail
BTRL="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"; [ -n "${pid:-}" ] && kill -9 "$pid" 2>/dev/null' EXIT
RUN=(--contexts 3 --episodes 600 --validation 4 --progress-every 0 --checkpoint-every 25)
fail() { echo "FAIL $1"; exit 1; }

# The uninterrupted run, with readers querying in a loop while it writes: every query succeeds,
# and every snapshot is whole — the episode rows end exactly at the newest checkpoint (rows are
# committed with checkpoints, in one transaction).
"$BTRL" train --db "$T/straight.db" "${RUN[@]}" >/dev/null 2>"$T/straight.err" &
pid=$!
queries=0
while kill -0 "$pid" 2>/dev/null; do
  if [ -f "$T/straight.db" ]; then
    if "$BTRL" query runs --db "$T/straight.db" --format csv >"$T/q.csv" 2>"$T/q.err"; then
      row=$(awk -F, 'NR == 2 { print $11 "," $12 }' "$T/q.csv")
      eps=${row%,*}; cp=${row#*,}
      if [ -n "$cp" ] && [ "$eps" != "$cp" ] && [ "$eps" != "600" ]; then
        fail "a reader saw $eps episode rows with the newest checkpoint at $cp"
      fi
      queries=$((queries + 1))
    elif [ "$queries" -gt 0 ] || ! grep -q "does not exist\|not a btrl results database\|no such table" "$T/q.err"; then
      # Only before the writer has created the schema may a query find no database; after the
      # first successful read every failure counts.
      fail "a reader failed while the run wrote: $(cat "$T/q.err")"
    fi
    if [ "$queries" -gt 0 ] && ! "$BTRL" query curves --db "$T/straight.db" --format json >/dev/null 2>"$T/c.err"; then
      fail "a curves reader failed while the run wrote: $(cat "$T/c.err")"
    fi
  fi
  sleep 0.02
done
wait "$pid" || fail "the writer failed while readers ran: $(cat "$T/straight.err")"
pid=
[ "$queries" -ge 5 ] || fail "only $queries reader queries ran"
echo "ok   $queries reader queries ran while the run wrote; all consistent, the writer never failed"

# Kill after the first checkpoint, at a random point (seeded by $RANDOM, printed for a re-run).
"$BTRL" train --db "$T/killed.db" "${RUN[@]}" >/dev/null 2>"$T/killed.err" &
pid=$!
for _ in $(seq 1 600); do
  cp=$("$BTRL" query runs --db "$T/killed.db" --format csv 2>/dev/null | awk -F, 'NR == 2 { print $12 }')
  [ -n "$cp" ] && [ "$cp" -ge 25 ] 2>/dev/null && break
  sleep 0.05
done
delay=$(awk -v r="$RANDOM" 'BEGIN { printf "%.2f", (r % 100) / 40 }')
sleep "$delay"
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
pid=
status=$("$BTRL" query runs --db "$T/killed.db" --format csv | awk -F, 'NR == 2 { print $9 }')
at=$("$BTRL" query runs --db "$T/killed.db" --format csv | awk -F, 'NR == 2 { print $12 }')
echo "killed ${delay}s after the first checkpoint; run status '$status', last checkpoint at episode $at"
[ "$status" = "finished" ] && fail "the run finished before the kill (make it longer)"

"$BTRL" db check --db "$T/killed.db" >"$T/check.out" 2>&1 || fail "db check after the kill: $(cat "$T/check.out")"
"$BTRL" train --db "$T/killed.db" "${RUN[@]}" --resume >/dev/null 2>"$T/resume.err" || fail "resume: $(cat "$T/resume.err")"
grep -q "resumed at episode $at" "$T/resume.err" || fail "did not resume from the checkpoint at $at: $(cat "$T/resume.err")"

for what in curves evals; do
  "$BTRL" query "$what" --db "$T/straight.db" --format csv >"$T/a.$what"
  "$BTRL" query "$what" --db "$T/killed.db" --format csv >"$T/b.$what"
  cmp -s "$T/a.$what" "$T/b.$what" || fail "$what differ after resume: $(diff "$T/a.$what" "$T/b.$what" | head -5)"
done
# Episodes without the worker and wall-time columns (they name the process and its timing).
"$BTRL" query episodes --db "$T/straight.db" --format csv | cut -d, -f1-13 >"$T/a.episodes"
"$BTRL" query episodes --db "$T/killed.db" --format csv | cut -d, -f1-13 >"$T/b.episodes"
[ "$(wc -l <"$T/a.episodes")" -eq 601 ] || fail "expected 600 episode rows"
cmp -s "$T/a.episodes" "$T/b.episodes" || fail "episodes differ after resume"
echo "ok   resumed run equals the uninterrupted one (curves, evaluations, 600 episodes)"
