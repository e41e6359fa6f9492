#!/usr/bin/env bash
# End-to-end calibrate on a full-size twin-generated run (339 snapshots × 32768 samples, like
# XJTU-SY Bearing2_5), twin map included; wall time and peak memory for 113 and 339 snapshots,
# and the 339-snapshot run again with the twin map on one thread (--jobs 1).
#   bench/calibrate/run.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD="${1:-build}"
cmake --build "$BUILD" -j2 --target bench_calibrate_make_run calibrate >/dev/null
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
run() {  # run N JOBS
  local n=$1 jobs=$2
  /usr/bin/time -f "%e %U %M" -o "$TMP/t$n" "$BUILD/bin/calibrate" --folder "$TMP/run$n" --format xjtu \
      --bearing uer204 --rpm 2250 --load 11000 --fault outer --quiet --jobs "$jobs" \
      --out "$TMP/c$n-$jobs.json" >/dev/null
  read -r wall user rss < "$TMP/t$n"
  printf "snapshots %4d  --jobs %d  wall %6.2f s  user %6.2f s  peak RSS %7.1f MiB\n" "$n" "$jobs" \
      "$wall" "$user" "$(echo "$rss/1024" | bc -l)"
}
for n in 113 339; do
  "$BUILD/bin/bench_calibrate_make_run" "$TMP/run$n" "$n" 32768 2>/dev/null
  run "$n" 2
done
# The twin map on one thread against two (the calibration JSON must not change).
run 339 1
python3 - "$TMP/c339-1.json" "$TMP/c339-2.json" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
for d in (a, b):
    d.pop("provenance", None)
print("JSON, provenance aside:", "identical" if a == b else "DIFFERENT")
PY
