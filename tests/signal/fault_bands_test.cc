#include "signal/fault_bands.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/error.h"
#include "signal/envelope.h"
#include "synthetic.h"

namespace bt::signal {
namespace {

// CWRU 6205 drive end at 1797 rpm ([CWRU] geometry; lines in docs/signal.md §2.1).
FaultFrequencies Lines6205() {
  ingest::BearingGeometry g;
  g.ball_diameter_m = 7.94e-3;
  g.pitch_diameter_m = 39.04e-3;
  g.num_balls = 9;
  return ComputeFaultFrequencies(g, 1797.0 / 60.0);
}

EnvelopeSpectrum Ses(const std::vector<double>& x, double fs_hz) {
  EnvelopeOptions o;
  o.band_low_hz = 2000;
  o.band_high_hz = 4500;
  return ComputeEnvelopeSpectrum(x, fs_hz, o);
}

testing::ImpactTrain Train(double rate_hz) {
  testing::ImpactTrain p;
  p.fs_hz = 12000;
  p.n = 1 << 16;  // 5.5 s, 0.18 Hz bins
  p.rate_hz = rate_hz;
  p.resonance_hz = 3200;
  p.noise_sigma = 0.4;
  p.jitter = 0.01;
  return p;
}

// Impacts at BPFO (with 1% slip jitter) → harmonics 1..3 of BPFO found within ±2% with high
// SNR, and the diagnosis is BPFO.
TEST(FaultBandsTest, OuterRaceTrainIsDiagnosedAsBpfo) {
  const FaultFrequencies f = Lines6205();
  const EnvelopeSpectrum s = Ses(testing::MakeImpacts(Train(f.bpfo_hz)), 12000);
  const FaultBandMetrics m = MeasureFaultFamily(s, f.bpfo_hz, FaultBandOptions{});
  ASSERT_EQ(m.harmonics.size(), 3u);
  for (const HarmonicMetrics& h : m.harmonics) {
    ASSERT_TRUE(h.line.found);
    EXPECT_NEAR(h.line.frequency_hz, h.order * f.bpfo_hz, 0.003 * h.order * f.bpfo_hz) << h.order;
    EXPECT_GT(h.line.snr, 20.0) << h.order;
    EXPECT_FALSE(h.lower_sideband.found);  // no spacing given
  }
  const Diagnosis d = DiagnoseFaultFamily(s, f);
  EXPECT_EQ(d.DominantName(), "bpfo");
}

// Impacts at BPFI whose strength follows the shaft rotation (load zone) → BPFI harmonics with
// sidebands at ±f_r, and the diagnosis is BPFI.
TEST(FaultBandsTest, InnerRaceTrainHasShaftSidebands) {
  const FaultFrequencies f = Lines6205();
  testing::ImpactTrain p = Train(f.bpfi_hz);
  p.modulation_hz = f.shaft_speed_hz;
  p.modulation_depth = 0.8;
  const EnvelopeSpectrum s = Ses(testing::MakeImpacts(p), 12000);
  const FaultBandMetrics m = MeasureFaultFamily(s, f.bpfi_hz, FaultBandOptions{}, f.shaft_speed_hz);
  for (const HarmonicMetrics& h : m.harmonics) {
    EXPECT_NEAR(h.line.frequency_hz, h.order * f.bpfi_hz, 0.003 * h.order * f.bpfi_hz);
    ASSERT_TRUE(h.lower_sideband.found);
    EXPECT_NEAR(h.lower_sideband.frequency_hz, h.order * f.bpfi_hz - f.shaft_speed_hz, 0.5);
    EXPECT_NEAR(h.upper_sideband.frequency_hz, h.order * f.bpfi_hz + f.shaft_speed_hz, 0.5);
    EXPECT_GT(h.upper_sideband.snr, 10.0);
  }
  EXPECT_EQ(DiagnoseFaultFamily(s, f).DominantName(), "bpfi");
}

// Impacts at 2×BSF → bsf_2x.
TEST(FaultBandsTest, BallTrainIsDiagnosedAsTwiceBsf) {
  const FaultFrequencies f = Lines6205();
  const EnvelopeSpectrum s = Ses(testing::MakeImpacts(Train(f.bsf_2x_hz)), 12000);
  EXPECT_EQ(DiagnoseFaultFamily(s, f).DominantName(), "bsf_2x");
}

// Gaussian noise alone: no family's fundamental clears the SNR threshold → "none".
TEST(FaultBandsTest, NoiseIsDiagnosedAsNone) {
  const FaultFrequencies f = Lines6205();
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    const EnvelopeSpectrum s = Ses(testing::WhiteNoise(1 << 16, 1.0, seed), 12000);
    const Diagnosis d = DiagnoseFaultFamily(s, f);
    EXPECT_EQ(d.DominantName(), "none") << "seed " << seed;
    ASSERT_EQ(d.families.size(), 4u);
  }
}

// Families whose harmonics lie beyond the SES come back not found rather than failing.
TEST(FaultBandsTest, HarmonicsBeyondSpectrumAreNotFound) {
  const FaultFrequencies f = Lines6205();
  EnvelopeOptions o;
  o.band_low_hz = 3000;
  o.band_high_hz = 3250;  // SES ends at 250 Hz
  const EnvelopeSpectrum s =
      ComputeEnvelopeSpectrum(testing::MakeImpacts(Train(f.bpfo_hz)), 12000, o);
  const FaultBandMetrics m = MeasureFaultFamily(s, f.bpfo_hz, FaultBandOptions{});
  EXPECT_TRUE(m.harmonics[0].line.found);
  EXPECT_TRUE(m.harmonics[1].line.found);
  EXPECT_FALSE(m.harmonics[2].line.found);  // 322 Hz
}

TEST(FaultBandsTest, ValidatesOptions) {
  FaultBandOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.num_harmonics = 0;
  EXPECT_THROW(o.Validate(), ConfigError);
  o = FaultBandOptions{};
  o.relative_half_width = 0.0;
  EXPECT_THROW(o.Validate(), ConfigError);
  DiagnosisOptions d;
  d.min_detected_harmonics = 4;  // > num_harmonics = 3
  EXPECT_THROW(d.Validate(), ConfigError);
}

}  // namespace
}  // namespace bt::signal
