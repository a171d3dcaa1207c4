#!/usr/bin/env bash
# Figures across a network link, on one machine: two network namespaces joined by a veth pair
# (10.78.0.1 <-> 10.78.0.2), a Fast DDS discovery server on the first, profile btrl_udp (UDPv4
# only: the namespaces share /dev/shm). Not run in CI; needs root.
#   1. `btrl bench-dds` with its writer on one side and its reader on the other: transitions/s,
#      action round trip and policy-weight latency p50/p99 (one clock: the namespaces share it);
#   2. the same with DDS-Security on (writer: a worker identity, reader: a learner identity; the
#      weight phase is skipped, as no role may read weights), with multicast discovery;
#   3. the sweep of tests/multihost/netns_sweep.sh without its fault, four hosts against one.
# Usage: deploy/bench/netns_bench.sh path/to/btrl [SECONDS_PER_PHASE]
set -uo pipefail
BTRL="$(realpath "$1")"
SECS="${2:-3}"
HERE="$(cd "$(dirname "$0")" && pwd)"
T=$(mktemp -d)
P="btrlb$$"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
  for ns in "$P-x" "$P-y"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null; done
    ip netns del "$ns" 2>/dev/null
  done
  rm -rf "$T"
}
trap cleanup EXIT
ip netns add "$P-x" && ip netns add "$P-y" || exit 1
ip -n "$P-x" link add eth0 type veth peer name eth0 netns "$P-y" || exit 1
ip -n "$P-x" addr add 10.78.0.1/24 dev eth0 && ip -n "$P-y" addr add 10.78.0.2/24 dev eth0
for ns in "$P-x" "$P-y"; do ip -n "$ns" link set eth0 up && ip -n "$ns" link set lo up; done
D=$((60 + $$ % 5))
ENV=(env OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 BTRL_DDS_DOMAIN=$D BTRL_DDS_DISCOVERY_SERVER=10.78.0.1:11811)
ip netns exec "$P-x" fastdds discovery -i 0 -l 10.78.0.1 -p 11811 >"$T/ds.log" 2>&1 &
PIDS+=($!)
# Start nothing before the server listens: a Fast DDS 2.9 client started before its server was
# not seen to connect within 8 s (deploy/dds/README.md).
for _ in $(seq 1 100); do ip netns exec "$P-x" ss -uln | grep -q "10.78.0.1:11811" && break; sleep 0.1; done
echo "# veth link, btrl_udp, discovery server 10.78.0.1:11811; load $(cut -d' ' -f1-3 /proc/loadavg)"

bench() {  # LABEL [extra writer flags] -- [extra reader flags]
  local label="$1" wflags=() rflags=()
  shift
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do wflags+=("$1"); shift; done
  [ "${1:-}" = "--" ] && shift
  rflags=("$@")
  echo "## $label"
  ip netns exec "$P-x" "${ENV[@]}" nice -n 19 "$BTRL" bench-dds --seconds "$SECS" --dds-profile btrl_udp "${wflags[@]}" \
    --reader-command "ip netns exec $P-y ${ENV[*]} nice -n 19 $BTRL bench-dds --role reader --dds-profile btrl_udp ${rflags[*]}"
}
bench "plain"
"$BTRL" pki init "$T/pki" >/dev/null && "$BTRL" pki issue "$T/pki" bench-w --role worker >/dev/null &&
  "$BTRL" pki issue "$T/pki" bench-r --role learner >/dev/null || exit 1
# Multicast discovery here: the plain `fastdds discovery` server has no identity, and secure
# participants never matched through it (deploy/dds/README.md).
ENV=(env OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 BTRL_DDS_DOMAIN=$D BTRL_DDS_DISCOVERY_SERVER=)
bench "DDS-Security (PKI-DH, AES-GCM, access control), multicast discovery" --dds-security "$T/pki" --dds-identity bench-w -- \
  --dds-security "$T/pki" --dds-identity bench-r

echo "## sweep: four hosts (netns, UDP, discovery server) against one host (btrl up)"
nice -n 19 bash "$HERE/../../tests/multihost/netns_sweep.sh" "$BTRL" --no-fault | grep -E "wall|FAIL|ok "
echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)"
