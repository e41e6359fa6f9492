#!/usr/bin/python3
"""The same envelope steps with numpy/scipy, timed on the same snapshot.

Steps: FFT band-pass (brick-wall, zero phase) 2-6 kHz, scipy.signal.hilbert, squared envelope,
mean removed, rfft, one-sided amplitude 2|E|/N. Also a Butterworth filtfilt variant (the usual
scipy recipe). Prints the median time per call and the strongest SES line as a cross-check.
Usage: scipy_envelope.py SIGNAL.f64
"""
import sys
import timeit

import numpy as np
import scipy
from scipy import signal

FS, LOW, HIGH = 25600.0, 2000.0, 6000.0
x = np.fromfile(sys.argv[1], dtype="<f8")
n = x.size


def ses_fft_band(x):
    X = np.fft.rfft(x)
    f = np.fft.rfftfreq(n, 1 / FS)
    X[(f < LOW) | (f > HIGH)] = 0
    band = np.fft.irfft(X, n)
    e = np.abs(signal.hilbert(band)) ** 2
    return 2 * np.abs(np.fft.rfft(e - e.mean())) / n


SOS = signal.butter(4, [LOW, HIGH], btype="bandpass", fs=FS, output="sos")


def ses_butter(x):
    band = signal.sosfiltfilt(SOS, x)
    e = np.abs(signal.hilbert(band)) ** 2
    return 2 * np.abs(np.fft.rfft(e - e.mean())) / n


for name, fn in [("fft_band", ses_fft_band), ("butter_filtfilt", ses_butter)]:
    times = timeit.repeat(lambda: fn(x), number=20, repeat=15)
    a = fn(x)
    k = 1 + int(np.argmax(a[1 : int(500 * n / FS)]))
    print(f"scipy {name}: median {1e6 * np.median(times) / 20:.0f} us per call "
          f"(scipy {scipy.__version__}, numpy {np.__version__}); strongest SES line below 500 Hz "
          f"at {k * FS / n:.2f} Hz, amplitude {a[k]:.6g}")
