#!/usr/bin/python3
"""Writes the benchmark snapshot: 32768 float64 samples (raw, little-endian) at 25.6 kHz.

Impacts at 115 Hz (an XJTU-SY BPFO) ring a 4 kHz resonance, plus white noise; seed fixed.
Usage: make_signal.py OUT.f64
"""
import sys

import numpy as np

FS, N = 25600.0, 32768
rng = np.random.default_rng(2024)
t = np.arange(N) / FS
x = rng.normal(0.0, 0.5, N)
w, decay = 2 * np.pi * 4000.0, 0.05 * 2 * np.pi * 4000.0
for t0 in np.arange(0.5 / 115.0, N / FS, 1 / 115.0):
    tau = t - t0
    m = tau >= 0
    x[m] += np.exp(-decay * tau[m]) * np.sin(w * tau[m])
x.astype("<f8").tofile(sys.argv[1])
