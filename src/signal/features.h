// Per-record features: the artifact signal hands to fit/calibrate/update (docs/signal.md §6).
#pragma once

#include <string>
#include <vector>

#include "ingest/recording.h"
#include "signal/envelope.h"
#include "signal/fault_bands.h"
#include "signal/time_stats.h"

namespace bt::signal {

/// The fundamental (k = 1) line of one fault family in the SES. NaN when not measurable.
struct FamilyLine {
  double peak_hz = 0.0;   ///< Interpolated frequency of the highest bin within ±2% of f.
  double peak_amp = 0.0;  ///< SES amplitude, (channel unit)².
  double snr = 0.0;       ///< Bin amplitude / median noise floor (ratio).
};

/// One channel of one recording. The `bsf` family is 2×BSF (a ball defect striking both
/// races, CWRU's "BSF"), not the ball spin frequency.
struct FeatureRow {
  std::string source, channel;
  double time_s = 0.0;
  double shaft_speed_hz = 0.0;  ///< From the recording (0 = unknown).
  TimeStats stats;
  FamilyLine ftf, bpfo, bpfi, bsf;
  double band_low_hz = 0.0;  ///< Demodulation band of the SES; NaN when no SES was made.
  double band_high_hz = 0.0;
};

struct FeatureOptions {
  /// The demodulation band; (0, 0) = fast kurtogram.
  EnvelopeOptions envelope;
  FaultBandOptions bands;
  /// A family's line is NaN when the record holds fewer than this many of its periods: shorter
  /// records cannot resolve it (an XJTU excerpt of ~400 samples holds < 3 BPFO periods).
  double min_fault_periods = 4.0;
  /// With the kurtogram, choose only bands at least (num_harmonics + 1) × the highest
  /// measured fundamental wide, so that every measured line fits in the SES.
  bool kurtogram_fits_harmonics = true;
  std::vector<std::string> channels;  ///< Empty = every channel.
  void Validate() const;
};

/// The SES that ExtractFeatures measures: options.envelope, except that with an automatic
/// band and kurtogram_fits_harmonics the kurtogram picks only bands at least
/// min((num_harmonics + 1)·highest_fundamental_hz, fs/2) wide. This is the one band rule used
/// for every record (docs/signal.md §3.3).
EnvelopeSpectrum ComputeFaultEnvelope(std::span<const double> x, double fs_hz,
                                      double highest_fundamental_hz, const FeatureOptions& options);

/// One row per (selected) channel. The fault families need rec.bearing (num_balls > 0) and
/// rec.condition.shaft_speed_hz > 0; without them, or when the record is too short, the family
/// lines and the band are NaN. Throws DataError for a channel that is absent or not finite,
/// ConfigError for bad options or a bad sample rate.
std::vector<FeatureRow> ExtractFeatures(const ingest::Recording& rec,
                                        const FeatureOptions& options);

}  // namespace bt::signal
