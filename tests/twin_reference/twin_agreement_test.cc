// The fast fixed-step integrator against the CVODE reference on the twin itself: a 6205 with
// an outer-race defect at 25.6 kHz (docs/model.md "integrators").
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "signal/envelope.h"
#include "signal/spectrum.h"
#include "signal/time_stats.h"
#include "twin/simulate.h"
#include "twin/twin_parameters.h"

namespace bt::twin {
namespace {

constexpr double kFsHz = 25600.0;
// Settling: the twin starts in static equilibrium, but the first defect impacts ring up the
// pedestal modes; 0.1 s is > 20 time constants of the slowest (pedestal, ζ = 0.11, 240 Hz).
constexpr double kDiscardS = 0.1;
constexpr double kDurationS = 0.4;

TwinParameters OuterRace6205(DefectProfile profile = DefectProfile::kSmooth) {
  TwinParameters p = DefaultTwinParameters("6205");
  p.defect.location = DefectLocation::kOuterRace;
  p.defect.profile = profile;
  // No sensor noise: the comparison is about the integration, not about the noise draw.
  p.noise.gaussian_std_g = 0.0;
  p.noise.bandlimited_psd_g2_per_hz = 0.0;
  return p;
}

SimulationResult RunTwin(const TwinParameters& p, IntegratorKind kind, double rtol) {
  SimOptions o;
  o.fs_hz = kFsHz;
  o.duration_s = kDurationS;
  o.discard_s = kDiscardS;
  o.integrator.kind = kind;
  o.integrator.rtol = rtol;
  return SimulateWithStats(p, o);
}

double Rms(const ingest::Recording& r, const std::string& channel) {
  return signal::ComputeTimeStats(r.channels.at(r.ChannelIndex(channel)).samples).rms;
}

double BpfoHz(const TwinParameters& p) {
  return TwinFaultOrders(p).bpfo * p.operating.shaft_speed_hz;
}

// The reference runs once per tolerance for the whole suite (each run is ~0.3 s).
class TwinAgreement : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    params_ = new TwinParameters(OuterRace6205());
    fast_ = new SimulationResult(RunTwin(*params_, IntegratorKind::kFast, 1e-4));
    ref4_ = new SimulationResult(RunTwin(*params_, IntegratorKind::kReference, 1e-4));
    ref6_ = new SimulationResult(RunTwin(*params_, IntegratorKind::kReference, 1e-6));
  }
  static void TearDownTestSuite() {
    delete params_;
    delete fast_;
    delete ref4_;
    delete ref6_;
  }
  static TwinParameters* params_;
  static SimulationResult* fast_;
  static SimulationResult* ref4_;
  static SimulationResult* ref6_;
};
TwinParameters* TwinAgreement::params_ = nullptr;
SimulationResult* TwinAgreement::fast_ = nullptr;
SimulationResult* TwinAgreement::ref4_ = nullptr;
SimulationResult* TwinAgreement::ref6_ = nullptr;

// The sensor RMS of the fast integrator is within 2% of the tight reference, per channel.
TEST_F(TwinAgreement, FastRmsMatchesTightReference) {
  for (const char* channel : {"vertical", "horizontal"}) {
    const double fast = Rms(fast_->recording, channel);
    const double ref = Rms(ref6_->recording, channel);
    ASSERT_GT(ref, 0.0) << channel;
    EXPECT_LT(std::abs(fast - ref) / ref, 0.02)
        << channel << ": fast " << fast << " g, ref " << ref << " g";
  }
}

// Tightening the reference from the seed paper's rtol 1e-4 to 1e-6 moves the RMS by < 1%: the
// 1e-4 reference is already converged at the level the calibration looks at.
TEST_F(TwinAgreement, ReferenceRmsConvergedAtSeedTolerance) {
  for (const char* channel : {"vertical", "horizontal"}) {
    const double loose = Rms(ref4_->recording, channel);
    const double tight = Rms(ref6_->recording, channel);
    EXPECT_LT(std::abs(loose - tight) / tight, 0.01)
        << channel << ": rtol 1e-4 " << loose << " g, 1e-6 " << tight << " g";
  }
}

// The squared-envelope spectra of both integrators show the outer-race family at the same
// frequencies (within one bin of each other, and within 2% of the kinematic BPFO — the twin
// has no slip here) with line amplitudes within a factor 1.2 (the SES is in g², so 2% in RMS
// alone allows ~4%; the rest is the impulse shape at each entry into the spall).
TEST_F(TwinAgreement, EnvelopeSpectrumFaultLinesAgree) {
  constexpr double kAmplitudeFactor = 1.2;
  const auto& ref_x = ref6_->recording.channels.at(ref6_->recording.ChannelIndex("vertical"));
  const auto& fast_x = fast_->recording.channels.at(fast_->recording.ChannelIndex("vertical"));
  signal::EnvelopeOptions opts;  // Band from the kurtogram of the reference...
  const signal::EnvelopeSpectrum ref_ses =
      signal::ComputeEnvelopeSpectrum(ref_x.samples, kFsHz, opts);
  opts.band_low_hz = ref_ses.band_low_hz;  // ...and the same band for the fast signal.
  opts.band_high_hz = ref_ses.band_high_hz;
  const signal::EnvelopeSpectrum fast_ses =
      signal::ComputeEnvelopeSpectrum(fast_x.samples, kFsHz, opts);
  ASSERT_EQ(ref_ses.resolution_hz, fast_ses.resolution_hz);

  const double bpfo = BpfoHz(*params_);
  for (int harmonic = 1; harmonic <= 3; ++harmonic) {
    const double f = harmonic * bpfo;
    const signal::SpectralPeak ref = signal::FindPeak(ref_ses, f, 0.02 * f);
    const signal::SpectralPeak fast = signal::FindPeak(fast_ses, f, 0.02 * f);
    ASSERT_TRUE(ref.found && fast.found) << "harmonic " << harmonic;
    // A real line, not the floor: otherwise the comparisons below say nothing.
    EXPECT_GT(ref.snr, 10.0) << "harmonic " << harmonic;
    EXPECT_LE(std::abs(static_cast<long>(ref.bin) - static_cast<long>(fast.bin)), 1)
        << "harmonic " << harmonic;
    EXPECT_NEAR(ref.frequency_hz, f, 0.02 * f) << "harmonic " << harmonic;
    EXPECT_LT(fast.amplitude, kAmplitudeFactor * ref.amplitude) << "harmonic " << harmonic;
    EXPECT_GT(fast.amplitude, ref.amplitude / kAmplitudeFactor) << "harmonic " << harmonic;
  }
}

// Issue 11's twin (the bearing carries the load, extended profile, 3 kHz resonator: M = 2)
// keeps the fast RMS within 2% of the tight reference.
TEST(TwinAgreementIssue11, FastRmsMatchesTightReference) {
  TwinParameters p = OuterRace6205(DefectProfile::kExtended);
  p.operating.bearing_carries_load = true;
  p.structure.resonator_frequency_hz = 3000;
  const SimulationResult fast = RunTwin(p, IntegratorKind::kFast, 1e-4);
  const SimulationResult ref = RunTwin(p, IntegratorKind::kReference, 1e-6);
  for (const char* channel : {"vertical", "horizontal"}) {
    const double f = Rms(fast.recording, channel), r = Rms(ref.recording, channel);
    ASSERT_GT(r, 0.0) << channel;
    EXPECT_LT(std::abs(f - r) / r, 0.02) << channel << ": fast " << f << " g, ref " << r << " g";
  }
}

// With the rectangular profile the defect edges are root functions: the reference restarts at
// every edge crossing, i.e. twice per ball pass, 2·BPFO times per simulated second.
TEST(TwinRectangularDefect, ReferenceRestartsAtEveryDefectEdge) {
  const TwinParameters p = OuterRace6205(DefectProfile::kRectangular);
  SimOptions o;
  o.fs_hz = kFsHz;
  o.duration_s = 0.2;
  o.discard_s = 0.0;
  o.integrator.kind = IntegratorKind::kReference;
  o.integrator.rtol = 1e-4;
  const SimulationResult r = SimulateWithStats(p, o);
  // The integrated span is a little longer than the recording: the anti-alias filter needs
  // `half` internal samples past the end. Bound it by one output-rate millisecond.
  const double span_s = o.duration_s;
  const double expected = 2.0 * BpfoHz(p) * span_s;
  EXPECT_GE(r.stats.root_restarts, std::floor(expected) - 2);
  EXPECT_LE(r.stats.root_restarts, std::ceil(expected + 2.0 * BpfoHz(p) * 1e-3) + 2);
}

}  // namespace
}  // namespace bt::twin
