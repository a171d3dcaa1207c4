#!/usr/bin/env bash
# A sweep across four "hosts" (Linux network namespaces joined by veth links to a bridge in a fifth,
# "switch" namespace), as on a cluster without multicast:
#   host s: `fastdds discovery` (the discovery server) + `btrl scheduler` + the `btrl sweep` client
#   host l: `btrl learner`
#   host a, host b: one `btrl worker` each
# Every process uses the UDPv4-only profile btrl_udp and finds the others through the discovery
# server ($BTRL_DDS_DISCOVERY_SERVER): the namespaces share /dev/shm, so shared memory would
# bypass the links and prove nothing. Checks:
#   1. a participant that cannot reach the discovery server fails with its address and a timeout;
#   2. mid-sweep, host a's link is pulled (the switch side set down) for 9 s: host a is cut off
#      (the scheduler reports its worker silent: the link really carries its traffic) while host
#      b's worker goes on; the link comes back and host a's worker
#      is given work again (new episodes by it in the database, alive in the scheduler's status);
#   3. the sweep finishes, and its curve and validation evaluation equal those of the same config
#      run on one host (`btrl up` in one namespace, shared memory + loopback), max_policy_lag 0.
# With --secure (and a fifth host c outside the peer list) the same sweep runs with DDS-Security on and multicast switched off on every link,
# discovering by unicast announcements to the four hosts ($BTRL_DDS_PEERS; Fast DDS 2.9's discovery
# server cannot join the security handshake). No link is pulled; instead it checks that a client
# with the operator's certificate reaches the scheduler across the links, that one without a
# certificate does not, and that without the peers nothing is found (multicast really is off).
# With --learner-cut the learner's host l loses its link instead (8 s, once the sweep has committed
# a checkpoint): the scheduler reports the learner lost and sends its runs back to their last
# checkpoint; the link comes back, the learner is heard again and takes the runs up, and the
# sweep ends equal to the one-host sweep with every episode committed once.
# It prints both sweeps' wall times. Namespaces are named per pid and removed on exit, processes
# are stopped by pid. Exit 77 (CTest's SKIP_RETURN_CODE) where network namespaces are not permitted.
# DDS domains 65..71 (plain), 72..79 (--secure), 59..64 (--learner-cut).
# Usage: netns_sweep.sh path/to/btrl [--no-fault | --secure | --learner-cut]   (--no-fault: no link pulled; for the bench)
set -uo pipefail
BTRL="$1"
FAULT=1
SECURE=0
LCUT=0
[ "${2:-}" = "--no-fault" ] && FAULT=0
[ "${2:-}" = "--secure" ] && FAULT=0 && SECURE=1
[ "${2:-}" = "--learner-cut" ] && FAULT=0 && LCUT=1
SKIP=77
T=$(mktemp -d)
P="btrl$$"                      # namespace prefix, unique per test process
NETS=(s l a b)                  # the hosts
[ "$SECURE" = 1 ] && NETS+=(c)  # c (10.77.0.5): a host outside the peer list, for the probes
ALL_NS=()
PIDS=()
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }
log() { echo "     $1"; }

cleanup() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; done
  local deadline=$((SECONDS + 10))
  for p in "${PIDS[@]}"; do
    while kill -0 "$p" 2>/dev/null && [ $SECONDS -lt $deadline ]; do sleep 0.1; done
    kill -KILL "$p" 2>/dev/null
    wait "$p" 2>/dev/null
  done
  for ns in "${ALL_NS[@]}"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null; done  # only ours live there
    ip netns del "$ns" 2>/dev/null
  done
  rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

skip() { echo "SKIP: $1"; exit $SKIP; }
command -v ip >/dev/null || skip "iproute2 (ip) is not installed"
command -v fastdds >/dev/null || { echo "FAIL fastdds (fastdds-tools) is not installed"; exit 1; }
[ -x "$(dirname "$BTRL")/btrl-ml" ] || { echo "FAIL no btrl-ml beside $BTRL (build the btrl-ml target)"; exit 1; }
if ! ip netns add "$P-probe" 2>"$T/probe.err"; then
  skip "network namespaces are not permitted here: $(cat "$T/probe.err")"
fi
ip netns del "$P-probe"

# The network: 10.77.0.0/24, host s at .1, l at .2, a at .3, b at .4; a bridge in $P-sw.
SW="$P-sw"
ip netns add "$SW" && ALL_NS+=("$SW") || { echo "FAIL ip netns add $SW"; exit 1; }
ip -n "$SW" link add br0 type bridge && ip -n "$SW" link set br0 up || { echo "FAIL bridge"; exit 1; }
i=1
for h in "${NETS[@]}"; do
  ns="$P-$h"
  ip netns add "$ns" && ALL_NS+=("$ns") || { echo "FAIL ip netns add $ns"; exit 1; }
  ip -n "$SW" link add "p$h" type veth peer name eth0 netns "$ns" &&
    ip -n "$SW" link set "p$h" master br0 && ip -n "$SW" link set "p$h" up &&
    ip -n "$ns" addr add "10.77.0.$i/24" dev eth0 && ip -n "$ns" link set eth0 up &&
    ip -n "$ns" link set lo up || { echo "FAIL veth for host $h"; exit 1; }
  i=$((i + 1))
done
ip netns add "$P-one" && ALL_NS+=("$P-one") && ip -n "$P-one" link set lo up || { echo "FAIL ip netns add $P-one"; exit 1; }
SERVER=10.77.0.1:11811
PEERS=10.77.0.1,10.77.0.2,10.77.0.3,10.77.0.4
if [ "$SECURE" = 1 ]; then D=$((72 + $$ % 8)); elif [ "$LCUT" = 1 ]; then D=$((59 + $$ % 6)); else D=$((65 + $$ % 7)); fi

# ip netns exec "$P-HOST" "${ENV[@]}" CMD: CMD on host HOST with the service environment (exec, so
# $! is CMD's own pid). sec NAME: the security flags of identity NAME (none without --secure).
NET=(--dds-profile btrl_udp)
if [ "$SECURE" = 1 ]; then
  ENV=(env OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 BTRL_DDS_DOMAIN=$D BTRL_DDS_PEERS=$PEERS)
  # Multicast off: the switch floods no multicast to any port (no IGMP snooping, so every group is
  # unregistered, and unregistered multicast is flooded nowhere), and the hosts' links say so.
  ip -n "$SW" link set br0 type bridge mcast_snooping 0 || { echo "FAIL bridge mcast_snooping 0"; exit 1; }
  for h in "${NETS[@]}"; do
    ip -n "$SW" link set "p$h" type bridge_slave mcast_flood off || { echo "FAIL mcast_flood off on p$h"; exit 1; }
    ip -n "$P-$h" link set eth0 multicast off
  done
  "$BTRL" pki init "$T/pki" >/dev/null || { echo "FAIL btrl pki init"; exit 1; }
  for id in scheduler:scheduler operator:scheduler learner:learner worker-a:worker worker-b:worker; do
    "$BTRL" pki issue "$T/pki" "${id%%:*}" --role "${id##*:}" >/dev/null || { echo "FAIL btrl pki issue $id"; exit 1; }
  done
else
  ENV=(env OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 BTRL_DDS_DOMAIN=$D BTRL_DDS_DISCOVERY_SERVER=$SERVER)
fi
sec() { [ "$SECURE" = 1 ] && echo "--dds-security $T/pki --dds-identity $1"; }

cat >"$T/sweep.pbtxt" <<'CFG'
name: "netns"
task: "obstacle2d"
methods: ["bt-sac"]
num_contexts: [2, 3]
num_seeds: 1
base_seed: 5
episodes: 4000
checkpoint_every: 400
evaluation { eval_every: 400 num_validation: 4 }
sac { batch_size: 32 learning_starts: 20 hidden: [32, 32] }
CFG
results() {
  "$BTRL" sql --db "$1" --format csv \
    "SELECT r.num_contexts, r.seed, c.episode, c.mean_return, c.collisions, c.successes FROM curve c JOIN runs r ON r.id = c.run_id ORDER BY r.num_contexts, r.seed, c.episode"
  "$BTRL" sql --db "$1" --format csv \
    "SELECT r.num_contexts, r.seed, e.context_idx, e.episode_return, e.outcome, e.steps FROM evaluations e JOIN runs r ON r.id = e.run_id ORDER BY r.num_contexts, r.seed, e.context_idx"
}
status_of() {  # STATUS_FILE WORKER FIELD -> the scheduler's view of that worker (episodes: as it reports)
  python3 -c "import json,sys; print(*[w[sys.argv[3]] for w in json.load(open(sys.argv[1]))['workers'] if w['id']==sys.argv[2]])" "$@" 2>/dev/null
}
episodes_of() {  # DB WORKER -> episodes that worker wrote
  "$BTRL" sql --db "$1" --format csv "SELECT COUNT(*) FROM episodes WHERE worker = '$2'" 2>/dev/null | tail -1
}

# 1. The one-host reference: `btrl up` (2 slots, 2 workers) in a namespace of its own.
t0=$SECONDS
ip netns exec "$P-one" env OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 \
  "$BTRL" up --domain "$D" --db "$T/one.db" --slots 2 --workers 2 >"$T/up.log" 2>&1 &
UP=$!
PIDS+=("$UP")
if ip netns exec "$P-one" timeout 150 "$BTRL" sweep launch "$T/sweep.pbtxt" --wait --domain "$D" \
     >/dev/null 2>"$T/one.err"; then
  ONE_S=$((SECONDS - t0))
  log "one-host sweep: ${ONE_S} s"
else
  fail "one-host sweep: $(tail -3 "$T/one.err") / $(tail -3 "$T/up.log")"
  for f in scheduler learner worker-0 worker-1; do  # what the processes said, for the diagnosis
    echo "     --- $f.log (last 15 lines)"; tail -15 "$T/one.db.logs/$f.log" 2>/dev/null | sed 's/^/     /'
  done
fi
kill -TERM "$UP" 2>/dev/null
wait "$UP" 2>/dev/null
results "$T/one.db" >"$T/one.csv"

# 2. No discovery server yet: a participant says so, with the address, after its timeout.
[ "$SECURE" = 0 ] && ip netns exec "$P-a" "${ENV[@]}" timeout 20 "$BTRL" worker --id probe "${NET[@]}" --dds-discovery-timeout 2 >"$T/probe.out" 2>"$T/probe.err"
rc=$?
if [ "$SECURE" = 1 ]; then
  :
elif [ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] &&
   grep -q "no DDS discovery server answered within 2 s at $SERVER" "$T/probe.err"; then
  pass "an unreachable discovery server: exit $rc, '$(grep -o "no DDS discovery server[^(]*" "$T/probe.err" | head -1)'"
else
  fail "unreachable discovery server: exit $rc, $(tail -3 "$T/probe.err")"
fi

# 3. The four hosts.
t0=$SECONDS
if [ "$SECURE" = 0 ]; then
  ip netns exec "$P-s" "${ENV[@]}" fastdds discovery -i 0 -l 10.77.0.1 -p 11811 >"$T/ds.log" 2>&1 &
  PIDS+=($!)
  # Start nothing before the server listens: a Fast DDS 2.9 client started before its server was
  # not seen to connect within 8 s (deploy/dds/README.md).
  for _ in $(seq 1 100); do ip netns exec "$P-s" ss -uln | grep -q "10.77.0.1:11811" && break; sleep 0.1; done
fi
# shellcheck disable=SC2046  # sec's words are flags
# Train window 2 across the hosts (window 1, the default, on the one host): a run's next episode is
# leased ahead, so the link cut also takes leases ahead with it, and results must still be equal.
ip netns exec "$P-s" "${ENV[@]}" "$BTRL" scheduler --db "$T/net.db" --train-window 2 "${NET[@]}" $(sec scheduler) >"$T/scheduler.log" 2>&1 &
PIDS+=($!)
ip netns exec "$P-l" "${ENV[@]}" "$BTRL" learner --slots 2 --id hostl/learner "${NET[@]}" $(sec learner) >"$T/learner.log" 2>&1 &
PIDS+=($!)
for h in a b; do
  ip netns exec "$P-$h" "${ENV[@]}" "$BTRL" worker --id "host$h/worker" --action-timeout 5 "${NET[@]}" $(sec worker-$h) >"$T/worker-$h.log" 2>&1 &
  PIDS+=($!)
done
ip netns exec "$P-s" "${ENV[@]}" timeout 170 "$BTRL" sweep launch "$T/sweep.pbtxt" --wait "${NET[@]}" $(sec operator) >/dev/null 2>"$T/net.err" &
LAUNCH=$!
PIDS+=("$LAUNCH")

if [ "$SECURE" = 1 ]; then
  # From host c, which no sweep process announces itself to, while the sweep runs: `btrl sweep
  # stop 999` is a round trip to the scheduler on host s that changes nothing (no sweep 999).
  # With the peers and the operator's certificate it is answered (the scheduler learns of the
  # client from its unicast announcement); without a certificate it is not; without the peers
  # nothing is found (multicast is off, so its announcements reach nobody). That one goes first:
  # once a client on host c has announced itself, the scheduler knows where host c is.
  probe() {  # NAME ENV-ARGS... -- FLAGS...: runs the probe, sets rc and leaves its stderr in $T/NAME.err
    local name=$1; shift
    local envs=(); while [ "$1" != -- ]; do envs+=("$1"); shift; done; shift
    ip netns exec "$P-c" env OPENBLAS_NUM_THREADS=1 BTRL_DDS_DOMAIN=$D "${envs[@]}" timeout 60 \
      "$BTRL" sweep stop 999 --timeout 6 "${NET[@]}" "$@" >/dev/null 2>"$T/$name.err"
    rc=$?
  }
  probe nopeers -- $(sec operator)
  if [ "$rc" -eq 1 ] && grep -q "no scheduler answered" "$T/nopeers.err"; then
    pass "without the peers the operator on host c finds nothing: multicast is off, discovery is the unicast peers"
  else
    fail "without peers: exit $rc, $(tail -2 "$T/nopeers.err")"
  fi
  probe nocert BTRL_DDS_PEERS=$PEERS --
  if [ "$rc" -eq 1 ] && grep -q "no scheduler answered" "$T/nocert.err"; then
    pass "a client without a certificate cannot reach the secure sweep across the links"
  else
    fail "client without a certificate: exit $rc, $(tail -2 "$T/nocert.err")"
  fi
  probe operator BTRL_DDS_PEERS=$PEERS -- $(sec operator)
  if [ "$rc" -eq 2 ] && grep -qi "999" "$T/operator.err"; then
    pass "with the peers and the operator's certificate, host c reaches the scheduler on host s by unicast discovery ('$(head -1 "$T/operator.err" | cut -c1-80)')"
  else
    fail "operator across the links: exit $rc, $(tail -2 "$T/operator.err")"
  fi
fi

if [ "$FAULT" = 1 ]; then
  # Wait for host a to have done some work, then pull its cable.
  for _ in $(seq 1 600); do
    [ "$(episodes_of "$T/net.db" hosta/worker)" -ge 5 ] 2>/dev/null && break
    kill -0 "$LAUNCH" 2>/dev/null || break
    sleep 0.1
  done
  ip -n "$SW" link set pa down
  down_at=$(date +%s.%N)
  log "host a's link down after $(episodes_of "$T/net.db" hosta/worker) of its episodes"
  # Episodes committed per worker every 0.5 s while the link is down (the scheduler commits a
  # run's episodes in batches, with its checkpoints: the counts move in steps).
  # Down for 9 s, or from 4 s on (the scheduler calls a worker silent after 2 s) as soon as 600 of
  # the sweep's 8000 episodes are done, so that enough of it is left for host a to rejoin whatever
  # the load (its episode in flight first waits out its 5 s action timeout).
  : >"$T/timeline"
  for k in $(seq 1 40); do
    sleep 0.5
    echo "$k $(episodes_of "$T/net.db" hosta/worker) $(episodes_of "$T/net.db" hostb/worker)" >>"$T/timeline"
    done_eps=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['sweeps'][0]['episodes_done'])" "$T/net.db.status.json" 2>/dev/null)
    down_s=$(python3 -c "import sys; print(int(float(sys.argv[2]) - float(sys.argv[1])))" "$down_at" "$(date +%s.%N)")
    [ "$down_s" -ge 9 ] && break
    [ "$down_s" -ge 4 ] && [ "${done_eps:-0}" -ge 600 ] && break
  done
  read -r _ a_still b_still < <(tail -1 "$T/timeline")
  read -r _ a_first b_first < <(head -1 "$T/timeline")
  a_reported=$(status_of "$T/net.db.status.json" hosta/worker episodes)
  ip -n "$SW" link set pa up
  log "host a's link up after $(python3 -c "import sys; print(round(float(sys.argv[2]) - float(sys.argv[1]), 1))" "$down_at" "$(date +%s.%N)") s; episodes (a/b) every 0.5 s while down: $(awk '{printf "%s/%s ", $2, $3}' "$T/timeline")"
  # Host a's traffic really went over the link: the scheduler stopped hearing host a's worker (its
  # heartbeats; over shared memory they would have gone on), not host b's, and host b's worker
  # took the work. (A worker caught mid-episode also logs that its action requests got no reply.)
  if grep -q "worker hosta/worker went silent" "$T/scheduler.log" && ! grep -q "worker hostb/worker went silent" "$T/scheduler.log" &&
     [ "$b_still" -gt "$b_first" ]; then
    pass "with its link down host a's worker is cut off (the scheduler reports it silent; $(grep -c "no reply from the learner" "$T/worker-a.log") action request(s) timed out) while host b's goes on ($b_first -> $b_still)"
  else
    fail "link down did not cut host a off: scheduler: $(grep -c "hosta/worker went silent" "$T/scheduler.log") 'hosta went silent', $(grep -c "hostb/worker went silent" "$T/scheduler.log") 'hostb went silent'; host b $b_first -> $b_still"
  fi
  # The link is back: host a's worker should be given work again while the sweep runs. Seen in
  # the episodes it reports finishing (the database only moves at checkpoints).
  a_back=""
  for _ in $(seq 1 200); do
    kill -0 "$LAUNCH" 2>/dev/null || break
    n=$(status_of "$T/net.db.status.json" hosta/worker episodes)
    [ "${n:-0}" -gt "$((a_reported + 2))" ] 2>/dev/null && { a_back=$n; break; }
    sleep 0.1
  done
  back_after=$SECONDS
fi

if [ "$LCUT" = 1 ]; then
  # Once a checkpoint of each run is committed (400 episodes each), pull host l's cable for 8 s:
  # longer than the scheduler's learner timeout (3 s) and the participant lease (5 s).
  for _ in $(seq 1 900); do
    [ "$("$BTRL" sql --db "$T/net.db" --format csv "SELECT COUNT(DISTINCT run_id) FROM checkpoints" 2>/dev/null | tail -1)" -ge 2 ] 2>/dev/null && break
    kill -0 "$LAUNCH" 2>/dev/null || break
    sleep 0.1
  done
  before=$(episodes_of "$T/net.db" hosta/worker)+$(episodes_of "$T/net.db" hostb/worker)
  ip -n "$SW" link set pl down
  sleep 8
  ip -n "$SW" link set pl up
  up_at=$SECONDS
  log "host l's link down 8 s, after $before committed episodes (a+b)"
  if grep -q "learner hostl/learner lost (silent for" "$T/scheduler.log"; then
    pass "with its link down the learner is lost to the scheduler ('$(grep -o "learner hostl/learner lost.*" "$T/scheduler.log" | head -1)')"
  else
    fail "link down did not cut the learner off: $(grep -i "hostl" "$T/scheduler.log" | tail -2)"
  fi
  # Back: the scheduler lists the learner again and places runs on it (the only learner).
  rejoined=""
  for _ in $(seq 1 600); do
    kill -0 "$LAUNCH" 2>/dev/null || break
    if python3 -c "import json,sys; s=json.load(open(sys.argv[1])); sys.exit(0 if any(l['id']=='hostl/learner' for l in s.get('learners', [])) and s['sweeps'][0].get('running', 0) > 0 else 1)" "$T/net.db.status.json" 2>/dev/null; then
      rejoined=$((SECONDS - up_at))
      break
    fi
    sleep 0.1
  done
  relinks=$(grep -c "re-creating the DDS participant" "$T/learner.log")
  if [ -n "$rejoined" ]; then
    pass "the learner is heard again and holds runs ${rejoined} s after its link returned ($relinks re-creation(s) of its participant)"
  else
    fail "the learner did not take runs again before the sweep ended: learner: $(tail -2 "$T/learner.log" | cut -c1-200)"
  fi
fi

if wait "$LAUNCH"; then
  NET_S=$((SECONDS - t0))
  log "netns sweep (4 hosts$([ "$FAULT" = 1 ] && echo ", one link down 9 s")$([ "$LCUT" = 1 ] && echo ", the learner's link down 8 s")$([ "$SECURE" = 1 ] && echo ", DDS-Security, unicast peers, no multicast")): ${NET_S} s"
  results "$T/net.db" >"$T/net.csv"
  if [ -s "$T/one.csv" ] && cmp -s "$T/one.csv" "$T/net.csv" && [ "$(wc -l <"$T/net.csv")" -gt 10 ]; then
    pass "the sweep across hosts equals the one-host sweep (curve and validation, $(wc -l <"$T/net.csv") rows)"
  else
    fail "the sweep across hosts differs from the one-host sweep: $(diff "$T/one.csv" "$T/net.csv" | head -6)"
  fi
  counts=$("$BTRL" sql --db "$T/net.db" --format csv "SELECT COUNT(*), COUNT(DISTINCT run_id || '/' || episode) FROM episodes" | tail -1)
  [ "$counts" = "8000,8000" ] && pass "every episode committed once ($counts)" || fail "episodes (rows, distinct): $counts, expected 8000,8000"
else
  fail "the sweep across hosts did not finish: $(tail -3 "$T/net.err") / scheduler: $(tail -3 "$T/scheduler.log")"
fi
if [ "$FAULT" = 1 ]; then
  a_end=$(episodes_of "$T/net.db" hosta/worker)
  alive=$(status_of "$T/net.db.status.json" hosta/worker alive)
  a_reported_end=$(status_of "$T/net.db.status.json" hosta/worker episodes)
  if [ -n "$a_back" ] && [ "$alive" = True ]; then
    pass "host a's worker is given work again after its link returns (it reports $a_reported -> $a_back episodes while the sweep runs, $a_reported_end at the end; $a_still -> $a_end in the db; alive)"
  else
    fail "host a's worker got no work after its link returned: $a_still -> $a_end episodes by the end of the sweep; the scheduler's status says hosta/worker alive=$alive, reported episodes $a_reported -> $a_reported_end (worker: $(tail -1 "$T/worker-a.log" | cut -c1-200); scheduler: $(grep -i "hosta" "$T/scheduler.log" | tail -2))"
  fi
fi
echo "wall.one_host_s ${ONE_S:-?}  wall.netns_s ${NET_S:-?}  load $(cut -d' ' -f1-3 /proc/loadavg)"

if [ "$fails" -gt 0 ]; then
  [ -n "${KEEP_LOGS:-}" ] && cp -r "$T" "$KEEP_LOGS" && echo "logs kept in $KEEP_LOGS"
  echo "$fails check(s) failed"
  exit 1
fi
echo "all multi-host checks passed"
