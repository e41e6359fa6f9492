#!/usr/bin/env bash
# End-to-end calibrate on a full-size twin-generated run (339 snapshots × 32768 samples, like
# XJTU-SY Bearing2_5), twin map included; wall time and peak memory for 113 and 339 snapshots.
#   bench/calibrate/run.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD="${1:-build}"
cmake --build "$BUILD" -j2 --target bench_calibrate_make_run calibrate >/dev/null
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
for n in 113 339; do
  "$BUILD/bin/bench_calibrate_make_run" "$TMP/run$n" "$n" 32768 2>/dev/null
  /usr/bin/time -f "%e %M" -o "$TMP/t$n" "$BUILD/bin/calibrate" --folder "$TMP/run$n" --format xjtu \
      --bearing uer204 --rpm 2250 --load 11000 --fault outer --quiet --out "$TMP/c$n.json" >/dev/null
  read -r wall rss < "$TMP/t$n"
  printf "snapshots %4d  wall %6.2f s  peak RSS %7.1f MiB\n" "$n" "$wall" "$(echo "$rss/1024" | bc -l)"
done
