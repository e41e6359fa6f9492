#!/usr/bin/env bash
# Sets up, builds and runs the main job: calibrate the twin on XJTU-SY Bearing2_5.
# Extra arguments are passed to calibrate (e.g. --data-root DIR, --quiet).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build}"
bash scripts/setup.sh
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DBT_BUILD_TESTS=OFF -DBT_BUILD_BENCH=OFF
cmake --build "$BUILD_DIR" -j 2 --target calibrate generate
"$BUILD_DIR/bin/calibrate" --dataset xjtu 2_5 --out results/xjtu_2_5.json --report results/xjtu_2_5 "$@"
