#!/usr/bin/env bash
# update on CWRU 130, 131 held out (docs/performance.md "Update"): wall and CPU time on one
# thread and on two (--jobs), and a check that both write the same JSON (provenance aside).
# Needs the CWRU records in the data root; says what is missing otherwise.
#   bench/update/run.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD="${1:-build}"
cmake --build "$BUILD" -j2 --target update >/dev/null
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
for jobs in 1 2; do
  /usr/bin/time -f "%e %U" -o "$TMP/t$jobs" "$BUILD/bin/update" --dataset cwru 130 \
      --holdout-dataset cwru 131 --quiet --jobs "$jobs" --json "$TMP/u$jobs.json" >/dev/null
  read -r wall user < "$TMP/t$jobs"
  printf "update cwru 130 / 131  --jobs %d  wall %6.2f s  user %6.2f s\n" "$jobs" "$wall" "$user"
done
python3 - "$TMP/u1.json" "$TMP/u2.json" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
for d in (a, b):
    d.pop("provenance", None)
print("JSON, provenance aside:", "identical" if a == b else "DIFFERENT")
PY
