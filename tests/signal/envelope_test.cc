#include "signal/envelope.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "common/error.h"
#include "synthetic.h"

namespace bt::signal {
namespace {

constexpr double kFs = 10000.0;
constexpr std::size_t kN = 10000;  // 1 Hz bins

// x = (1 + m·cos 2π f_m t)·cos 2π f_c t has analytic band signal z = (1 + m cos)·e^{jω_c t}, so
// |z|² = 1 + m²/2 + 2m·cos(ω_m t) + (m²/2)·cos(2ω_m t): the SES reads 2m at f_m, m²/2 at 2f_m.
class AmEnvelopeTest : public ::testing::TestWithParam<Window> {};

TEST_P(AmEnvelopeTest, RecoversModulationFrequencyAndDepth) {
  const double m = 0.4, fm = 37.0, fc = 2000.0;
  std::vector<double> x(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const double t = double(i) / kFs;
    x[i] =
        (1 + m * std::cos(2 * std::numbers::pi * fm * t)) * std::cos(2 * std::numbers::pi * fc * t);
  }
  EnvelopeOptions o;
  o.band_low_hz = 1500;
  o.band_high_hz = 2500;  // flat region of the band covers fc ± 2fm
  o.window = GetParam();
  const EnvelopeSpectrum s = ComputeEnvelopeSpectrum(x, kFs, o);
  EXPECT_DOUBLE_EQ(s.resolution_hz, 1.0);
  EXPECT_FALSE(s.band_from_kurtogram);
  // Strongest SES line anywhere is the modulation frequency.
  std::size_t k = 1;
  for (std::size_t j = 1; j < s.size(); ++j)
    if (s.amplitude[j] > s.amplitude[k]) k = j;
  EXPECT_EQ(k, 37u);
  EXPECT_NEAR(s.amplitude[37], 2 * m, 1e-9);
  EXPECT_NEAR(s.amplitude[74], m * m / 2, 1e-9);
  EXPECT_NEAR(s.amplitude[0], 0.0, 1e-12);  // mean removed
  EXPECT_LT(s.amplitude[50], 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Windows, AmEnvelopeTest,
                         ::testing::Values(Window::kRectangular, Window::kHann),
                         [](const auto& info) { return std::string(WindowName(info.param)); });

// The reduced-length computation equals a direct DFT of the full-length squared envelope
// (naive O(N) sums at a few bins), rectangular window: amplitude = 2|E_j|/N.
TEST(EnvelopeTest, DecimatedSesEqualsDirectDftOfSquaredEnvelope) {
  testing::ImpactTrain p;
  p.fs_hz = 12000;
  p.n = 12000;
  p.rate_hz = 87.0;
  p.noise_sigma = 0.2;
  const std::vector<double> x = testing::MakeImpacts(p);
  EnvelopeOptions o;
  o.band_low_hz = 2200;
  o.band_high_hz = 3900;
  o.window = Window::kRectangular;
  const EnvelopeSpectrum s = ComputeEnvelopeSpectrum(x, p.fs_hz, o);
  const std::vector<double> e = ComputeSquaredEnvelope(x, p.fs_hz, o);
  double mean = 0;
  for (double v : e) mean += v;
  mean /= double(e.size());
  for (std::size_t j : {1u, 87u, 174u, 500u, 1234u}) {
    std::complex<double> acc = 0;
    for (std::size_t n = 0; n < e.size(); ++n)
      acc += (e[n] - mean) *
             std::polar(1.0, -2 * std::numbers::pi * double(j * n % e.size()) / double(e.size()));
    const double direct = 2 * std::abs(acc) / double(e.size());
    EXPECT_NEAR(s.amplitude[j], direct, 1e-9 * (1 + direct)) << "bin " << j;
  }
  // The SES ends at the band width: |z|² holds nothing beyond it.
  EXPECT_NEAR(double(s.size()), 3900 - 2200 + 1, 1.0);
}

// The squared envelope of a pure tone inside the flat part of the band is the constant A².
TEST(EnvelopeTest, SquaredEnvelopeOfToneIsConstant) {
  const std::vector<double> x = testing::Tone(kN, kFs, 1000.0, 1.5, 0.2);
  EnvelopeOptions o;
  o.band_low_hz = 500;
  o.band_high_hz = 1500;
  const std::vector<double> e = ComputeSquaredEnvelope(x, kFs, o);
  for (std::size_t i = 0; i < e.size(); i += 97) EXPECT_NEAR(e[i], 2.25, 1e-9);
}

// Bitwise reproducibility: same input, same output.
TEST(EnvelopeTest, RepeatedCallsAreBitwiseIdentical) {
  testing::ImpactTrain p;
  p.noise_sigma = 0.3;
  const std::vector<double> x = testing::MakeImpacts(p);
  EnvelopeOptions o;  // kurtogram band
  const EnvelopeSpectrum a = ComputeEnvelopeSpectrum(x, p.fs_hz, o);
  const EnvelopeSpectrum b = ComputeEnvelopeSpectrum(x, p.fs_hz, o);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(a.band_from_kurtogram);
  EXPECT_EQ(a.band_low_hz, b.band_low_hz);
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.amplitude[i], b.amplitude[i]) << i;
}

TEST(EnvelopeTest, ValidatesOptions) {
  EnvelopeOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.band_low_hz = 100;  // high stays 0
  EXPECT_THROW(o.Validate(), ConfigError);
  o.band_high_hz = 50;
  EXPECT_THROW(o.Validate(), ConfigError);
  o = EnvelopeOptions{};
  o.edge_fraction = 0.7;
  EXPECT_THROW(o.Validate(), ConfigError);
  o = EnvelopeOptions{};
  o.band_low_hz = 100;
  o.band_high_hz = 6000;  // above fs/2 = 5000
  const std::vector<double> x = testing::Tone(kN, kFs, 1000.0, 1.0);
  try {
    ComputeEnvelopeSpectrum(x, kFs, o);
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("band_high_hz"), std::string::npos) << e.what();
  }
  o.band_low_hz = 1000.2;
  o.band_high_hz = 1000.4;  // narrower than one 1 Hz bin
  EXPECT_THROW(ComputeEnvelopeSpectrum(x, kFs, o), ConfigError);
}

}  // namespace
}  // namespace bt::signal
