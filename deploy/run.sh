#!/usr/bin/env bash
# The main job on the embedded single-host service: builds btrl, starts `btrl up` (scheduler,
# learner with one slot per core, workers; DDS on shared memory + loopback), launches the quick
# sweep (deploy/configs/quick.pbtxt: BT-SAC, 1-30 contexts, 2 seeds), shows its progress and prints
# the Table 1-shaped aggregate, then stops the service. Results stay in $BTRL_DB (default
# results/quick.db); run it again to add another sweep to the same database.
# Usage: deploy/run.sh [CONFIG]   (default deploy/configs/quick.pbtxt)
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
BUILD_DIR="${BTRL_BUILD_DIR:-build}"
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)" --target btrl btrl-ml
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
BTRL="$BUILD_DIR/services/cli/btrl"
CONFIG="${1:-deploy/configs/quick.pbtxt}"
DB="${BTRL_DB:-results/quick.db}"
# A private DDS domain per run, so two checkouts on one machine never meet.
export BTRL_DDS_DOMAIN="${BTRL_DDS_DOMAIN:-$(( 100 + $$ % 100 ))}"
mkdir -p "$(dirname "$DB")"
"$BTRL" up --db "$DB" &
UP=$!
trap 'kill -TERM $UP 2>/dev/null; wait $UP 2>/dev/null' EXIT
set +e
"$BTRL" sweep launch "$CONFIG" --wait | tee /tmp/btrl-run-$$.out
rc=${PIPESTATUS[0]}
set -e
SWEEP=$(sed -n 's/^sweep \([0-9]*\) launched$/\1/p' /tmp/btrl-run-$$.out | head -1)
rm -f /tmp/btrl-run-$$.out
if [ -n "$SWEEP" ]; then
  echo
  echo "Table 1 (validation reward and collisions, mean +- std over seeds), sweep $SWEEP:"
  "$BTRL" query aggregates --db "$DB" --sweep "$SWEEP" --format markdown
fi
exit "$rc"
