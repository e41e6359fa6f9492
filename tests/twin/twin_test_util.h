// Shared helpers of the twin tests: envelope lines and band energy of a simulated channel.
#pragma once

#include <cmath>
#include <span>
#include <vector>

#include "ingest/recording.h"
#include "signal/envelope.h"
#include "signal/spectrum.h"

namespace bt::twin::testing {

inline std::span<const double> Tail(const ingest::Recording& r, const char* channel,
                                    double skip_s) {
  const auto& s = r.channels[r.ChannelIndex(channel)].samples;
  const std::size_t skip = static_cast<std::size_t>(std::lround(skip_s * r.sample_rate_hz));
  return std::span<const double>(s).subspan(skip);
}

/// Envelope spectrum in a fixed band that holds the structure's in-band modes.
inline signal::EnvelopeSpectrum Envelope(std::span<const double> x, double fs, double lo = 500,
                                         double hi = 5000) {
  signal::EnvelopeOptions o;
  o.band_low_hz = lo;
  o.band_high_hz = std::min(hi, 0.45 * fs);
  o.max_frequency_hz = 1000;
  return signal::ComputeEnvelopeSpectrum(x, fs, o);
}

/// Fraction of the spectral power within ±half_bins of `f_hz` out of ±10 % around it: how
/// sharp a line is.
inline double LineConcentration(const signal::AmplitudeSpectrum& s, double f_hz, int half_bins) {
  const double res = s.resolution_hz;
  const long k0 = std::lround(f_hz / res);
  const long wide = std::max<long>(half_bins + 2, std::lround(0.1 * f_hz / res));
  double in = 0, all = 0;
  for (long k = k0 - wide; k <= k0 + wide; ++k) {
    if (k < 0 || k >= static_cast<long>(s.size())) continue;
    const double p = s.amplitude[k] * s.amplitude[k];
    all += p;
    if (std::abs(k - k0) <= half_bins) in += p;
  }
  return all > 0 ? in / all : 0;
}

inline double Rms(std::span<const double> x) {
  double s = 0;
  for (double v : x) s += v * v;
  return std::sqrt(s / x.size());
}

}  // namespace bt::twin::testing
