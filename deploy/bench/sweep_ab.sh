#!/usr/bin/env bash
# Two builds of btrl side by side on the bench's 10-run sweep (obstacle2d BT-SAC, n in
# {1, 5, 10, 20, 30} x 2 seeds, EPISODES each, `btrl up --slots 2 --workers 3`), alternating A and B
# REPEATS times so that a drift of the machine hits both. Prints each sweep's wall and CPU
# seconds (of `btrl up` and its children) and the context switches of its processes. Not a test:
# minutes, on a quiet machine.
# Usage: deploy/bench/sweep_ab.sh BTRL_A BTRL_B [REPEATS] [EPISODES]   (default 2, 600)
#   e.g. deploy/bench/sweep_ab.sh /tmp/old/build/services/cli/btrl build/services/cli/btrl
set -euo pipefail
A="$1"
B="$2"
REPEATS="${3:-2}"
EPISODES="${4:-600}"
T=$(mktemp -d)
DOMAIN=$((40 + $$ % 10))  # 40..49, as service_bench.sh: no test uses them
cleanup() { pkill -TERM -f "btrl up --domain $DOMAIN " 2>/dev/null || true; rm -rf "$T"; }
trap cleanup EXIT
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
. "$(dirname "$0")/scaling_sweep.sh"
scaling_sweep_config bench-ab "$EPISODES" >"$T/ten.pbtxt"
echo "machine.load_average  $(cut -d' ' -f1-3 /proc/loadavg) (start)"
# Context switches of every thread of the service's processes, summed (read until they exit).
switches() {
  local total=0 n
  for p in $(pgrep -f "btrl(-ml)? (scheduler|learner|worker) .*--domain $DOMAIN " || true); do
    n=$(cat /proc/"$p"/task/*/status 2>/dev/null | awk '/ctxt_switches/ {s += $2} END {print s + 0}')
    total=$((total + n))
  done
  echo "$total"
}
TIMEFORMAT='%R %U %S'
for i in $(seq "$REPEATS"); do
  for side in A B; do
    bin=$A
    [ "$side" = B ] && bin=$B
    ( time "$bin" up --domain "$DOMAIN" --db "$T/$side$i.db" --slots 2 --workers 3 >"$T/up.log" 2>&1 ) 2>"$T/cpu" &
    up=$!
    sleep 1
    t0=$(date +%s.%N)
    "$bin" sweep launch "$T/ten.pbtxt" --wait --domain "$DOMAIN" >/dev/null 2>&1 &
    launch=$!
    csw=0
    while kill -0 "$launch" 2>/dev/null; do
      now=$(switches)
      [ "$now" -gt "$csw" ] && csw=$now
      sleep 2
    done
    wait "$launch"
    t=$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN {printf "%.1f", a - b}')
    pkill -TERM -f "btrl up --domain $DOMAIN " || true
    wait "$up" 2>/dev/null || true
    read -r _ u s <"$T/cpu"
    echo "sweep $side repeat $i  wall $t s  cpu $(awk -v a="$u" -v b="$s" 'BEGIN {print a + b}') s (system $s)  context switches >= $csw"
  done
done
echo "machine.load_average  $(cut -d' ' -f1-3 /proc/loadavg) (end)"
