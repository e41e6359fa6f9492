#!/bin/sh
# Times ComputeEnvelopeSpectrum / FastKurtogram (Google Benchmark) and the scipy equivalent on
# the same 32768-sample signal. Usage: bench/signal/run.sh [BUILD_DIR]   (default build-signal)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build-signal}
sig=$(mktemp /tmp/bt_bench_signal.XXXXXX.f64)
trap 'rm -f "$sig"' EXIT
/usr/bin/python3 "$here/make_signal.py" "$sig"
echo "== C++ (bearingtwin signal) =="
BT_BENCH_SIGNAL="$sig" "$build/bin/signal_bench" --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true
echo "== scipy =="
/usr/bin/python3 "$here/scipy_envelope.py" "$sig"
