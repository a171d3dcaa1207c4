#!/usr/bin/env bash
# Builds btrl and runs every test (all ctest labels: unit, heavy, fuzz), installing the Debian
# packages it needs first. Usage: deploy/test.sh [extra ctest args], e.g. -L unit for the fast set.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
BUILD_DIR="${BTRL_BUILD_DIR:-build}"
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
# Tests are registered one binary per test; -j2 runs two at a time on the 2-core machine.
status=0
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)" "$@" || status=$?
# The fault tests SIGKILL service processes, and Fast DDS leaves their shared-memory segments in
# /dev/shm (a day of test runs left 1 GB here). Remove the ones no live process holds.
fastdds shm clean >/dev/null 2>&1 || true
exit "$status"
