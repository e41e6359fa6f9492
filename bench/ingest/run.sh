#!/bin/bash
# CSV parsing speed of bearingtwin's ingest readers against pandas.read_csv on the same files.
# Usage: bench/ingest/run.sh [build-dir]   (default build-ingest; builds bench_ingest_csv, -j2)
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$src/build-ingest}
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" -j2 --target bench_ingest_csv > /dev/null
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
real=""
for root in "$src/../shared/datasets" "${BEARINGTWIN_DATA:-/nonexistent}"; do
  if [ -d "$root/femto/Learning_set/Bearing1_2" ]; then real="$root/femto/Learning_set/Bearing1_2"; break; fi
done
BT_BENCH_DIR="$dir" "$build/bin/bench_ingest_csv" --benchmark_format=json --benchmark_out="$dir/bt.json" \
  --benchmark_min_time=1 > /dev/null
/usr/bin/python3 "$src/bench/ingest/pandas_csv.py" "$dir" $real > "$dir/pandas.txt"
/usr/bin/python3 - "$dir/bt.json" "$dir/pandas.txt" <<'PY'
import json, sys
bt = {}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if "error_occurred" in b and b["error_occurred"]:
        continue
    name = {"BM_XjtuCsv": "xjtu", "BM_FemtoCsv": "femto", "BM_RealFemtoBearing1_2": "real_femto"}[b["name"]]
    bt[name] = b["bytes_per_second"] / 1e6
pd = {}
for line in open(sys.argv[2]):
    name, files, mb, sec, rate = line.split()
    pd[name] = (int(files), float(mb), float(rate))
print(f"{'set':<12}{'files':>7}{'MB':>9}{'bearingtwin MB/s':>18}{'pandas MB/s':>13}{'speed-up':>10}")
for name in ("xjtu", "femto", "real_femto"):
    if name in bt and name in pd:
        files, mb, rate = pd[name]
        print(f"{name:<12}{files:>7}{mb:>9.1f}{bt[name]:>18.1f}{rate:>13.1f}{bt[name] / rate:>9.1f}x")
PY
