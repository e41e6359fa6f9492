#include "signal/spectrum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "common/error.h"
#include "synthetic.h"

namespace bt::signal {
namespace {

constexpr double kFs = 1000.0;
constexpr std::size_t kN = 1000;  // 1 Hz bins

class SpectrumWindowTest : public ::testing::TestWithParam<Window> {};

// A sine of amplitude A on a bin reads A at that bin, for both windows.
TEST_P(SpectrumWindowTest, OnBinAmplitudeIsCalibrated) {
  const std::vector<double> x = testing::Tone(kN, kFs, 50.0, 3.0, 0.7);
  const AmplitudeSpectrum s = ComputeAmplitudeSpectrum(x, kFs, GetParam());
  ASSERT_EQ(s.size(), kN / 2 + 1);
  EXPECT_DOUBLE_EQ(s.resolution_hz, 1.0);
  EXPECT_NEAR(s.amplitude[50], 3.0, 1e-10);
  EXPECT_NEAR(s.frequency_hz[50], 50.0, 1e-12);
}

// A DC offset c reads c at bin 0 (one-sided factor 1 there), with the rectangular window.
TEST(SpectrumTest, DcIsNotDoubled) {
  const std::vector<double> x(kN, 0.25);
  const AmplitudeSpectrum s = ComputeAmplitudeSpectrum(x, kFs, Window::kRectangular);
  EXPECT_NEAR(s.amplitude[0], 0.25, 1e-12);
}

// Sub-bin bias on a noiseless tone at fractional bins: the error of the interpolated
// frequency must stay below 0.05 bins (the brief's bound), and the scalloping-corrected
// amplitude within 1% for both windows (the calibration spec of FindPeak). The tone sits
// mid-spectrum, 500 bins from its negative-frequency image, whose leakage into the peak is
// then below 1/(500π) ≈ 0.06% for the rectangular window; the rest of the amplitude error
// comes from the residual δ error through the slope of the window's main lobe.
TEST_P(SpectrumWindowTest, SubBinBiasBelowFiveHundredthsOfABin) {
  const Window w = GetParam();
  for (double frac : {0.0, 0.1, 0.25, 0.37, 0.5, 0.63, 0.8, 0.95}) {
    const double f = 250.0 + frac;  // 1 Hz bins: offset in bins = frac
    const std::vector<double> x = testing::Tone(kN, kFs, f, 2.0, 0.4);
    const AmplitudeSpectrum s = ComputeAmplitudeSpectrum(x, kFs, w);
    const SpectralPeak p = FindPeak(s, 250.5, 3.0);
    ASSERT_TRUE(p.found);
    EXPECT_LT(std::fabs(p.frequency_hz - f) / s.resolution_hz, 0.05)
        << WindowName(w) << " frac " << frac << " got " << p.frequency_hz;
    EXPECT_NEAR(p.amplitude, 2.0, 0.02) << WindowName(w) << " frac " << frac;
  }
}

INSTANTIATE_TEST_SUITE_P(Windows, SpectrumWindowTest,
                         ::testing::Values(Window::kRectangular, Window::kHann),
                         [](const auto& info) { return std::string(WindowName(info.param)); });

// The noise floor of white noise: with the Hann window a bin's complex value has
// E|X|² = σ²·Σw² = σ²·3N/8, so |X| is Rayleigh with scale sqrt(3N/16)·σ and median
// scale·sqrt(2 ln 2); amplitude = 2|X|/(N/2). ±10% covers the median's sampling error over
// ~600 bins (about 3%).
TEST(SpectrumTest, NoiseFloorOfWhiteNoiseMatchesRayleighMedian) {
  const std::size_t n = 1 << 14;
  const double sigma = 0.5, fs = 16384.0;
  std::vector<double> x = testing::WhiteNoise(n, sigma, 7);
  const std::vector<double> tone = testing::Tone(n, fs, 4000.0, 0.2);
  for (std::size_t i = 0; i < n; ++i) x[i] += tone[i];
  const AmplitudeSpectrum s = ComputeAmplitudeSpectrum(x, fs, Window::kHann);
  PeakOptions po;
  po.noise_half_width_hz = 300.0;
  const SpectralPeak p = FindPeak(s, 4000.0, 5.0, po);
  ASSERT_TRUE(p.found);
  const double scale = std::sqrt(3.0 * double(n) / 16.0) * sigma;
  const double expected_floor = 2.0 * scale * std::sqrt(2.0 * std::log(2.0)) / (0.5 * double(n));
  EXPECT_NEAR(p.noise_floor, expected_floor, 0.1 * expected_floor);
  EXPECT_NEAR(p.amplitude, 0.2, 0.02);  // the tone's own bin also carries noise
  EXPECT_NEAR(p.snr, p.bin_amplitude / p.noise_floor, 1e-12);
  EXPECT_GT(p.snr, 10.0);
}

TEST(SpectrumTest, WindowOutsideSpectrumIsNotFound) {
  const std::vector<double> x = testing::Tone(kN, kFs, 50.0, 1.0);
  const AmplitudeSpectrum s = ComputeAmplitudeSpectrum(x, kFs);
  const SpectralPeak p = FindPeak(s, 900.0, 5.0);
  EXPECT_FALSE(p.found);
  EXPECT_TRUE(std::isnan(p.frequency_hz));
}

TEST(SpectrumTest, RejectsBadInput) {
  const std::vector<double> x = testing::Tone(kN, kFs, 50.0, 1.0);
  EXPECT_THROW(ComputeAmplitudeSpectrum(x, 0.0), ConfigError);
  EXPECT_THROW(ComputeAmplitudeSpectrum({}, kFs), DataError);
  PeakOptions po;
  po.noise_exclude_bins = 0;
  EXPECT_THROW(FindPeak(ComputeAmplitudeSpectrum(x, kFs), 50.0, 2.0, po), ConfigError);
}

}  // namespace
}  // namespace bt::signal
