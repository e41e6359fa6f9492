// Structure identification (src/identify): resonance, damping, noise floor and gain recovered
// from records whose structure is known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "common/error.h"
#include "identify/identify_structure.h"
#include "signal/fault_frequencies.h"
#include "twin/simulate.h"
#include "twin/twin_parameters_json.h"

namespace bt::identify {
namespace {

// An impulse train at rate_hz through an SDOF resonator (f0, ζ): each impulse rings as
// e^{−ζω0 t}·sin(ωd t), the acceleration response of a mode to a hammer blow; plus white noise.
std::vector<double> RingingTrain(double fs, double seconds, double rate_hz, double f0, double zeta,
                                 double noise_std, unsigned seed) {
  const std::size_t n = static_cast<std::size_t>(fs * seconds);
  std::vector<double> x(n, 0.0);
  const double w0 = 2 * M_PI * f0, wd = w0 * std::sqrt(1 - zeta * zeta);
  const std::size_t ring = static_cast<std::size_t>(8.0 / (zeta * w0) * fs);
  for (double t0 = 0.001; t0 < seconds; t0 += 1.0 / rate_hz) {
    const std::size_t a = static_cast<std::size_t>(std::ceil(t0 * fs));
    for (std::size_t i = a; i < std::min(n, a + ring); ++i) {
      const double t = i / fs - t0;
      x[i] += std::exp(-zeta * w0 * t) * std::sin(wd * t);
    }
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, noise_std);
  for (double& v : x) v += g(rng);
  return x;
}

TEST(IdentifyStructureTest, ResonanceAndDampingOfARingingTrain) {
  for (const auto& [f0, zeta] : {std::pair{3100.0, 0.04}, std::pair{4700.0, 0.08}}) {
    const double fs = 12000, rate = 105;
    const std::vector<double> x = RingingTrain(fs, 2.0, rate, f0, zeta, 0.05, 3);
    StructureOptions o;
    o.line_spacing_hz = rate;
    o.min_band_hz = 4 * rate;
    const IdentifiedStructure s = IdentifyStructure(x, fs, o);
    EXPECT_NEAR(s.resonance_hz, f0, 0.01 * f0) << "f0 " << f0;
    EXPECT_NEAR(s.damping_ratio, zeta, 0.25 * zeta) << "f0 " << f0;
    EXPECT_LE(s.band_low_hz, f0);
    EXPECT_GE(s.band_high_hz, f0);
    EXPECT_FALSE(s.resonance_at_search_edge);
    EXPECT_TRUE(s.identified);
  }
}

TEST(IdentifyStructureTest, NoiseFloorOfWhiteNoise) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.3);
  std::vector<double> x(48000);
  for (double& v : x) v = g(rng);
  const IdentifiedStructure s = IdentifyStructure(x, 12000, StructureOptions{});
  EXPECT_NEAR(s.noise_std_g, 0.3, 0.05 * 0.3);
  EXPECT_FALSE(s.identified) << "peak/floor " << s.peak_to_floor;  // No resonance in white noise.
}

// The twin with a resonance put in band: the identified structure, written back into the twin,
// gives the resonator frequency the record was made with, within 3% (issue 11).
TEST(IdentifyStructureTest, TwinRecordWithAKnownResonance) {
  struct Case {
    const char* bearing;
    double fs, resonator_hz;
    twin::DefectLocation location;
  };
  for (const Case& c : {Case{"6205", 12000, 3300, twin::DefectLocation::kOuterRace},
                        Case{"6205", 25600, 6500, twin::DefectLocation::kInnerRace}}) {
    twin::TwinParameters p = twin::DefaultTwinParameters(c.bearing);
    p.structure.resonator_frequency_hz = c.resonator_hz;
    p.defect.location = c.location;
    p.defect.width_m =
        0.2e-3;  // Impulsive: a wide spall's smooth ramps put spectral zeros in band.
    p.noise.gaussian_std_g = 0.01;
    twin::SimOptions so;
    so.fs_hz = c.fs;
    so.duration_s = 1.0;
    so.discard_s = 0.05;
    so.seed = 7;
    const ingest::Recording rec = twin::Simulate(p, so);
    const auto& x = rec.channels[rec.ChannelIndex("vertical")].samples;
    const signal::FaultFrequencies ff =
        signal::ComputeFaultFrequencies(p.geometry, p.operating.shaft_speed_hz);
    const double line = c.location == twin::DefectLocation::kOuterRace ? ff.bpfo_hz : ff.bpfi_hz;
    StructureOptions o;
    o.line_spacing_hz = line;
    o.min_band_hz = 4 * line;
    const IdentifiedStructure s = IdentifyStructure(x, c.fs, o);
    twin::TwinParameters q = twin::DefaultTwinParameters(c.bearing);
    ApplyStructure(s, &q);
    std::printf("%s fs %g: resonator %g -> mode %g zeta %g -> resonator %g zeta %g\n", c.bearing,
                c.fs, c.resonator_hz, s.resonance_hz, s.damping_ratio,
                q.structure.resonator_frequency_hz, q.structure.resonator_damping_ratio);
    EXPECT_NEAR(q.structure.resonator_frequency_hz, c.resonator_hz, 0.03 * c.resonator_hz)
        << c.bearing << " at " << c.fs << " Hz; measured mode " << s.resonance_hz << " Hz";
    EXPECT_GT(q.structure.resonator_damping_ratio, 0.5 * p.structure.resonator_damping_ratio);
    EXPECT_LT(q.structure.resonator_damping_ratio, 2.0 * p.structure.resonator_damping_ratio);
    EXPECT_TRUE(s.identified);
    q.Validate();
  }
}

TEST(IdentifyStructureTest, BandGainOfAScaledRecord) {
  const double fs = 12000;
  const std::vector<double> clean = RingingTrain(fs, 1.0, 90, 3500, 0.05, 0.0, 1);
  const std::vector<double> noise =
      RingingTrain(fs, 1.0, 1e-9, 3500, 0.05, 0.02, 2);  // Noise only.
  std::vector<double> measured(clean.size());
  for (std::size_t i = 0; i < clean.size(); ++i) measured[i] = 2.5 * clean[i] + noise[i];
  EXPECT_NEAR(MatchBandGain(clean, measured, fs, 3000, 4000, 0.02), 2.5, 0.05 * 2.5);
}

TEST(IdentifyStructureTest, JsonRoundTripAndErrors) {
  IdentifiedStructure s;
  s.resonance_hz = 3000;
  s.damping_ratio = 0.05;
  s.gain = 1.7;
  s.gain_method = "level match";
  s.sample_rate_hz = 12000;
  const IdentifiedStructure t = StructureFromJson(StructureToJson(s), "x.json");
  EXPECT_EQ(StructureToJson(t), StructureToJson(s));
  nlohmann::json j = StructureToJson(s);
  j.erase("damping_ratio");
  EXPECT_THROW(StructureFromJson(j, "x.json"), DataError);
  StructureOptions o;
  o.max_damping_ratio = 2;
  EXPECT_THROW(o.Validate(), ConfigError);
  s.resonance_hz = 7000;  // Above fs/2.
  twin::TwinParameters p = twin::DefaultTwinParameters("6205");
  EXPECT_THROW(ApplyStructure(s, &p), ConfigError);
}

// SensorParameters::gain, which ApplyStructure writes: it scales the output exactly, it is in
// the twin JSON, a file without it reads as 1, and a gain <= 0 is refused.
TEST(IdentifyStructureTest, SensorGainInTheTwin) {
  twin::TwinParameters p = twin::DefaultTwinParameters("6205");
  p.structure.resonator_frequency_hz = 3300;
  p.defect.location = twin::DefectLocation::kOuterRace;
  p.defect.width_m = 0.3e-3;
  twin::SimOptions so;
  so.duration_s = 0.05;
  so.seed = 3;
  const ingest::Recording a = twin::Simulate(p, so);
  p.sensor.gain = 2.0;
  const ingest::Recording b = twin::Simulate(p, so);
  for (std::size_t c = 0; c < a.channels.size(); ++c)
    for (std::size_t i = 0; i < a.channels[c].samples.size(); ++i)
      ASSERT_EQ(b.channels[c].samples[i], 2.0 * a.channels[c].samples[i]);
  nlohmann::json j = p;
  EXPECT_EQ(j["sensor"]["gain"], 2.0);
  EXPECT_EQ(j.get<twin::TwinParameters>().sensor.gain, 2.0);
  j["sensor"].erase("gain");
  EXPECT_EQ(j.get<twin::TwinParameters>().sensor.gain, 1.0);
  p.sensor.gain = 0;
  EXPECT_THROW(p.Validate(), ConfigError);
}

}  // namespace
}  // namespace bt::identify
