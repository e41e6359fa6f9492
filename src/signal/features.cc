#include "signal/features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.h"
#include "signal/internal/spectrum_util.h"

namespace bt::signal {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

FamilyLine NanLine() { return {kNan, kNan, kNan}; }

}  // namespace

void FeatureOptions::Validate() const {
  envelope.Validate();
  bands.Validate();
  if (!(min_fault_periods > 0) || !std::isfinite(min_fault_periods))
    throw ConfigError("FeatureOptions::min_fault_periods = " + std::to_string(min_fault_periods) +
                      "; must be finite and > 0");
}

EnvelopeSpectrum ComputeFaultEnvelope(std::span<const double> x, double fs_hz,
                                      double highest_fundamental_hz,
                                      const FeatureOptions& options) {
  options.Validate();
  internal::CheckSampleRate(fs_hz, "ComputeFaultEnvelope");
  if (!(highest_fundamental_hz > 0) || !std::isfinite(highest_fundamental_hz))
    throw ConfigError("ComputeFaultEnvelope: highest_fundamental_hz = " +
                      std::to_string(highest_fundamental_hz) + "; must be finite and > 0");
  EnvelopeOptions env = options.envelope;
  const bool automatic = env.band_low_hz == 0 && env.band_high_hz == 0;
  if (automatic && options.kurtogram_fits_harmonics)
    env.kurtogram.min_bandwidth_hz =
        std::max(env.kurtogram.min_bandwidth_hz,
                 std::min((options.bands.num_harmonics + 1) * highest_fundamental_hz, 0.5 * fs_hz));
  return ComputeEnvelopeSpectrum(x, fs_hz, env);
}

std::vector<FeatureRow> ExtractFeatures(const ingest::Recording& rec,
                                        const FeatureOptions& options) {
  options.Validate();
  internal::CheckSampleRate(rec.sample_rate_hz, "ExtractFeatures");
  std::vector<std::size_t> selected;
  if (options.channels.empty()) {
    for (std::size_t i = 0; i < rec.channels.size(); ++i) selected.push_back(i);
  } else {
    for (const std::string& name : options.channels) selected.push_back(rec.ChannelIndex(name));
  }

  const bool kinematics_known = rec.bearing.num_balls > 0 && rec.condition.shaft_speed_hz > 0;
  FaultFrequencies lines;
  if (kinematics_known) lines = ComputeFaultFrequencies(rec.bearing, rec.condition.shaft_speed_hz);
  const FaultFamily families[4] = {FaultFamily::kFtf, FaultFamily::kBpfo, FaultFamily::kBpfi,
                                   FaultFamily::kBsf2x};

  std::vector<FeatureRow> rows;
  for (std::size_t ci : selected) {
    const ingest::Channel& ch = rec.channels[ci];
    FeatureRow row;
    row.source = rec.source_file;
    row.channel = ch.name;
    row.time_s = rec.time_s;
    row.shaft_speed_hz = rec.condition.shaft_speed_hz;
    row.stats = ComputeTimeStats(ch.samples);
    FamilyLine* out[4] = {&row.ftf, &row.bpfo, &row.bpfi, &row.bsf};
    for (FamilyLine* l : out) *l = NanLine();
    row.band_low_hz = row.band_high_hz = kNan;

    const double duration_s = double(ch.samples.size()) / rec.sample_rate_hz;
    bool resolvable[4] = {false, false, false, false};
    double highest_hz = 0.0;
    for (int i = 0; i < 4 && kinematics_known; ++i) {
      const double f = FamilyFundamentalHz(lines, families[i]);
      resolvable[i] = duration_s * f >= options.min_fault_periods;
      if (resolvable[i]) highest_hz = std::max(highest_hz, f);
    }
    // The fast kurtogram needs 256 samples; a record that short resolves no line anyway.
    if (highest_hz > 0 && ch.samples.size() >= 256) {
      const EnvelopeSpectrum ses =
          ComputeFaultEnvelope(ch.samples, rec.sample_rate_hz, highest_hz, options);
      row.band_low_hz = ses.band_low_hz;
      row.band_high_hz = ses.band_high_hz;
      for (int i = 0; i < 4; ++i) {
        if (!resolvable[i]) continue;
        const FaultBandMetrics m =
            MeasureFaultFamily(ses, FamilyFundamentalHz(lines, families[i]), options.bands);
        const SpectralPeak& p = m.harmonics.front().line;
        if (p.found) *out[i] = {p.frequency_hz, p.amplitude, p.snr};
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace bt::signal
