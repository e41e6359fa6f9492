#include "signal/time_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "common/error.h"
#include "synthetic.h"

namespace bt::signal {
namespace {

// ±1 square wave: every |x| = 1, so all moments are 1 and every ratio is 1.
TEST(TimeStatsTest, SquareWave) {
  std::vector<double> x(1000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = (i / 10) % 2 == 0 ? 1.0 : -1.0;
  const TimeStats s = ComputeTimeStats(x);
  EXPECT_NEAR(s.mean, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.rms, 1.0);
  EXPECT_DOUBLE_EQ(s.peak, 1.0);
  EXPECT_DOUBLE_EQ(s.peak_to_peak, 2.0);
  EXPECT_DOUBLE_EQ(s.crest_factor, 1.0);
  EXPECT_NEAR(s.kurtosis, 1.0, 1e-14);
  EXPECT_NEAR(s.skewness, 0.0, 1e-14);
  EXPECT_DOUBLE_EQ(s.shape_factor, 1.0);
  EXPECT_DOUBLE_EQ(s.impulse_factor, 1.0);
  EXPECT_DOUBLE_EQ(s.margin_factor, 1.0);
}

// A sine over whole periods: E[sin²] = 1/2, E[sin⁴] = 3/8 hold exactly for the samples;
// E|sin| = 2/π and E sqrt|sin| = Γ(3/4) / (√π·Γ(5/4)) hold for the continuous sine, and the
// sampled means (4000 samples per period, the peak sampled exactly) differ from them by the
// quadrature error at the kinks of |sin| (~(2π/4000)² ≈ 2.5e-6 relative) and at the
// square-root cusps of sqrt|sin| (~(2π/4000)^1.5 ≈ 6e-5 relative); tolerances follow.
TEST(TimeStatsTest, SineOverWholePeriods) {
  const double a = 2.5;
  const std::vector<double> x = testing::Tone(40000, 40000.0, 10.0, a, 0.0);
  const TimeStats s = ComputeTimeStats(x);
  EXPECT_NEAR(s.rms, a / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.crest_factor, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.kurtosis, 1.5, 1e-12);
  EXPECT_NEAR(s.skewness, 0.0, 1e-12);
  EXPECT_NEAR(s.shape_factor, std::numbers::pi / (2 * std::sqrt(2.0)), 1e-5);
  EXPECT_NEAR(s.impulse_factor, std::numbers::pi / 2, 1e-5);
  const double mean_sqrt = std::tgamma(0.75) / (std::sqrt(std::numbers::pi) * std::tgamma(1.25));
  EXPECT_NEAR(s.margin_factor, 1.0 / (mean_sqrt * mean_sqrt), 2e-4);
}

// Pearson kurtosis of Gaussian samples is 3; its standard error for 1e6 samples is
// sqrt(24/1e6) ≈ 0.005, so ±0.02 is four standard errors.
TEST(TimeStatsTest, GaussianKurtosisIsThree) {
  const std::vector<double> x = testing::WhiteNoise(1'000'000, 2.0, 42);
  const TimeStats s = ComputeTimeStats(x);
  EXPECT_NEAR(s.kurtosis, 3.0, 0.02);
  EXPECT_NEAR(s.skewness, 0.0, 0.01);  // standard error sqrt(6/1e6) ≈ 0.0025
  EXPECT_NEAR(s.std_dev, 2.0, 0.01);
}

// The two-pass moments do not lose the signal under a large offset (a one-pass
// E[x²] − E[x]² would cancel catastrophically here).
TEST(TimeStatsTest, LargeOffsetDoesNotDestroyMoments) {
  std::vector<double> x = testing::Tone(4000, 4000.0, 10.0, 1.0);
  for (double& v : x) v += 1e8;
  const TimeStats s = ComputeTimeStats(x);
  EXPECT_NEAR(s.std_dev, 1.0 / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(s.kurtosis, 1.5, 1e-5);
}

// Skewness sign: a signal with rare large positive values is right-skewed.
TEST(TimeStatsTest, SkewnessOfTwoPointDistribution) {
  // Values 0 (prob 3/4) and 1 (prob 1/4): Bernoulli skewness (1 − 2p)/sqrt(p(1 − p)),
  // Pearson kurtosis (1 − 3p(1 − p)) / (p(1 − p)) with p = 1/4.
  std::vector<double> x(400, 0.0);
  for (std::size_t i = 0; i < x.size(); i += 4) x[i] = 1.0;
  const TimeStats s = ComputeTimeStats(x);
  const double p = 0.25;
  EXPECT_NEAR(s.skewness, (1 - 2 * p) / std::sqrt(p * (1 - p)), 1e-12);
  EXPECT_NEAR(s.kurtosis, (1 - 3 * p * (1 - p)) / (p * (1 - p)), 1e-12);
}

TEST(TimeStatsTest, ConstantSignalHasUndefinedShapeMoments) {
  const std::vector<double> x(10, 3.0);
  const TimeStats s = ComputeTimeStats(x);
  EXPECT_DOUBLE_EQ(s.rms, 3.0);
  EXPECT_TRUE(std::isnan(s.kurtosis));
  EXPECT_TRUE(std::isnan(s.skewness));
}

TEST(TimeStatsTest, RejectsEmptyAndNonFinite) {
  EXPECT_THROW(ComputeTimeStats({}), DataError);
  const std::vector<double> x = {1.0, std::nan(""), 2.0};
  try {
    ComputeTimeStats(x);
    FAIL() << "no exception";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bt::signal
