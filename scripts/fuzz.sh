#!/usr/bin/env bash
# Builds (if needed) and runs every libFuzzer target for SECONDS each, one after the other,
# and prints the executions per target (docs/reliability.md).
#
#   bash scripts/fuzz.sh SECONDS [TARGET ...]
#
#   bash scripts/fuzz.sh 30      # CI smoke run: 30 s per target (7 targets: ~4 min + build)
#   bash scripts/fuzz.sh 600     # the issue-7 acceptance run: 10 min per target
#   FUZZ_ARGS=-runs=1000000 bash scripts/fuzz.sh 600   # ... or 1,000,000 executions if sooner
#
# Environment: BUILD_DIR (default build-fuzz; configured with clang, -DBT_FUZZ=ON
# -DBT_SANITIZE=ON), JOBS (build jobs, default 2), CORPUS_DIR (default $BUILD_DIR/fuzz/corpus;
# grows across runs, seeded from $BUILD_DIR/fuzz/seeds which the build generates), FUZZ_ARGS
# (extra libFuzzer flags). Crash inputs go to $BUILD_DIR/fuzz/artifacts, logs to
# $BUILD_DIR/fuzz/logs. Exits 1 if any target reports a crash, a sanitizer error, a leak, a
# timeout or an out-of-memory; 2 on a usage error.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() { sed -n '2,/^set/{/^#/p}' "$0" | sed 's/^# \{0,1\}//'; }
if [ $# -lt 1 ] || ! [[ "$1" =~ ^[0-9]+$ ]] || [ "$1" -lt 1 ]; then usage >&2; exit 2; fi
SECONDS_PER_TARGET="$1"; shift

BUILD_DIR="${BUILD_DIR:-build-fuzz}"
JOBS="${JOBS:-2}"
CORPUS_DIR="${CORPUS_DIR:-$BUILD_DIR/fuzz/corpus}"
ARTIFACTS="$BUILD_DIR/fuzz/artifacts"
LOGS="$BUILD_DIR/fuzz/logs"

if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  CC="${CC:-clang}" CXX="${CXX:-clang++}" cmake -S . -B "$BUILD_DIR" -DBT_FUZZ=ON -DBT_SANITIZE=ON \
    -DBT_BUILD_TESTS=OFF -DBT_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
if [ $# -gt 0 ]; then
  TARGETS=("$@")
  cmake --build "$BUILD_DIR" -j "$JOBS" --target "${TARGETS[@]}"
else
  cmake --build "$BUILD_DIR" -j "$JOBS" --target fuzz_all
  mapfile -t TARGETS < "$BUILD_DIR/fuzz/targets.txt"
fi
mkdir -p "$ARTIFACTS" "$LOGS"

# UBSan findings abort (the targets are also built with -fno-sanitize-recover); leaks count.
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1"

printf '%-24s %8s %12s %10s %8s  %s\n' target seconds executions exec/s rss_mb result
failed=0
for t in "${TARGETS[@]}"; do
  corpus="$CORPUS_DIR/$t"
  mkdir -p "$corpus"
  log="$LOGS/$t.log"
  rc=0
  t0=$(date +%s)
  # New inputs go into the first folder (the growing corpus); seeds are read only.
  # -timeout: one input taking 25 s is a finding (a hang); -rss_limit_mb also caps one malloc.
  "$BUILD_DIR/bin/$t" -max_total_time="$SECONDS_PER_TARGET" -print_final_stats=1 -timeout=25 \
      -rss_limit_mb=2048 -artifact_prefix="$ARTIFACTS/$t-" ${FUZZ_ARGS:-} \
      "$corpus" "$BUILD_DIR/fuzz/seeds/$t" >"$log" 2>&1 || rc=$?
  elapsed=$(( $(date +%s) - t0 ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  if [ "$rc" -eq 0 ]; then
    result="ok"
  else
    failed=1
    result="FINDING (exit $rc): $(grep -m1 -E 'ERROR: |fuzz finding|runtime error|deadly signal' "$log" || echo "see $log")"
  fi
  printf '%-24s %8s %12s %10s %8s  %s\n' "$t" "$elapsed" "${execs:-?}" "${rate:-?}" "${rss:-?}" "$result"
done
if [ "$failed" -ne 0 ]; then
  echo "fuzz: findings above; crash inputs in $ARTIFACTS, logs in $LOGS" >&2
  exit 1
fi
