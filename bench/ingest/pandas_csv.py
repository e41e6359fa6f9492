#!/usr/bin/python3
"""Times pandas.read_csv on the files bench_ingest_csv generated (and the real FEMTO files).

Usage: pandas_csv.py BENCH_DIR [REAL_FEMTO_DIR]
Prints one line per set: name, files, MB, best-of-3 seconds, MB/s.
"""
import glob
import os
import sys
import time

import pandas as pd


def time_set(name, files, header):
    if not files:
        return
    size = sum(os.path.getsize(f) for f in files)
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        for f in files:
            pd.read_csv(f, header=header)
        best = min(best, time.perf_counter() - t0)
    print(f"{name} {len(files)} {size / 1e6:.3f} {best:.4f} {size / 1e6 / best:.1f}")


def main():
    bench_dir = sys.argv[1]
    time_set("xjtu", sorted(glob.glob(os.path.join(bench_dir, "xjtu", "*.csv"))), 0)
    time_set("femto", sorted(glob.glob(os.path.join(bench_dir, "femto", "acc_*.csv"))), None)
    if len(sys.argv) > 2:
        time_set("real_femto", sorted(glob.glob(os.path.join(sys.argv[2], "acc_*.csv"))), None)


if __name__ == "__main__":
    main()
