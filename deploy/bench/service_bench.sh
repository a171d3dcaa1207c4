#!/usr/bin/env bash
# The sweep service's performance figures, measured side by side in one run on this machine:
#   1. the learner's gradient steps/s inside the service on one slot (one run at lag 0 with train
#      window 1 and 2, one run at lag 1, two runs at lag 0) against `btrl bench`'s
#      explicit-gradient figure for the same networks, with the slot's busy fraction;
#   2. sweep scaling: a 10-run sweep on `btrl up --slots 2` against the sum of the same runs'
#      in-process times (`btrl train`, one after another); the goal is service <= 1.1 x sum / 2.
# Not a test (minutes, and it needs a quiet machine): run it by hand, paste the figures.
# Usage: deploy/bench/service_bench.sh [BUILD_DIR] [EPISODES]   (default build, 200 episodes)
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD="${1:-build}"
EPISODES="${2:-200}"
B="$BUILD/services/cli/btrl"
T=$(mktemp -d)
UP=""
cleanup() { pkill -TERM -f "btrl up --domain $DOMAIN " 2>/dev/null; [ -n "$UP" ] && wait "$UP" 2>/dev/null; rm -rf "$T"; return 0; }
trap cleanup EXIT
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
DOMAIN=$((40 + $$ % 10))  # 40..49: no test uses them
now() { date +%s.%N; }
echo "machine.load_average  $(cut -d' ' -f1-3 /proc/loadavg) (start)"

# 1. Learner gradient steps/s.
bench=$("$B" bench --sections sac | sed -n 's/^sac.explicit_gradients *\([0-9.]*\).*/\1/p')
echo "bench.sac_explicit_steps_per_s  $bench"
# The same figure while the other core computes too (two benches at once): in the service the
# workers simulate on the other core while the learner trains, so this is the learner's ceiling.
"$B" bench --sections sac >"$T/pair" 2>/dev/null &
pair=$("$B" bench --sections sac | sed -n 's/^sac.explicit_gradients *\([0-9.]*\).*/\1/p')
wait
pair2=$(sed -n 's/^sac.explicit_gradients *\([0-9.]*\).*/\1/p' "$T/pair")
echo "bench.sac_explicit_steps_per_s_two_at_once  $pair and $pair2  ($(awk -v a="$pair" -v b="$pair2" -v c="$bench" 'BEGIN {printf "%.0f%%", 50 * (a + b) / c}') of one alone)"
# lag, train window, runs on the one slot (2: the slot trains one run while the other's worker simulates).
for setup in "0 1 1" "0 2 1" "1 2 1" "0 2 2"; do
  read -r lag window rps <<<"$setup"
  cat >"$T/one.pbtxt" <<CFG
name: "bench-learner-lag$lag"
task: "obstacle2d"
methods: ["bt-sac"]
num_contexts: [20]
num_seeds: $rps
episodes: $((EPISODES * 3))
max_policy_lag: $lag
evaluation { eval_every: 0 }
CFG
  "$B" up --domain "$DOMAIN" --db "$T/learner$lag$window$rps.db" --slots 1 --train-window "$window" \
      --runs-per-slot "$rps" --workers $((window * rps)) \
      >"$T/up.log" 2>&1 &
  UP=$!
  "$B" sweep launch "$T/one.pbtxt" --domain "$DOMAIN" >/dev/null
  samples=()
  busies=()
  while :; do
    sleep 1
    line=$(python3 - "$T/learner$lag$window$rps.db.status.json" <<'PY' 2>/dev/null || true
import json, sys
s = json.load(open(sys.argv[1]))
sw = s["sweeps"][0] if s["sweeps"] else None
steps = max((l["gradient_steps_per_s"] for l in s["learners"]), default=0)
busy = max((l.get("busy", 0) for l in s["learners"]), default=0)
print(f'{steps:.1f} {1 if sw and sw["done"] + sw["failed"] == sw["runs"] else 0} {sw["episodes_done"] if sw else 0} {busy:.3f}')
PY
)
    [ -z "$line" ] && continue
    read -r steps over done_eps busy <<<"$line"
    [ "$over" = 1 ] && break
    # Past the warm-up (100 random transitions) and before the final evaluation.
    if [ "$done_eps" -gt $((40 * rps)) ] && [ "$done_eps" -lt $(((EPISODES * 3 - 5) * rps)) ]; then samples+=("$steps"); busies+=("$busy"); fi
  done
  kill -TERM "$UP"; wait "$UP" 2>/dev/null || true; UP=""
  median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR ? a[int((NR+1)/2)] : 0)}'; }
  med=$(median "${samples[@]}")
  busy_med=$(median "${busies[@]}")
  echo "service.learner_steps_per_s lag $lag train_window $window runs_on_slot $rps workers $((window * rps))  median $med over ${#samples[@]} samples  ($(awk -v a="$med" -v b="$bench" 'BEGIN {printf "%.0f%%", 100 * a / b}') of btrl bench), learner busy $busy_med"
done

# 2. Sweep scaling: 10 runs, in process one after another, then on 2 slots.
. deploy/bench/scaling_sweep.sh
scaling_sweep_config bench-scaling "$EPISODES" >"$T/ten.pbtxt"
# Wall and CPU (user + system) seconds: under load the wall ratio favours one process, so the CPU
# the service spends beyond the in-process runs is reported too (its overhead, load-independent).
TIMEFORMAT='%R %U %S'
sum=0
cpu_sum=0
for n in 1 5 10 20 30; do
  for s in 0 1; do
    { time "$B" train --contexts "$n" --seed "$s" --episodes "$EPISODES" --progress-every 0 >/dev/null 2>&1; } 2>"$T/t"
    read -r t u sy <"$T/t"
    echo "inprocess.run n=$n seed=$s  wall ${t} s  cpu $(awk -v a="$u" -v b="$sy" 'BEGIN {print a + b}') s"
    sum=$(awk -v a="$sum" -v b="$t" 'BEGIN {print a + b}')
    cpu_sum=$(awk -v a="$cpu_sum" -v b="$u" -v c="$sy" 'BEGIN {print a + b + c}')
  done
done
echo "inprocess.sum  wall $sum s (half: $(awk -v a="$sum" 'BEGIN {print a / 2}') s)  cpu $cpu_sum s"
# What the two cores give two independent processes: the same 10 runs, two `btrl train` at a time.
# If the cores were independent this would take half the sum; the service cannot beat it.
t0=$(now)
for n in 1 5 10 20 30; do for s in 0 1; do echo "$n $s"; done; done |
  xargs -P 2 -L 1 sh -c '"$0" train --contexts "$2" --seed "$3" --episodes "$1" --progress-every 0 >/dev/null 2>&1' "$B" "$EPISODES"
par=$(awk -v a="$(now)" -v b="$t0" 'BEGIN {print a - b}')
echo "inprocess.two_at_a_time  wall $par s  ($(awk -v a="$par" -v b="$sum" 'BEGIN {printf "%.3f", a / (b / 2)}') x half the sum: what two concurrent processes get from these cores)"
for setup in "1 1 3" "1 2 5" "2 2 9"; do
  read -r rps window workers <<<"$setup"
  # `time` around `btrl up` counts every child it reaps: scheduler, learner, workers.
  ( time "$B" up --domain "$DOMAIN" --db "$T/ten$rps$window.db" --slots 2 --runs-per-slot "$rps" \
      --train-window "$window" --workers "$workers" \
      >"$T/up.log" 2>&1 ) 2>"$T/upcpu" &
  UP=$!
  sleep 1
  t0=$(now)
  "$B" sweep launch "$T/ten.pbtxt" --wait --domain "$DOMAIN" >/dev/null 2>&1
  t=$(awk -v a="$(now)" -v b="$t0" 'BEGIN {print a - b}')
  pkill -TERM -f "btrl up --domain $DOMAIN " || true
  wait "$UP" 2>/dev/null || true; UP=""
  read -r _ u sy <"$T/upcpu"
  cpu=$(awk -v a="$u" -v b="$sy" 'BEGIN {print a + b}')
  echo "service.sweep slots=2 runs_per_slot=$rps train_window=$window workers=$workers  wall $t s  ($(awk -v a="$t" -v b="$sum" 'BEGIN {printf "%.3f", a / (b / 2)}') x half the in-process sum; goal <= 1.1; $(awk -v a="$t" -v b="$par" 'BEGIN {printf "%.3f", a / b}') x two at a time)  cpu $cpu s ($(awk -v a="$cpu" -v b="$cpu_sum" 'BEGIN {printf "%+.1f%%", 100 * (a / b - 1)}') vs in process)"
done
echo "machine.load_average  $(cut -d' ' -f1-3 /proc/loadavg) (end)"
