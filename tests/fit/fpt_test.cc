#include "fit/fpt.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"
#include "fit/synthetic.h"

namespace bt::fit {
namespace {

using testing::GaussianNoise;

// Gaussian noise around `level` with standard deviation `sigma`.
std::vector<double> Stationary(std::uint64_t seed, int n, double level, double sigma) {
  GaussianNoise noise(seed);
  std::vector<double> hi(n);
  for (auto& v : hi) v = level + sigma * noise.Normal();
  return hi;
}

template <typename F>
void ExpectConfigError(F&& mutate, const std::string& field) {
  FptOptions options;
  mutate(options);
  try {
    options.Validate();
    FAIL() << "expected ConfigError for " << field;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("FptOptions::" + field), std::string::npos) << e.what();
  }
}

TEST(FptOptionsTest, DefaultsAreValid) { EXPECT_NO_THROW(FptOptions{}.Validate()); }

TEST(FptOptionsTest, RejectsEachBadField) {
  ExpectConfigError([](FptOptions& o) { o.sigma_multiplier = -1; }, "sigma_multiplier");
  ExpectConfigError([](FptOptions& o) { o.sigma_multiplier = NAN; }, "sigma_multiplier");
  ExpectConfigError([](FptOptions& o) { o.min_healthy_points = 1; }, "min_healthy_points");
  ExpectConfigError([](FptOptions& o) { o.initial_run_length = 0; }, "initial_run_length");
  ExpectConfigError([](FptOptions& o) { o.required_alarms = 0; }, "required_alarms");
  ExpectConfigError([](FptOptions& o) { o.baseline_points = 1; }, "baseline_points");
  ExpectConfigError([](FptOptions& o) { o.consecutive_points = 0; }, "consecutive_points");
  ExpectConfigError([](FptOptions& o) { o.rule = static_cast<FptRule>(7); }, "rule");
}

// Too few points for either rule, and non-finite values, are data errors naming the problem.
TEST(DetectFptTest, RejectsBadInput) {
  FptOptions adaptive;  // Needs min_healthy_points + 1 = 11 points.
  try {
    DetectFpt(std::vector<double>(10, 1.0), adaptive);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("needs at least 11"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(DetectFpt(std::vector<double>(11, 1.0), adaptive));
  FptOptions fixed;
  fixed.rule = FptRule::kFixedBaseline;  // Needs 50 + 3 points.
  EXPECT_THROW(DetectFpt(std::vector<double>(52, 1.0), fixed), DataError);
  EXPECT_NO_THROW(DetectFpt(std::vector<double>(53, 1.0), fixed));

  std::vector<double> hi(40, 1.0);
  hi[17] = std::numeric_limits<double>::quiet_NaN();
  try {
    DetectFpt(hi, adaptive);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("value 17"), std::string::npos) << e.what();
  }
  hi[17] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(DetectFpt(hi, adaptive), DataError);
}

// A constant series has σ = 0 and never alarms; the smallest rise above the constant does,
// at the first raised point, under both rules.
TEST(DetectFptTest, FlatSeries) {
  std::vector<double> hi(100, 0.1);  // 0.1 is not exact in binary: a rounded mean would drift.
  for (FptRule rule : {FptRule::kAdaptive3Sigma, FptRule::kFixedBaseline}) {
    FptOptions options;
    options.rule = rule;
    const FptResult flat = DetectFpt(hi, options);
    EXPECT_FALSE(flat.found) << FptRuleName(rule);
    EXPECT_EQ(flat.healthy_std, 0.0);
    EXPECT_EQ(flat.healthy_mean, 0.1);
    EXPECT_EQ(flat.alarms, 0);
    EXPECT_EQ(flat.rule, FptRuleName(rule));
  }
  std::vector<double> step = hi;
  for (int i = 70; i < 100; ++i) step[i] = 0.1 + 1e-9;
  for (FptRule rule : {FptRule::kAdaptive3Sigma, FptRule::kFixedBaseline}) {
    FptOptions options;
    options.rule = rule;
    const FptResult r = DetectFpt(step, options);
    ASSERT_TRUE(r.found) << FptRuleName(rule);
    EXPECT_EQ(r.index, 70u) << FptRuleName(rule);
    EXPECT_EQ(r.healthy_std, 0.0);
    EXPECT_EQ(r.threshold, 0.1);
  }
}

// A jump of 20σ at index 120 is found at 120 by both rules, with μ and σ of the healthy part.
TEST(DetectFptTest, StepChangeFoundAtChangePoint) {
  constexpr int kChange = 120;
  constexpr double kSigma = 0.05;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    std::vector<double> hi = Stationary(seed, 200, 1.0, kSigma);
    for (int i = kChange; i < 200; ++i) hi[i] += 20 * kSigma;
    for (FptRule rule : {FptRule::kAdaptive3Sigma, FptRule::kFixedBaseline}) {
      FptOptions options;
      options.rule = rule;
      const FptResult r = DetectFpt(hi, options);
      ASSERT_TRUE(r.found) << FptRuleName(rule) << " seed " << seed;
      EXPECT_EQ(r.index, static_cast<std::size_t>(kChange)) << FptRuleName(rule);
      // μ and σ come from healthy points only: within a few standard errors of the truth.
      EXPECT_NEAR(r.healthy_mean, 1.0, 4 * kSigma / std::sqrt(50.0));
      EXPECT_NEAR(r.healthy_std, kSigma, 0.3 * kSigma);
      EXPECT_DOUBLE_EQ(r.threshold, r.healthy_mean + 3 * r.healthy_std);
    }
  }
}

// A ramp of slope 0.05 (σ = 0.05 noise) starting at 150 crosses μ + 3σ about 3 points later;
// the adaptive rule must find it at or after the change and within a few points of the crossing.
TEST(DetectFptTest, RampFoundShortlyAfterOnset) {
  constexpr int kOnset = 150;
  constexpr double kSigma = 0.05, kSlope = 0.05;
  const int crossing = kOnset + static_cast<int>(std::ceil(3 * kSigma / kSlope));
  for (std::uint64_t seed = 11; seed <= 20; ++seed) {
    std::vector<double> hi = Stationary(seed, 260, 1.0, kSigma);
    for (int i = kOnset; i < 260; ++i) hi[i] += kSlope * (i - kOnset);
    const FptResult r = DetectFpt(hi);
    ASSERT_TRUE(r.found) << "seed " << seed;
    EXPECT_GE(static_cast<int>(r.index), kOnset) << "seed " << seed;
    EXPECT_LE(static_cast<int>(r.index), crossing + 5) << "seed " << seed;
  }
}

// The adaptive rule's growing run length: a lone spike raises one alarm and l, but does not
// persist, so the FPT is the later step; with required_alarms = 1 the spike itself is taken.
// Thresholds by hand (sample σ of the points before i): at 30, 1.05 + 3·0.051 = 1.20 < 5; at
// 31, 3.31 > 1.1; at 80, 81, 82 they are 2.43, 2.78, 3.06, all < 4.
TEST(DetectFptTest, LoneSpikeDoesNotPersist) {
  std::vector<double> hi(120);
  for (int i = 0; i < 120; ++i) hi[i] = i % 2 == 0 ? 1.0 : 1.1;
  hi[30] = 5.0;
  for (int i = 80; i < 120; ++i) hi[i] = 4.0;
  const FptResult r = DetectFpt(hi);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.index, 80u);
  EXPECT_EQ(r.alarms, 4);  // The spike, then three confirming alarms at 80, 81, 82.
  FptOptions first_alarm;
  first_alarm.required_alarms = 1;
  const FptResult r1 = DetectFpt(hi, first_alarm);
  ASSERT_TRUE(r1.found);
  EXPECT_EQ(r1.index, 30u);
  EXPECT_EQ(r1.alarms, 1);
}

// On stationary Gaussian noise, the default adaptive rule needs at least five successive
// exceedances of a 3σ band (probability ~0.00135 each), so false FPTs are essentially
// impossible; we allow 1 % over 300 series.
TEST(DetectFptTest, AdaptiveRuleRarelyFiresOnStationaryNoise) {
  int false_fpts = 0;
  constexpr int kSeries = 300;
  for (int s = 0; s < kSeries; ++s) {
    if (DetectFpt(Stationary(1000 + s, 300, 1.0, 0.05)).found) ++false_fpts;
  }
  EXPECT_LE(false_fpts, kSeries / 100);
}

// The fixed rule with k = 1 and m = 3 fires on noise at the Gaussian tail rate: each of the
// 150 checked points exceeds μ + 3σ with probability p ≈ 1 − Φ(3) = 0.00135, so a series
// alarms with probability 1 − (1 − p)^150 ≈ 0.18 (a little more, as μ and σ are estimated
// from N = 100 points). Over 400 series the rate must lie in [0.08, 0.35].
TEST(DetectFptTest, FixedRuleFalseAlarmRateMatchesGaussianTail) {
  FptOptions options;
  options.rule = FptRule::kFixedBaseline;
  options.baseline_points = 100;
  options.consecutive_points = 1;
  int alarms = 0;
  constexpr int kSeries = 400;
  for (int s = 0; s < kSeries; ++s) {
    if (DetectFpt(Stationary(5000 + s, 250, 2.0, 0.3), options).found) ++alarms;
  }
  const double rate = static_cast<double>(alarms) / kSeries;
  EXPECT_GE(rate, 0.08);
  EXPECT_LE(rate, 0.35);
  // With k = 3 consecutive points the rate falls to ~150·p³ ≈ 4e-7: none expected.
  options.consecutive_points = 3;
  int persistent = 0;
  for (int s = 0; s < kSeries; ++s) {
    if (DetectFpt(Stationary(5000 + s, 250, 2.0, 0.3), options).found) ++persistent;
  }
  EXPECT_LE(persistent, kSeries / 100);
}

}  // namespace
}  // namespace bt::fit

namespace bt::fit {
namespace {

// A plateau of 8 points 1 unit above the noise (σ = 0.05), back to healthy, then a real onset:
// without the persistence check the blip is the FPT; with it the blip is counted as a
// transient and the FPT is the real onset (both rules).
TEST(DetectFptTest, PersistenceRejectsABlipAndKeepsTheRealOnset) {
  std::vector<double> hi = Stationary(5, 200, 1.0, 0.05);
  for (int i = 40; i < 48; ++i) hi[i] += 1.0;
  for (int i = 150; i < 200; ++i) hi[i] += 1.0 + 0.02 * (i - 150);
  for (FptRule rule : {FptRule::kAdaptive3Sigma, FptRule::kFixedBaseline}) {
    FptOptions plain;
    plain.rule = rule;
    plain.baseline_points = 30;
    const FptResult blip = DetectFpt(hi, plain);
    ASSERT_TRUE(blip.found) << FptRuleName(rule);
    EXPECT_EQ(blip.index, 40u) << FptRuleName(rule);
    FptOptions persistent = PersistentFptOptions();
    persistent.rule = rule;
    persistent.baseline_points = 30;
    const FptResult onset = DetectFpt(hi, persistent);
    ASSERT_TRUE(onset.found) << FptRuleName(rule);
    EXPECT_EQ(onset.index, 150u) << FptRuleName(rule);
    EXPECT_GE(onset.transients, 1) << FptRuleName(rule);
  }
}

TEST(FptOptionsTest, PersistenceFractionMustBeAFraction) {
  ExpectConfigError([](FptOptions& o) { o.min_persistence_fraction = -0.1; },
                    "min_persistence_fraction");
  ExpectConfigError([](FptOptions& o) { o.min_persistence_fraction = 1.5; },
                    "min_persistence_fraction");
  EXPECT_NO_THROW(PersistentFptOptions().Validate());
}

}  // namespace
}  // namespace bt::fit
