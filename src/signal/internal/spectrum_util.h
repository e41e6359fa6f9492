// Helpers shared by the spectrum, envelope and kurtogram code.
#pragma once

#include <cstddef>
#include <span>

#include "signal/spectrum.h"

namespace bt::signal::internal {

/// ConfigError unless fs_hz is finite and > 0.
void CheckSampleRate(double fs_hz, const char* where);
/// DataError if x is empty or holds a non-finite sample (names the index).
void CheckFinite(std::span<const double> x, const char* where);

/// Fills frequency_hz and amplitude from dft, window_sum, record_length and resolution_hz.
void FillAmplitudes(AmplitudeSpectrum& s);

/// Gain of the window's main lobe at an offset of δ bins, relative to δ = 0: the exact
/// Dirichlet kernel for the rectangular window, sinc(δ)/(1 − δ²) for Hann (large-N form).
double WindowGain(Window window, double delta, std::size_t n);

}  // namespace bt::signal::internal
