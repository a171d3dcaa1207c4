#!/usr/bin/env bash
# `btrl pki` from the command line: init, issue per role, list, check, revoke, and the errors a user
# gets for bad input (each names what was wrong). No DDS.
#   usage: pki_cli.sh path/to/btrl
set -u
BTRL=${1:?usage: pki_cli.sh path/to/btrl}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }
# expect NAME CODE PATTERN -- command...: exit code CODE and PATTERN in stdout+stderr.
expect() {
  local name=$1 code=$2 pattern=$3
  shift 4
  "$@" >"$T/out" 2>&1
  local rc=$?
  if [ "$rc" -eq "$code" ] && grep -q -- "$pattern" "$T/out"; then
    pass "$name"
  else
    fail "$name (exit $rc, wanted $code and '$pattern'):"
    sed 's/^/    /' "$T/out"
  fi
}

D=$T/pki
expect "init makes a CA" 0 "created the CA" -- "$BTRL" pki init "$D"
[ "$(stat -c %a "$D/ca.key.pem")" = 600 ] && pass "the CA key is 0600" || fail "the CA key is $(stat -c %a "$D/ca.key.pem")"
expect "init refuses an existing CA" 2 "already holds a CA" -- "$BTRL" pki init "$D"
expect "issue a worker" 0 "publish:  rt/btrl/act/request rt/btrl/episode/summary rt/btrl/transitions rt/btrl/worker/status" \
  -- "$BTRL" pki issue "$D" w1 --role worker --days 30
expect "issue a learner" 0 "role learner" -- "$BTRL" pki issue "$D" l1 --role learner
expect "issue a reader" 0 "role reader" -- "$BTRL" pki issue "$D" r1 --role reader
expect "an unknown role is named" 2 "unknown role 'admin'" -- "$BTRL" pki issue "$D" x --role admin
expect "a missing role is named" 2 "--role is required" -- "$BTRL" pki issue "$D" x
expect "a bad name is named" 2 "identity name 'a/b'" -- "$BTRL" pki issue "$D" a/b --role worker
expect "a second certificate for a name is refused" 2 "revoke it first" -- "$BTRL" pki issue "$D" w1 --role worker
expect "issue without a CA names the missing file" 2 "nowhere/ca.key.pem is missing" -- "$BTRL" pki issue "$T/nowhere" w1 --role worker
expect "check a valid identity prints the properties" 0 "dds.sec.crypto.plugin = builtin.AES-GCM-GMAC" -- "$BTRL" pki check "$D" w1
expect "check names a missing certificate" 2 "identities/ghost/cert.pem is missing" -- "$BTRL" pki check "$D" ghost
rm "$D/identities/l1/key.pem"
expect "check names a missing private key" 2 "identities/l1/key.pem is missing" -- "$BTRL" pki check "$D" l1
expect "an expired certificate is refused by check" 1 "expired on" -- bash -c "'$BTRL' pki issue '$D' old --role worker --days 0 >/dev/null && '$BTRL' pki check '$D' old"
expect "revoke" 0 "revoked w1" -- "$BTRL" pki revoke "$D" w1
expect "a revoked certificate is refused by check" 1 "revoked (serial" -- "$BTRL" pki check "$D" w1
expect "revoking twice names the name" 2 "no valid certificate named 'w1'" -- "$BTRL" pki revoke "$D" w1
expect "a revoked name can be issued again" 0 "issued w1" -- "$BTRL" pki issue "$D" w1 --role worker
expect "check the re-issued identity" 0 "w1: ok" -- "$BTRL" pki check "$D" w1
expect "list shows revoked, expired and valid" 0 "revoked" -- "$BTRL" pki list "$D"
grep -q "^old .*expired$" "$T/out" && pass "list marks the expired one" || fail "list does not mark the expired one"
[ "$(grep -c ' valid$' "$T/out")" = 3 ] && pass "list has 3 valid identities" || fail "list: $(cat "$T/out")"
cp "$D/identities/r1/permissions.p7s" "$T/p.p7s"
sed -i 's#rt/btrl/sweep/status#rt/btrl/weights#' "$D/identities/r1/permissions.p7s"
expect "tampered permissions are refused" 1 "is not signed by the CA" -- "$BTRL" pki check "$D" r1
expect "an unknown action is named" 2 "unknown action 'frobnicate'" -- "$BTRL" pki frobnicate

if [ "$fails" -ne 0 ]; then
  echo "$fails check(s) failed"
  exit 1
fi
echo "all pki CLI checks passed"
