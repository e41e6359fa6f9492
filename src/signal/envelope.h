// Envelope analysis: zero-phase band-pass, analytic signal, squared-envelope spectrum (SES)
// (Randall & Antoni 2011; docs/signal.md §3).
#pragma once

#include <span>
#include <vector>

#include "signal/kurtogram.h"
#include "signal/spectrum.h"

namespace bt::signal {

struct EnvelopeOptions {
  /// Demodulation band. Both 0 = choose it by the fast kurtogram (its best band).
  double band_low_hz = 0.0;
  double band_high_hz = 0.0;
  /// Width of each raised-cosine band edge, as a fraction of the band width, placed inside the
  /// band (nothing outside [low, high] passes). 0 = brick-wall; must be in [0, 0.5].
  double edge_fraction = 0.1;
  /// Window of the SES. Hann keeps neighbouring lines apart; rectangular is the textbook SES.
  Window window = Window::kHann;
  /// Highest SES frequency kept; 0 = all (the SES holds nothing above the band width).
  double max_frequency_hz = 0.0;
  KurtogramOptions kurtogram;
  void Validate() const;
};

/// The SES: for the analytic band signal z, the spectrum of |z|² with its mean removed, on
/// the grid k·fs/N of the full record. Amplitudes follow AmplitudeSpectrum's convention, in
/// (signal unit)²: a squared envelope m + a·cos(2π f t) reads a at f. The complex band signal
/// is formed at a reduced length M ≥ 2·(band bins) (an exact trigonometric interpolation, not
/// an approximation: |z|² has no content beyond ± band width), so the cost scales with the band.
struct EnvelopeSpectrum : AmplitudeSpectrum {
  double band_low_hz = 0.0;  ///< Band actually used.
  double band_high_hz = 0.0;
  bool band_from_kurtogram = false;
  double band_kurtosis = 0.0;  ///< Kurtogram kurt2 of the band (0 if the band was given).
  double band_level = 0.0;     ///< Kurtogram level of the band (0 if the band was given).
};

/// Throws DataError for an empty or non-finite signal, ConfigError for bad options (also a band
/// above fs/2 or narrower than one bin).
EnvelopeSpectrum ComputeEnvelopeSpectrum(std::span<const double> x, double fs_hz,
                                         const EnvelopeOptions& options);

/// The squared envelope |z[n]|² at full length N, for the given band (must be set), before mean
/// removal. For tests and plots; ComputeEnvelopeSpectrum does not use it.
std::vector<double> ComputeSquaredEnvelope(std::span<const double> x, double fs_hz,
                                           const EnvelopeOptions& options);

}  // namespace bt::signal
