#!/usr/bin/env bash
# `btrl report` as a user runs it: a tiny `btrl train --db` run, then its report (Table 1, the
# learning-curve figure, index.html); bad input fails with a clear message and exit code 2.
# Usage: report_e2e.sh path/to/btrl
set -uo pipefail
BTRL="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }

"$BTRL" train --contexts 3 --episodes 60 --validation 4 --hidden 32,32 --batch-size 32 --learning-starts 20 \
  --progress-every 0 --db "$T/r.db" >/dev/null 2>"$T/train.err" || { echo "train failed: $(cat "$T/train.err")"; exit 1; }

if command -v gnuplot >/dev/null 2>&1; then
  "$BTRL" report --db "$T/r.db" --sweep 1 --out "$T/rep" >"$T/out" 2>"$T/err"
  rc=$?
  if [ $rc -eq 0 ] && grep -q "open $T/rep/index.html" "$T/out" && [ -s "$T/rep/fig4a.svg" ] && [ -s "$T/rep/fig4a.png" ] &&
     grep -q '^| 3 | [-0-9]* ± – | ' "$T/rep/table1.md" && grep -q '<img src="fig4a.svg"' "$T/rep/index.html"; then
    pass "report writes Table 1, Fig. 4a and index.html"
  else
    fail "report (exit $rc): $(cat "$T/out" "$T/err") $(cat "$T/rep/table1.md" 2>/dev/null)"
  fi
else
  echo "skip report with figures: gnuplot is not installed (deploy/install-deps.sh installs gnuplot-nox)"
fi
"$BTRL" report --db "$T/r.db" --sweep 1 --out "$T/nofig" --no-figures >"$T/out" 2>"$T/err"
if [ $? -eq 0 ] && [ -s "$T/nofig/fig4a.gp" ] && [ ! -e "$T/nofig/fig4a.svg" ] && grep -q "run ./plot.sh" "$T/out"; then
  pass "report --no-figures writes the data and scripts only"
else
  fail "report --no-figures: $(cat "$T/out" "$T/err")"
fi

# expect_error NAME EXPECTED_CODE PATTERN -- command...
expect_error() {
  local name="$1" code="$2" pattern="$3"
  shift 4
  "$@" >"$T/out" 2>"$T/err"
  local rc=$?
  if [ "$rc" -eq "$code" ] && grep -q -- "$pattern" "$T/err"; then pass "$name"; else
    fail "$name (exit $rc, stderr: $(head -c 300 "$T/err"))"
  fi
}
expect_error "unknown sweep" 2 "sweep 9 does not exist" -- "$BTRL" report --db "$T/r.db" --sweep 9 --out "$T/x"
expect_error "missing --sweep" 2 "--sweep ID is required" -- "$BTRL" report --db "$T/r.db" --out "$T/x"
expect_error "a bad sweep list" 2 "'x' is not a sweep id" -- "$BTRL" report --db "$T/r.db" --sweep 1,x --out "$T/x"
expect_error "missing --out" 2 "--out DIR is required" -- "$BTRL" report --db "$T/r.db" --sweep 1
expect_error "missing database" 2 "does not exist" -- "$BTRL" report --db "$T/none.db" --sweep 1 --out "$T/x"
[ ! -e "$T/x" ] && [ ! -e "$T/none.db" ] && pass "bad input writes nothing" || fail "bad input left files behind"

[ "$fails" -eq 0 ] && echo "all report checks passed" || echo "$fails report check(s) failed"
exit $(( fails > 0 ))
