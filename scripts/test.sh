#!/usr/bin/env bash
# Sets up, builds and runs every test: the README's second command, and what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build}"
JOBS="${JOBS:-2}"
bash scripts/setup.sh
# The tree stays formatted as .clang-format says (docs/style.md); seconds, so it runs first.
bash scripts/check-format.sh
# Tests and benches on explicitly: scripts/run.sh configures the same folder without them.
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DBT_BUILD_TESTS=ON -DBT_BUILD_BENCH=ON
cmake --build "$BUILD_DIR" -j "$JOBS"
ctest --test-dir "$BUILD_DIR" --output-on-failure --no-tests=error -j "$JOBS" --timeout 600
# Busy-machine check (docs/performance.md): the update tests, the heaviest of the suite, run
# again while two CPU-bound processes hold both cores, so their timeouts are known to hold on a
# loaded machine. BUSY_CHECK=0 skips it for a quick local run; CI never sets it.
if [ "${BUSY_CHECK:-1}" != 0 ]; then
  burners=()
  for _ in 1 2; do ( while :; do :; done ) & burners+=("$!"); done
  trap 'kill "${burners[@]}" 2>/dev/null || true' EXIT
  busy_start=$(date +%s)
  ctest --test-dir "$BUILD_DIR" --output-on-failure --no-tests=error -j "$JOBS" -L '^update$'
  kill "${burners[@]}" 2>/dev/null || true
  trap - EXIT
  echo "test.sh: busy-machine check passed in $(( $(date +%s) - busy_start )) s"
fi
# The same suite under ASan + UBSan (one clang build, which also holds the fuzz targets), then
# every fuzz target for 100,000 seeded executions (at most 30 s) as a smoke test
# (docs/reliability.md). SKIP_HARDENING=1 skips both for a quick local run; CI never sets it.
if [ "${SKIP_HARDENING:-0}" != 1 ]; then
  BUILD_DIR=build-asan JOBS="$JOBS" bash scripts/test-sanitize.sh
  # A fixed seed and run count make the smoke run repeatable (the same inputs on every machine),
  # so CI is not red by luck; the open-ended campaigns are `bash scripts/fuzz.sh 600`.
  BUILD_DIR=build-asan JOBS="$JOBS" FUZZ_ARGS="-seed=1 -runs=100000" bash scripts/fuzz.sh 30
fi
