#include "fit/fit_degradation.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/robust_stats.h"
#include "fit/synthetic.h"

namespace bt::fit {
namespace {

using testing::GaussianNoise;
using testing::Linspace;

// The reference law of most tests: y = c0·exp(c1·t) over 0..1e5 s, growing e^3-fold.
constexpr double kC0 = 0.2;      // [m/s^2]
constexpr double kC1 = 3.0e-5;   // [1/s]
constexpr double kTMax = 1.0e5;  // [s]

struct Series {
  std::vector<double> t, y;
};

// y = phi + c0·exp(c1·t) + sigma·N(0, 1) at n evenly spaced times in [t_begin, t_end].
Series Exponential(std::uint64_t seed, int n, double c0, double c1, double sigma, double phi = 0.0,
                   double t_begin = 0.0, double t_end = kTMax) {
  GaussianNoise noise(seed);
  Series s;
  s.t = Linspace(t_begin, t_end, n);
  for (double t : s.t) s.y.push_back(phi + c0 * std::exp(c1 * t) + sigma * noise.Normal());
  return s;
}

const ParameterEstimate& Param(const DegradationFit& fit, const std::string& name) {
  const ParameterEstimate* p = fit.FindParameter(name);
  if (p == nullptr) throw std::runtime_error("no parameter " + name);
  return *p;
}

bool Covers(const ParameterEstimate& p, double truth) {
  return p.ci95_low <= truth && truth <= p.ci95_high;
}

template <typename F>
void ExpectConfigError(F&& mutate, const std::string& field) {
  FitOptions options;
  mutate(options);
  try {
    options.Validate();
    FAIL() << "expected ConfigError for " << field;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("FitOptions::" + field), std::string::npos) << e.what();
  }
}

TEST(FitOptionsTest, DefaultsAreValid) {
  EXPECT_NO_THROW(FitOptions{}.Validate());
  EXPECT_EQ(FitOptions{}.loss, RobustLoss::kHuber);
}

TEST(FitOptionsTest, RejectsEachBadField) {
  ExpectConfigError([](FitOptions& o) { o.zeta = 0.0; }, "zeta");
  ExpectConfigError([](FitOptions& o) { o.zeta = 1.0; }, "zeta");
  ExpectConfigError(
      [](FitOptions& o) {
        o.law = DegradationLaw::kGebraeel;
        o.zeta = 0.5;
      },
      "zeta");
  ExpectConfigError([](FitOptions& o) { o.loss_scale = 0.0; }, "loss_scale");
  ExpectConfigError([](FitOptions& o) { o.max_rate_span = 0.0; }, "max_rate_span");
  ExpectConfigError([](FitOptions& o) { o.max_rate_span = 301.0; }, "max_rate_span");
  ExpectConfigError([](FitOptions& o) { o.num_grid_starts = -1; }, "num_grid_starts");
  ExpectConfigError([](FitOptions& o) { o.max_iterations = 0; }, "max_iterations");
  ExpectConfigError([](FitOptions& o) { o.max_scale_passes = 0; }, "max_scale_passes");
  ExpectConfigError(
      [](FitOptions& o) {
        o.initial_guess = StartingPoint{-1.0, 0.0, 0.0};
      },
      "initial_guess.amplitude");
  ExpectConfigError([](FitOptions& o) { o.value_unit = ""; }, "value_unit");
  ExpectConfigError([](FitOptions& o) { o.loss = static_cast<RobustLoss>(9); }, "loss");
}

template <typename F>
void ExpectDataError(F&& call, const std::string& fragment) {
  try {
    call();
    FAIL() << "expected DataError containing '" << fragment << "'";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(FitDegradationTest, RejectsBadData) {
  const Series s = Exponential(1, 20, kC0, kC1, 0.01);
  ExpectDataError([&] { FitDegradation(s.t, {1.0, 2.0}); }, "equal lengths");
  ExpectDataError([&] { FitDegradation({0.0, 1.0, 2.0}, {1.0, 2.0, 3.0}); }, "at least 4");
  FitOptions offset;
  offset.fit_offset = true;
  ExpectDataError([&] { FitDegradation({0, 1, 2, 3}, {1, 2, 3, 4}, offset); }, "at least 5");
  auto t = s.t;
  t[7] = t[6];
  ExpectDataError([&] { FitDegradation(t, s.y); }, "strictly increasing");
  t = s.t;
  t[3] = std::numeric_limits<double>::quiet_NaN();
  ExpectDataError([&] { FitDegradation(t, s.y); }, "point 3");
  auto y = s.y;
  y[5] = std::numeric_limits<double>::infinity();
  ExpectDataError([&] { FitDegradation(s.t, y); }, "point 5");
}

// Noise-free data over t ∈ [0, 1e5] s are reproduced to rounding: the internal time scaling
// must convert back exactly.
TEST(FitDegradationTest, RecoversExactData) {
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber}) {
    FitOptions options;
    options.loss = loss;
    const Series s = Exponential(1, 40, kC0, kC1, 0.0);
    const DegradationFit fit = FitDegradation(s.t, s.y, options);
    EXPECT_EQ(fit.termination, FitTermination::kConvergence) << fit.message;
    EXPECT_NEAR(fit.amplitude, kC0, 1e-8 * kC0);
    EXPECT_NEAR(fit.rate_per_s, kC1, 1e-8 * kC1);
    EXPECT_NEAR(Evaluate(fit, 5e4), kC0 * std::exp(kC1 * 5e4), 1e-8);
    EXPECT_NEAR(fit.r_squared, 1.0, 1e-12);
  }
}

// The covariance is right if the reported 95 % intervals cover the true c0 and c1 about 95 %
// of the time: over 50 noise seeds we require 85–100 % (a binomial(50, 0.95) count falls
// below 43 with probability < 1 %), for plain least squares and for the Huber default.
TEST(FitDegradationTest, IntervalsCoverTruth) {
  constexpr int kSeeds = 50;
  constexpr double kSigma = 0.03;  // ~15 % of the initial value, 0.7 % of the final one.
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber}) {
    FitOptions options;
    options.loss = loss;
    options.value_unit = "m/s^2";
    int cover_c0 = 0, cover_c1 = 0;
    for (int seed = 0; seed < kSeeds; ++seed) {
      const Series s = Exponential(100 + seed, 60, kC0, kC1, kSigma);
      const DegradationFit fit = FitDegradation(s.t, s.y, options);
      ASSERT_TRUE(fit.usable) << BriefReport(fit);
      cover_c0 += Covers(Param(fit, "c0"), kC0);
      cover_c1 += Covers(Param(fit, "c1"), kC1);
      // The robust scale estimate of the noise is close to the true σ.
      EXPECT_NEAR(fit.noise_scale, kSigma, 0.35 * kSigma) << RobustLossName(loss);
    }
    EXPECT_GE(cover_c0, 43) << RobustLossName(loss);
    EXPECT_GE(cover_c1, 43) << RobustLossName(loss);
  }
}

// Units and names are exported as documented; ζ-derived parameters appear only with ζ set.
TEST(FitDegradationTest, NamesUnitsAndIdentifiability) {
  const Series s = Exponential(7, 50, kC0, kC1, 0.02);
  FitOptions options;
  options.value_unit = "m/s^2";
  const DegradationFit free = FitDegradation(s.t, s.y, options);
  ASSERT_TRUE(free.usable) << BriefReport(free);
  ASSERT_EQ(free.params.size(), 2u);
  EXPECT_EQ(free.params[0].name, "c0");
  EXPECT_EQ(free.params[0].unit, "m/s^2");
  EXPECT_EQ(free.params[1].name, "c1");
  EXPECT_EQ(free.params[1].unit, "1/s");
  EXPECT_EQ(free.FindParameter("A0"), nullptr);
  EXPECT_EQ(free.FindParameter("zeta"), nullptr);
  ASSERT_EQ(free.covariance.size(), 2u);
  EXPECT_DOUBLE_EQ(std::sqrt(free.covariance[1][1]), free.params[1].std_error);
  EXPECT_DOUBLE_EQ(free.covariance[0][1], free.covariance[1][0]);

  // Fixing ζ does not change the fit (ζ is not identifiable): c0, c1 are the same, and
  // A0 = c0/ζ, B = c1/ζ with standard errors scaled by 1/ζ.
  options.zeta = 0.4;
  const DegradationFit fixed = FitDegradation(s.t, s.y, options);
  ASSERT_TRUE(fixed.usable);
  EXPECT_DOUBLE_EQ(fixed.amplitude, free.amplitude);
  EXPECT_DOUBLE_EQ(fixed.rate_per_s, free.rate_per_s);
  EXPECT_EQ(Param(fixed, "zeta").kind, ParameterEstimate::Kind::kFixed);
  EXPECT_EQ(Param(fixed, "zeta").std_error, 0.0);
  EXPECT_DOUBLE_EQ(Param(fixed, "A0").value, free.amplitude / 0.4);
  EXPECT_DOUBLE_EQ(Param(fixed, "A0").std_error, free.params[0].std_error / 0.4);
  EXPECT_DOUBLE_EQ(Param(fixed, "B").value, free.rate_per_s / 0.4);
  EXPECT_DOUBLE_EQ(Param(fixed, "B").std_error, free.params[1].std_error / 0.4);
  EXPECT_EQ(Param(fixed, "B").unit, "1/s");
  EXPECT_EQ(fixed.covariance.size(), 2u);  // Only the fitted c0, c1.
}

// The pointwise band is the delta method: at t = 0 the curve is c0 alone, so the band is
// c0 ± t(0.975, n − 2)·se(c0); elsewhere it contains the fitted curve.
TEST(FitDegradationTest, ConfidenceBandIsDeltaMethod) {
  const Series s = Exponential(8, 50, kC0, kC1, 0.02);
  const DegradationFit fit = FitDegradation(s.t, s.y);
  ASSERT_TRUE(fit.usable);
  const auto [lo, hi] = ConfidenceBand(fit, 0.0);
  const double half = bt::StudentT975(48) * fit.params[0].std_error;
  EXPECT_NEAR(lo, fit.amplitude - half, 1e-12);
  EXPECT_NEAR(hi, fit.amplitude + half, 1e-12);
  EXPECT_NEAR(lo, fit.params[0].ci95_low, 1e-12);
  for (double t : {2e4, 6e4, 1e5}) {
    const auto [l, h] = ConfidenceBand(fit, t);
    EXPECT_LT(l, Evaluate(fit, t));
    EXPECT_GT(h, Evaluate(fit, t));
  }
}

// 10 % gross outliers (every tenth point raised by 3·max y, like impact spikes): the Huber
// default (and the other robust losses) recover c1 within 10 % while least squares does not.
TEST(FitDegradationTest, RobustLossResistsGrossOutliers) {
  Series s = Exponential(21, 100, kC0, kC1, 0.02);
  const double y_max = kC0 * std::exp(kC1 * kTMax);
  for (std::size_t i = 5; i < s.y.size(); i += 10) s.y[i] += 3.0 * y_max;
  for (RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy, RobustLoss::kSoftL1}) {
    FitOptions options;
    options.loss = loss;
    const DegradationFit fit = FitDegradation(s.t, s.y, options);
    ASSERT_TRUE(fit.usable) << BriefReport(fit);
    EXPECT_NEAR(fit.rate_per_s, kC1, 0.1 * kC1) << RobustLossName(loss);
    EXPECT_GE(fit.num_downweighted, 10) << RobustLossName(loss);  // At least the outliers.
  }
  FitOptions plain;
  plain.loss = RobustLoss::kNone;
  const DegradationFit ls = FitDegradation(s.t, s.y, plain);
  EXPECT_GT(std::abs(ls.rate_per_s - kC1), 0.1 * kC1) << BriefReport(ls);
}

// Far-off starting points do not matter: with a guess 1e6 times too large and decaying instead
// of growing, the global search still finds the truth; the local solver alone also recovers it
// from a guess with the rate 3 times too small.
TEST(FitDegradationTest, ConvergesFromBadInitialGuess) {
  const Series s = Exponential(31, 60, kC0, kC1, 0.02);
  FitOptions options;
  options.initial_guess = StartingPoint{1e6 * kC0, -1e-3, 0.0};
  const DegradationFit fit = FitDegradation(s.t, s.y, options);
  ASSERT_TRUE(fit.usable) << BriefReport(fit);
  EXPECT_TRUE(Covers(Param(fit, "c1"), kC1)) << BriefReport(fit);
  EXPECT_TRUE(Covers(Param(fit, "c0"), kC0)) << BriefReport(fit);

  FitOptions local;
  local.global_search = false;
  local.initial_guess = StartingPoint{5 * kC0, kC1 / 3, 0.0};
  const DegradationFit local_fit = FitDegradation(s.t, s.y, local);
  ASSERT_TRUE(local_fit.usable) << BriefReport(local_fit);
  // The same minimum: the robust scale is iterated to 1e-3 relative, which moves the Huber
  // solution by a small fraction of its standard error.
  EXPECT_NEAR(local_fit.rate_per_s, fit.rate_per_s, 0.01 * fit.params[1].std_error);
}

// "Any data": steep growth (e^20 over the record), decay, and a record that starts late
// (t from 5e4 to 1e5 s, where c0 is an extrapolation to t = 0) are all recovered.
TEST(FitDegradationTest, ConvergesAcrossRegimes) {
  struct Case {
    double c0, c1, sigma, t_begin;
  };
  for (const Case& c :
       {Case{1e-6, 2e-4, 1e-4, 0.0}, Case{5.0, -2e-5, 0.05, 0.0}, Case{kC0, kC1, 0.02, 5e4}}) {
    const Series s = Exponential(41, 80, c.c0, c.c1, c.sigma, 0.0, c.t_begin);
    const DegradationFit fit = FitDegradation(s.t, s.y);
    ASSERT_TRUE(fit.usable) << BriefReport(fit);
    EXPECT_TRUE(Covers(Param(fit, "c1"), c.c1)) << BriefReport(fit);
    EXPECT_NEAR(fit.rate_per_s, c.c1, 0.1 * std::abs(c.c1)) << BriefReport(fit);
  }
}

// With the offset on, y = φ + c0·exp(c1·t) is recovered with φ inside its interval.
TEST(FitDegradationTest, RecoversOffset) {
  constexpr double kPhi = 1.5;
  const Series s = Exponential(51, 120, kC0, kC1, 0.02, kPhi);
  FitOptions options;
  options.fit_offset = true;
  const DegradationFit fit = FitDegradation(s.t, s.y, options);
  ASSERT_TRUE(fit.usable) << BriefReport(fit);
  ASSERT_EQ(fit.num_fitted, 3);
  EXPECT_EQ(fit.params[2].name, "phi");
  EXPECT_TRUE(Covers(Param(fit, "phi"), kPhi)) << BriefReport(fit);
  EXPECT_TRUE(Covers(Param(fit, "c1"), kC1)) << BriefReport(fit);
  EXPECT_TRUE(Covers(Param(fit, "c0"), kC0)) << BriefReport(fit);
}

// Gebraeel form h = φ + θ·exp(β·t + ε − σ²/2), ε ~ N(0, σ²): φ, θ, β recovered inside their
// intervals in most of 20 seeds (>= 16, the binomial(20, 0.95) 1 % point), and σ² within
// three of its standard errors in every seed.
TEST(FitDegradationTest, RecoversGebraeelForm) {
  constexpr double kPhi = 0.5, kTheta = 0.05, kBeta = 4e-5, kSigma = 0.1;
  FitOptions options;
  options.law = DegradationLaw::kGebraeel;
  int cover_phi = 0, cover_theta = 0, cover_beta = 0;
  constexpr int kSeeds = 20;
  for (int seed = 0; seed < kSeeds; ++seed) {
    GaussianNoise noise(700 + seed);
    Series s;
    s.t = Linspace(0.0, kTMax, 150);
    for (double t : s.t) {
      const double eps = kSigma * noise.Normal();
      s.y.push_back(kPhi + kTheta * std::exp(kBeta * t + eps - kSigma * kSigma / 2));
    }
    const DegradationFit fit = FitDegradation(s.t, s.y, options);
    ASSERT_TRUE(fit.usable) << BriefReport(fit);
    ASSERT_EQ(fit.params[0].name, "theta");
    ASSERT_EQ(fit.params[1].name, "beta");
    cover_phi += Covers(Param(fit, "phi"), kPhi);
    cover_theta += Covers(Param(fit, "theta"), kTheta);
    cover_beta += Covers(Param(fit, "beta"), kBeta);
    const ParameterEstimate& s2 = Param(fit, "sigma2");
    EXPECT_EQ(s2.kind, ParameterEstimate::Kind::kNoise);
    EXPECT_NEAR(s2.value, kSigma * kSigma, 3 * s2.std_error) << BriefReport(fit);
  }
  EXPECT_GE(cover_phi, 16);
  EXPECT_GE(cover_theta, 16);
  EXPECT_GE(cover_beta, 16);
}

// An iteration budget too small to converge gives a result with usable = false and the
// solver's termination, not an exception.
TEST(FitDegradationTest, NonConvergenceIsReportedNotThrown) {
  const Series s = Exponential(61, 60, kC0, kC1, 0.02);
  FitOptions options;
  options.global_search = false;
  options.max_iterations = 1;
  options.initial_guess = StartingPoint{100 * kC0, -kC1, 0.0};
  DegradationFit fit;
  ASSERT_NO_THROW(fit = FitDegradation(s.t, s.y, options));
  EXPECT_FALSE(fit.usable);
  EXPECT_NE(fit.termination, FitTermination::kConvergence);
  EXPECT_NE(BriefReport(fit).find("NOT usable"), std::string::npos);
}

}  // namespace
}  // namespace bt::fit

namespace bt::fit {
namespace {

// GrowthLawOptions: a decaying curve, and pure noise around a constant, are fitted (usable with
// the plain options) but never accepted as degradation laws; a growing law still is.
TEST(FitDegradationTest, GrowthLawAcceptanceRefusesDecayAndNoise) {
  const Series decay = Exponential(43, 80, 5.0, -2e-5, 0.05);
  ASSERT_TRUE(FitDegradation(decay.t, decay.y).usable);
  const DegradationFit refused = FitDegradation(decay.t, decay.y, GrowthLawOptions());
  EXPECT_FALSE(refused.usable);
  EXPECT_NE(refused.message.find("not positive"), std::string::npos) << refused.message;

  const Series noise = Exponential(44, 80, 1.0, 0.0, 0.2);  // Constant plus noise.
  const DegradationFit flat = FitDegradation(noise.t, noise.y, GrowthLawOptions());
  EXPECT_FALSE(flat.usable) << BriefReport(flat);
  if (flat.rate_per_s > 0) {  // Then it must be the R² floor that refused it.
    EXPECT_LT(flat.r_squared, kMinDegradationRSquared);
    EXPECT_NE(flat.message.find("R^2"), std::string::npos) << flat.message;
  }

  const Series grow = Exponential(45, 80, kC0, kC1, 0.02);
  const DegradationFit accepted = FitDegradation(grow.t, grow.y, GrowthLawOptions());
  EXPECT_TRUE(accepted.usable) << BriefReport(accepted);
  EXPECT_GE(accepted.r_squared, kMinDegradationRSquared);
}

TEST(FitOptionsTest, RSquaredFloorMustBeAtMostOne) {
  ExpectConfigError([](FitOptions& o) { o.min_r_squared = 1.5; }, "min_r_squared");
  ExpectConfigError([](FitOptions& o) { o.min_r_squared = std::nan(""); }, "min_r_squared");
  EXPECT_NO_THROW(GrowthLawOptions().Validate());
}

}  // namespace
}  // namespace bt::fit
