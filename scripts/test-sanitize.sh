#!/usr/bin/env bash
# Builds the whole project with AddressSanitizer + UndefinedBehaviorSanitizer (-DBT_SANITIZE=ON)
# in its own build folder and runs the ctest suite under them (docs/reliability.md).
#
#   bash scripts/test-sanitize.sh [extra ctest arguments]
#
# The build uses clang and also builds the libFuzzer targets (-DBT_FUZZ=ON), so that
# `BUILD_DIR=build-asan bash scripts/fuzz.sh 30` reuses it: CI builds once for both stages.
# CC/CXX override the compiler (e.g. CC=gcc CXX=g++ BT_FUZZ=OFF for a GCC sanitizer build).
#
# Environment: BUILD_DIR (default build-asan), JOBS (default 2), BUILD_TYPE (default
# RelWithDebInfo: -O2 -g, fast enough for the twin's integrations and with usable stack traces),
# CTEST_EXCLUDE_LABELS (a ctest -LE regex; default "slow_sanitize": tests labelled
# slow_sanitize are too slow under ASan and are run in the Release build only, see
# docs/reliability.md). Any sanitizer report fails the test that triggered it.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build-asan}"
JOBS="${JOBS:-2}"
BUILD_TYPE="${BUILD_TYPE:-RelWithDebInfo}"
CTEST_EXCLUDE_LABELS="${CTEST_EXCLUDE_LABELS-slow_sanitize}"

start=$(date +%s)
BT_FUZZ="${BT_FUZZ:-ON}"
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  CC="${CC:-clang}" CXX="${CXX:-clang++}" cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" \
    -DBT_SANITIZE=ON -DBT_FUZZ="$BT_FUZZ" -DBT_BUILD_BENCH=OFF
else
  cmake -S . -B "$BUILD_DIR"
fi
cmake --build "$BUILD_DIR" -j "$JOBS"
built=$(date +%s)

# halt_on_error: a UBSan report ends the process with an error instead of scrolling past.
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
args=(--test-dir "$BUILD_DIR" --output-on-failure --no-tests=error -j "$JOBS" --timeout 1800)
if [ -n "$CTEST_EXCLUDE_LABELS" ]; then args+=(-LE "$CTEST_EXCLUDE_LABELS"); fi
rc=0
ctest "${args[@]}" "$@" || rc=$?
end=$(date +%s)
echo "test-sanitize: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s (exit $rc)"
exit "$rc"
