#!/bin/bash
# Twin cost: C++ fast and CVODE reference integrators (Google Benchmark) and the scipy
# baseline, as one table of seconds per simulated second (bench/twin/RESULTS.md).
#
#   bench/twin/run.sh [BUILD_DIR]     (default: build-ref beside this checkout's sources)
#
# Env: BT_BENCH_REPS (default 3) repetitions per benchmark; SCIPY_SPAN_S (default 0.1)
# simulated seconds for scipy; BT_BENCH_CPU (default 0) the core everything is pinned to.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$(cd "$here/../.." && pwd)"
build="${1:-$src/build-ref}"
reps="${BT_BENCH_REPS:-3}"
span="${SCIPY_SPAN_S:-0.1}"
cpu="${BT_BENCH_CPU:-0}"
pin=()
if command -v taskset >/dev/null; then pin=(taskset -c "$cpu"); fi

cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target twin_bench >/dev/null
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

"$build/bin/twin_bench" --dump-params "$out/params.json"
"${pin[@]}" "$build/bin/twin_bench" --benchmark_repetitions="$reps" \
    --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/bench.json" --benchmark_out_format=json >/dev/null
"${pin[@]}" /usr/bin/python3 "$here/scipy_twin.py" "$out/params.json" --span "$span" \
    > "$out/scipy.json"

/usr/bin/python3 - "$out/bench.json" "$out/scipy.json" <<'EOF'
import json, sys
bench = json.load(open(sys.argv[1]))
scipy = json.load(open(sys.argv[2]))
print(f"host: {bench['context'].get('host_name', '?')}, {bench['context']['num_cpus']} cpus, "
      f"load avg {bench['context'].get('load_avg', '?')}")
print(f"{'case':48s} {'cpu s/sim s':>12s} {'wall s/sim s':>13s} {'steps/sim s':>12s} "
      f"{'rhs/sim s':>11s} {'restarts/sim s':>15s}")
rows = {}
for b in bench["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    name = b["run_name"]
    # s_per_sim_s is CPU time based; wall = real_time / cpu_time × that.
    cpu = b["s_per_sim_s"]
    wall = cpu * b["real_time"] / b["cpu_time"]
    print(f"{name:48s} {cpu:12.4f} {wall:13.4f} {b['steps_per_sim_s']:12.0f} "
          f"{b['rhs_per_sim_s']:11.0f} {b.get('restarts_per_sim_s', 0):15.0f}")
print(f"{'scipy solve_ivp ' + scipy['method'] + ' rtol ' + str(scipy['rtol']) + ' (' + str(scipy['span_s']) + ' s span)':48s} "
      f"{scipy['cpu_s_per_sim_s']:12.4f} {scipy['wall_s_per_sim_s']:13.4f} {'-':>12s} "
      f"{scipy['rhs_evals_per_sim_s']:11.0f} {'-':>15s}")
print("(medians of the repetitions; 'cpu' = process CPU time, the fair figure on a shared host)")
EOF
