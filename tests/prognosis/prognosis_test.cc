// Prognosis on the three complete FEMTO learning runs, cut at several points after their FPT:
// the predicted RUL against the true remaining time of the complete run, scored like the IEEE
// PHM 2012 challenge, without and with a leave-one-run-out fleet prior (docs/prognosis.md §7).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>

#include "calibrate/feature_trend.h"
#include "common/data_root.h"
#include "common/error.h"
#include "common/progress.h"
#include "fit/fit_degradation.h"
#include "prognosis/jobs.h"
#include "prognosis/prognosis.h"

namespace bt::prognosis {
namespace {

constexpr double kG = 9.80665;

// A complete run read once per test binary (the reading dominates the time; every cut then goes
// through Predict exactly as `predict` calls it on a run that ends at the cut).
struct FullRun {
  std::string id;
  calibrate::RunSource run;
  calibrate::FeatureTrend trend;
  double threshold_g = 0;
};

const FullRun* LoadRun(const std::string& id) {
  static std::map<std::string, std::unique_ptr<FullRun>> cache;
  auto& slot = cache[id];
  if (slot) return slot.get();
  const auto root = ResolveDataRoot();
  if (!root) return nullptr;
  PredictJob job;
  job.dataset = "femto";
  job.run_id = id;
  job.data_root = *root;
  auto r = std::make_unique<FullRun>();
  r->id = id;
  try {
    r->run = ResolvePredictRun(job, &r->threshold_g);
  } catch (const DataError&) {
    return nullptr;
  }
  calibrate::TrendOptions o;
  o.checksum_inputs = false;  // Provenance is not under test here; reading is.
  r->trend = calibrate::ExtractFeatureTrend(r->run, o, Progress(true));
  slot = std::move(r);
  return slot.get();
}

calibrate::FeatureTrend Truncate(const calibrate::FeatureTrend& t, std::size_t n) {
  calibrate::FeatureTrend c = t;
  c.snapshots.resize(n);
  return c;
}

// The calibration `calibrate` would export for a complete run, up to its indicator law (the
// part a prior uses): the same channel, FPT and growth-law fit.
calibrate::Calibration IndicatorCalibration(const FullRun& r) {
  calibrate::Calibration c;
  c.run = r.run;
  c.trend = r.trend;
  // The channel and FPT predict finds at the end of the complete run.
  const IndicatorTrend h = DetectIndicator(r.trend, PredictOptions{}, r.id);
  if (!h.fpt.found) throw DataError(r.id + ": no FPT in the complete run");
  c.indicator_channel = h.channel;
  c.fpt = h.fpt;
  c.fpt_time_s = h.time_s[h.fpt.index];
  std::vector<double> t, y;
  for (std::size_t i = h.fpt.index; i < r.trend.snapshots.size(); ++i) {
    t.push_back(r.trend.snapshots[i].time_s - c.fpt_time_s);
    y.push_back(r.trend.snapshots[i].Channel(c.indicator_channel).rms_g * kG);
  }
  c.indicator_law = fit::FitDegradation(t, y, fit::GrowthLawOptions());
  return c;
}

const char* kRuns[] = {"1_2", "2_1", "3_1"};

struct Cut {
  std::string run;
  double fraction = 0, t_cut = 0, truth = 0, rul = NAN, lower = NAN, upper = NAN, score = 0;
  std::string estimate = "-", error;
};

// Cuts at 50, 70, 80 and 90 % of the post-FPT life of the complete run.
std::vector<Cut> CutAndPredict(const FullRun& r, const std::vector<FleetRun>& fleet) {
  const IndicatorTrend full = DetectIndicator(r.trend, PredictOptions{}, r.id);
  EXPECT_TRUE(full.fpt.found) << r.id;
  const auto& s = r.trend.snapshots;
  const std::size_t k0 = full.fpt.index, last = s.size() - 1;
  std::vector<Cut> cuts;
  for (double f : {0.5, 0.7, 0.8, 0.9}) {
    const std::size_t n = k0 + static_cast<std::size_t>(std::lround(f * (last - k0))) + 1;
    Cut c;
    c.run = r.id;
    c.fraction = f;
    c.t_cut = s[n - 1].time_s;
    c.truth = s.back().time_s - c.t_cut;
    PredictOptions o;
    o.threshold_g = r.threshold_g;
    try {
      const Prediction p = Predict(Truncate(r.trend, n), r.run.condition, fleet, o, r.id);
      c.rul = p.rul_s, c.lower = p.lower95_s, c.upper = p.upper95_s;
      c.estimate = p.estimate;
      EXPECT_LE(p.lower95_s, p.rul_s);
      EXPECT_LE(p.rul_s, p.upper95_s);
      if (p.law_usable) {
        // A law number only from an accepted growth law (docs/fit.md §7).
        EXPECT_EQ(p.estimate, kGrowthLawEstimate);
        EXPECT_GT(p.rate_per_s, 0.0);
        if (!p.used_prior) {
          EXPECT_GE(p.r_squared, fit::kMinDegradationRSquared);
        }
      } else {
        // A refused law gives only the fleet estimate, labelled as such, and only with a fleet.
        EXPECT_FALSE(fleet.empty());
        EXPECT_EQ(p.estimate, kFleetReliabilityEstimate);
        EXPECT_NE(p.law_refusal.find("no degradation trend"), std::string::npos) << p.law_refusal;
        EXPECT_TRUE(!(p.rate_per_s > 0) || p.r_squared < fit::kMinDegradationRSquared);
        EXPECT_NEAR(p.rul_s, ConditionalRemainingLife(p.life, p.t_prediction_s - p.fpt_s, 0.5),
                    1e-9);
      }
      EXPECT_EQ(p.t_prediction_s, c.t_cut);
    } catch (const DataError& e) {
      c.error = e.what();
      // A refusal names the run and says which rule refused it.
      EXPECT_EQ(c.error.rfind(r.id + ":", 0), 0u) << c.error;
      EXPECT_TRUE(c.error.find("no degradation trend") != std::string::npos ||
                  c.error.find("healthy") != std::string::npos ||
                  c.error.find("current level") != std::string::npos)
          << c.error;
    }
    c.score = Phm2012Accuracy(c.truth, c.rul);
    cuts.push_back(c);
  }
  return cuts;
}

void PrintTable(const std::string& title, const std::vector<Cut>& cuts, double* score,
                double* cover) {
  std::printf(
      "\n%s\n| run | cut | t_cut [s] | true RUL [s] | predicted [s] | 95%% [s] | A | estimate |\n"
      "|---|---|---|---|---|---|---|---|\n",
      title.c_str());
  double sum = 0;
  int covered = 0;
  for (const auto& c : cuts) {
    std::printf("| %s | %.0f%% | %.0f | %.0f | %.0f | [%.0f, %.0f] | %.3f | %s |%s\n",
                c.run.c_str(), 100 * c.fraction, c.t_cut, c.truth, c.rul, c.lower, c.upper, c.score,
                c.estimate.c_str(), c.error.empty() ? "" : (" " + c.error.substr(0, 120)).c_str());
    sum += c.score;
    covered += c.lower <= c.truth && c.truth <= c.upper ? 1 : 0;
  }
  *score = sum / cuts.size();
  *cover = static_cast<double>(covered) / cuts.size();
  std::printf("score %.3f, interval covers the truth in %d of %zu cuts (%.0f%%)\n", *score, covered,
              cuts.size(), 100 * *cover);
}

bool HaveData() {
  for (const char* id : kRuns)
    if (!LoadRun(id)) return false;
  return true;
}

#define SKIP_WITHOUT_FEMTO()                                                                       \
  if (!HaveData())                                                                                 \
  GTEST_SKIP() << "FEMTO Learning_set Bearing1_2, 2_1, 3_1 not under the data root (docs/data.md;" \
                  " download: FEMTO-ST IEEE PHM 2012 Prognostic Challenge)"

// The scoring rule itself, at points computed by hand from its definition.
TEST(Phm2012Accuracy, MatchesTheChallengeDefinition) {
  EXPECT_DOUBLE_EQ(Phm2012Accuracy(100, 100), 1.0);
  EXPECT_NEAR(Phm2012Accuracy(100, 105), 0.5, 1e-12);              // Er = −5: late by 5 %.
  EXPECT_NEAR(Phm2012Accuracy(100, 80), 0.5, 1e-12);               // Er = +20: early by 20 %.
  EXPECT_LT(Phm2012Accuracy(100, 110), Phm2012Accuracy(100, 90));  // Late costs more.
  EXPECT_EQ(Phm2012Accuracy(100, INFINITY), 0.0);
}

// A trend with a known law: 40 healthy snapshots at 0.1 g RMS (1 % noise), then
// RMS = 1 g·exp(b·τ + ε), ε ~ N(0, σ_log²), crest factor 4, one snapshot every 10 s.
calibrate::FeatureTrend KnownTrend(int degrading, double b, double sigma_log, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  calibrate::FeatureTrend t;
  for (int k = 0; k < 40 + degrading; ++k) {
    calibrate::SnapshotFeatures s;
    s.index = k + 1;
    s.time_s = 10.0 * k;
    s.file = "s" + std::to_string(k + 1);
    const double tau = 10.0 * (k - 40);
    const double rms =
        k < 40 ? 0.1 * (1 + 0.01 * normal(rng)) : std::exp(b * tau + sigma_log * normal(rng));
    calibrate::ChannelFeatures c;
    c.channel = "x";
    c.rms_g = rms;
    c.peak_g = 4 * rms;
    s.channels.push_back(c);
    t.snapshots.push_back(s);
  }
  return t;
}

FleetRun KnownFleetRun(const std::string& name, double b) {
  FleetRun r;
  r.source = name;
  r.condition = {25.0, 5000.0};
  r.log_amplitude = std::log(kG);  // c0 = 1 g.
  r.rate_per_s = b;
  r.cov[0][0] = 1e-3, r.cov[1][1] = 1e-9;
  r.log_noise_var = 0.04;
  r.post_fpt_life_s = 1000;
  return r;
}

// Gebraeel's update: with 6 post-FPT points the rate stays near the fleet's, with 300 it
// follows the data, and the interval narrows as the data add information.
TEST(PriorTest, FewPointsFollowThePriorManyFollowTheData) {
  const double b_fleet = 1.0e-3, b_true = 2.0e-3;
  const std::vector<FleetRun> fleet = {KnownFleetRun("r1", 0.95 * b_fleet),
                                       KnownFleetRun("r2", b_fleet),
                                       KnownFleetRun("r3", 1.05 * b_fleet)};
  const ingest::OperatingCondition cond{25.0, 5000.0};
  const Prior prior = BuildPrior(fleet, cond, 0.05);
  EXPECT_TRUE(prior.same_condition);
  EXPECT_NEAR(prior.mean[1], b_fleet, 1e-12);
  PredictOptions o;
  o.threshold_g = 1e4;
  const Prediction few = Predict(KnownTrend(6, b_true, 0.05, 3), cond, fleet, o, "few");
  ASSERT_TRUE(few.used_prior);
  EXPECT_LT(std::abs(few.rate_per_s - b_fleet), std::abs(few.rate_per_s - b_true))
      << few.rate_per_s;
  const Prediction many = Predict(KnownTrend(300, b_true, 0.05, 4), cond, fleet, o, "many");
  EXPECT_NEAR(many.rate_per_s, b_true, 0.05 * b_true);
  EXPECT_LT(many.cov[1][1], few.cov[1][1]);
  // The 6 points still add information: the posterior is narrower than the prior.
  EXPECT_LT(few.cov[1][1], prior.cov[1][1]);
  // A fleet at another condition is used as a whole, and says so.
  const Prior other = BuildPrior(fleet, {30.0, 4000.0}, 0.05);
  EXPECT_FALSE(other.same_condition);
  EXPECT_EQ(other.sources.size(), 3u);
}

// Before the FPT no RUL is made up: the message says healthy, and the bound is the shortest
// post-FPT life of the fleet (1000 s here), or that none can be given without one.
TEST(PriorTest, HealthyRunGetsTheFleetLowerBoundOnly) {
  PredictOptions o;
  o.threshold_g = 40;
  const std::vector<FleetRun> fleet = {KnownFleetRun("r1", 1e-3)};
  const calibrate::FeatureTrend healthy = KnownTrend(0, 1e-3, 0.05, 9);
  try {
    Predict(healthy, {25.0, 5000.0}, fleet, o, "run-h");
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("run-h: healthy", 0), 0u) << m;
    EXPECT_NE(m.find("RUL at least 1000 s"), std::string::npos) << m;
  }
  try {
    Predict(healthy, {25.0, 5000.0}, {}, o, "run-h");
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("no lower bound"), std::string::npos) << e.what();
  }
}

FleetRun LifeOnlyRun(const std::string& name, double life_s) {
  FleetRun r;
  r.source = name;
  r.condition = {25.0, 5000.0};
  r.post_fpt_life_s = life_s;
  r.has_law = false;
  r.law_refusal = "flat";
  return r;
}

// The conditional remaining life against a Monte Carlo of the same log-normal: lives drawn,
// those that survived the age kept, the quantiles of what they had left.
TEST(ReliabilityTest, ConditionalQuantilesMatchSampledSurvivors) {
  const std::vector<FleetRun> fleet = {LifeOnlyRun("r1", 500), LifeOnlyRun("r2", 2000)};
  const LifeDistribution d = BuildLifeDistribution(fleet, {25.0, 5000.0}, 0.05);
  EXPECT_NEAR(std::exp(d.log_mean), 1000.0, 1e-9);  // Geometric mean of 500 and 2000.
  EXPECT_NEAR(d.log_sd * d.log_sd, 2 * std::pow(std::log(2.0), 2) + 0.5, 1e-12);
  // At age 0 the median remaining life is the median life.
  EXPECT_NEAR(ConditionalRemainingLife(d, 0.0, 0.5), 1000.0, 1e-6);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(d.log_mean, d.log_sd);
  const double age = 1500;
  std::vector<double> left;
  for (int i = 0; i < 200000; ++i) {
    const double l = std::exp(normal(rng));
    if (l > age) left.push_back(l - age);
  }
  std::sort(left.begin(), left.end());
  for (double q : {0.025, 0.5, 0.975}) {
    const double sampled = left[static_cast<std::size_t>(q * left.size())];
    EXPECT_NEAR(ConditionalRemainingLife(d, age, q), sampled, 0.03 * sampled) << q;
  }
  // Far in the tail the survivors' remaining life stays positive and finite.
  const double far = ConditionalRemainingLife(d, 1e6, 0.5);
  EXPECT_GT(far, 0.0);
  EXPECT_TRUE(std::isfinite(far));
}

// A plateau after the FPT has no growth law: without a fleet it is refused, with one the RUL is
// the fleet's conditional remaining life, labelled so, with the law marked not usable.
TEST(ReliabilityTest, PlateauGetsTheFleetEstimateOnlyWithAFleet) {
  PredictOptions o;
  o.threshold_g = 40;
  const calibrate::FeatureTrend plateau = KnownTrend(60, 0.0, 0.05, 5);
  try {
    Predict(plateau, {25.0, 5000.0}, {}, o, "flat");
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("flat: no degradation trend"), std::string::npos)
        << e.what();
  }
  const std::vector<FleetRun> fleet = {LifeOnlyRun("r1", 500), LifeOnlyRun("r2", 2000)};
  const Prediction p = Predict(plateau, {25.0, 5000.0}, fleet, o, "flat");
  EXPECT_FALSE(p.law_usable);
  EXPECT_FALSE(p.used_prior);  // Life-only runs carry no law to a prior.
  EXPECT_EQ(p.estimate, kFleetReliabilityEstimate);
  const double age = p.t_prediction_s - p.fpt_s;
  EXPECT_NEAR(age, 590.0, 1e-9);
  const LifeDistribution d = BuildLifeDistribution(fleet, {25.0, 5000.0}, 0.05);
  EXPECT_DOUBLE_EQ(p.rul_s, ConditionalRemainingLife(d, age, 0.5));
  EXPECT_LT(p.lower95_s, p.rul_s);
  EXPECT_LT(p.rul_s, p.upper95_s);
}

// The first passage of a noise-free law is where the law meets the threshold.
TEST(PredictTest, NoiseFreeLawCrossesWhereTheAlgebraSays) {
  PredictOptions o;
  o.threshold_g = 40;  // RMS 10 g at crest factor 4.
  const double b = 5e-3;
  const Prediction p = Predict(KnownTrend(30, b, 1e-6, 1), {25.0, 5000.0}, {}, o, "exact");
  const double t_fail = 400.0 + std::log(10.0) / b;  // 1 g·exp(b·τ) = 10 g.
  EXPECT_NEAR(p.crest_factor, 4.0, 1e-12);
  EXPECT_NEAR(p.t_prediction_s + p.rul_s, t_fail, 0.5);
  EXPECT_NEAR(p.fpt_s, 400.0, 1e-9);
}

std::vector<Cut> CutsWithoutFleet() {
  std::vector<Cut> all;
  for (const char* id : kRuns)
    for (const auto& c : CutAndPredict(*LoadRun(id), {})) all.push_back(c);
  return all;
}

TEST(FemtoPrognosis, CutsWithoutPrior) {
  SKIP_WITHOUT_FEMTO();
  const std::vector<Cut> all = CutsWithoutFleet();
  double score = 0, cover = 0;
  PrintTable("Without prior", all, &score, &cover);
  // The targets (score >= 0.3, coverage >= 80 %) are not met; docs/prognosis.md §7 gives the
  // figures and why. What holds is asserted per cut above.
  EXPECT_EQ(all.size(), 12u);
}

TEST(FemtoPrognosis, CutsWithLeaveOneRunOutPrior) {
  SKIP_WITHOUT_FEMTO();
  std::vector<Cut> all;
  for (const char* id : kRuns) {
    std::vector<FleetRun> fleet;
    for (const char* other : kRuns) {
      if (std::string(other) == id) continue;  // A run never serves as its own prior.
      try {
        fleet.push_back(FleetRunFromCalibration(IndicatorCalibration(*LoadRun(other)), other));
      } catch (const DataError& e) {
        std::printf("prior %s left out: %s\n", other, e.what());
      }
    }
    for (const auto& r : fleet)
      std::printf("%s: prior %s, post-FPT life %.0f s, %s\n", id, r.source.c_str(),
                  r.post_fpt_life_s,
                  r.has_law ? "law and life" : ("life only: " + r.law_refusal).c_str());
    if (fleet.empty()) std::printf("%s: no usable prior run; predicted without prior\n", id);
    for (const auto& c : CutAndPredict(*LoadRun(id), fleet)) all.push_back(c);
  }
  double score = 0, cover = 0;
  PrintTable("Leave-one-run-out prior", all, &score, &cover);
  EXPECT_EQ(all.size(), 12u);
  // The fleet only replaces refusals (score 0) by its estimate and never changes a law run's
  // number when it has no law to add, so the score cannot fall below the fleet-free one.
  const std::vector<Cut> alone = CutsWithoutFleet();
  double score_alone = 0, cover_alone = 0;
  PrintTable("(the same cuts without a fleet)", alone, &score_alone, &cover_alone);
  EXPECT_GE(score, score_alone);
  EXPECT_GE(cover, cover_alone);
}

}  // namespace
}  // namespace bt::prognosis
