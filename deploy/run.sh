#!/usr/bin/env bash
# Builds btrl and runs the main job on the single-host default: BT-SAC on obstacle2d with 20
# training contexts, seed 0 (SPEC.md §2.1, §3), printing the learning curve and the validation
# evaluation. Extra arguments are passed to `btrl train` (e.g. --episodes 500 --seed 1).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
BUILD_DIR="${BTRL_BUILD_DIR:-build}"
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)" --target btrl
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
exec "$BUILD_DIR/services/cli/btrl" train --task obstacle2d --method bt-sac --contexts 20 --seed 0 "$@"
