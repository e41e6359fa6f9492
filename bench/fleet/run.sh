#!/usr/bin/env bash
# Fleet throughput (docs/performance.md "Fleet"): runs per minute of `calibrate --manifest` on a
# 16-run manifest at --jobs 1 and 2 and under mpirun -np 1, 2 and 3, peak memory of every process
# (rank) for 4 and 16 runs, and whether every layout wrote the same bytes.
#   bench/fleet/run.sh [BUILD_DIR] [SNAPSHOTS=60] [SNAPSHOT_LENGTH=8192]
# FULL=1 also times one full-size run (339 x 32768 samples, like XJTU-SY Bearing2_5) for the
# cost model. Needs a build with -DBT_BUILD_BENCH=ON (for bench_calibrate_make_run) and mpirun.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD="${1:-build}"
N="${2:-60}"
LEN="${3:-8192}"
cmake --build "$BUILD" -j2 --target bench_calibrate_make_run calibrate >/dev/null
BIN="$(cd "$BUILD/bin" && pwd)"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
"$BIN/bench_calibrate_make_run" "$TMP/run" "$N" "$LEN" 2>/dev/null
# Every row calibrates the same folder: the work per row is identical, so runs per minute
# compare layouts and nothing else.
manifest() {
  echo "id,folder,format,bearing,rpm,load_n,fault"
  for i in $(seq -w 1 "$1"); do echo "b$i,$TMP/run,xjtu,uer204,2250,11000,outer"; done
}
manifest 16 > "$TMP/m16.csv"
manifest 4 > "$TMP/m4.csv"
MPIRUN=(mpirun --oversubscribe)
if [ "$(id -u)" -eq 0 ]; then MPIRUN+=(--allow-run-as-root); fi
# Each process writes its own peak RSS (KiB) to rss.<rank>.
WRAP=(sh -c '/usr/bin/time -f %M -o "$RSS.${OMPI_COMM_WORLD_RANK:-0}" "$@"' wrap)
echo "run: $N snapshots x $LEN samples per row; $(nproc) cores; load average $(cut -d' ' -f1-3 /proc/loadavg)"
declare -A reference  # Output digest of the first layout, per row count.
bench() {  # label manifest [mpirun -np K] -- [calibrate flags]
  local label=$1 m=$2 rows
  shift 2
  rows=$(($(wc -l < "$m") - 1))
  rm -rf "$TMP/out" "$TMP"/rss.*
  local t0 t1
  t0=$(date +%s.%N)
  RSS="$TMP/rss" "$@" "${WRAP[@]}" "$BIN/calibrate" --quiet --manifest "$m" --out-dir "$TMP/out" "${JOBS[@]}" \
    > /dev/null
  t1=$(date +%s.%N)
  local rss="" f
  for f in $(ls "$TMP"/rss.* | sort -t. -k2 -n); do rss="$rss $(( $(cat "$f") / 1024 ))"; done
  local digest
  digest=$(cd "$TMP/out" && find . -name calibration.json | sort | xargs sha256sum | sha256sum | cut -c1-12)
  if [ -z "${reference[$rows]:-}" ]; then reference[$rows]=$digest; fi
  printf "%-22s rows %2d  wall %7.1f s  runs/min %6.2f  peak RSS per process [MiB]:%s  outputs %s\n" \
    "$label" "$rows" "$(echo "$t1 - $t0" | bc -l)" "$(echo "60 * $rows / ($t1 - $t0)" | bc -l)" "$rss" \
    "$([ "$digest" = "${reference[$rows]}" ] && echo same || echo DIFFERENT)"
}
export RSS
JOBS=(--jobs 1); bench "--jobs 1" "$TMP/m16.csv"
JOBS=(--jobs 2); bench "--jobs 2" "$TMP/m16.csv"
JOBS=(); bench "mpirun -np 1" "$TMP/m16.csv" "${MPIRUN[@]}" -np 1
JOBS=(); bench "mpirun -np 2" "$TMP/m16.csv" "${MPIRUN[@]}" -np 2
JOBS=(); bench "mpirun -np 3" "$TMP/m16.csv" "${MPIRUN[@]}" -np 3
JOBS=(--jobs 1); bench "--jobs 1 (4 rows)" "$TMP/m4.csv"
JOBS=(); bench "mpirun -np 3 (4 rows)" "$TMP/m4.csv" "${MPIRUN[@]}" -np 3
if [ "${FULL:-0}" = 1 ]; then
  "$BIN/bench_calibrate_make_run" "$TMP/full" 339 32768 2>/dev/null
  /usr/bin/time -f "%e %U %S %M" -o "$TMP/tfull" "$BIN/calibrate" --folder "$TMP/full" --format xjtu \
    --bearing uer204 --rpm 2250 --load 11000 --fault outer --quiet --out "$TMP/full.json" > /dev/null
  read -r wall user sys rss < "$TMP/tfull"
  printf "one full-size run (339 x 32768): wall %s s, CPU %s s (user %s + sys %s), peak RSS %d MiB\n" \
    "$wall" "$(echo "$user + $sys" | bc -l)" "$user" "$sys" "$((rss / 1024))"
fi
