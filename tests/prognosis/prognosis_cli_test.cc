// The predict CLI: XJTU-SY (the real excerpt) and IMS (a fixture with a known law) through the
// same code path as FEMTO, and bad input: a clear message, the documented exit code, no output.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "common/data_root.h"
#include "support/fresh_dir.h"
#include "support/run_cli.h"

namespace bt::prognosis {
namespace {

namespace fs = std::filesystem;

using bt::test_support::CliResult;
using bt::test_support::Exec;

fs::path FreshDir(const std::string& name) {
  return bt::test_support::FreshDir("bt_predcli_", name);
}

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// An IMS-layout run (tab-separated, 4 channels, one file per 10 min named by its time stamp):
// Gaussian vibration of RMS r0 for `healthy` snapshots, then r0·exp(b·(t − t_on)) on channel 1.
// Short files (2048 rows) keep the test fast; the reader warns about the length. `step` scales
// channel 1 from the onset on (a plateau: rate 0, step > 1).
constexpr double kR0 = 0.1, kRate = 2.0e-4, kInterval = 600.0;
fs::path WriteImsRun(const std::string& name, int healthy, int degrading, double rate = kRate,
                     double step = 1.0) {
  const fs::path dir = FreshDir(name);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (int k = 0; k < healthy + degrading; ++k) {
    const double t = k * kInterval, t_on = healthy * kInterval;
    const double r1 = t < t_on ? kR0 : step * kR0 * std::exp(rate * (t - t_on));
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "2004.02.%02d.%02d.%02d.00", 12 + k / 144, (k / 6) % 24,
                  (k % 6) * 10);
    std::ofstream out(dir / stamp);
    for (int i = 0; i < 2048; ++i) {
      out << r1 * normal(rng);
      for (int c = 1; c < 4; ++c) out << '\t' << kR0 * normal(rng);
      out << '\n';
    }
  }
  return dir;
}

std::string ImsArgs(const fs::path& dir) {
  return "predict --quiet --folder " + dir.string() +
         " --format ims --bearing za2115 --rpm 2000 --load 26690";
}

// The IMS fixture's failure time is known: RMS r(t) crosses D/CF, CF the crest factor of the
// Gaussian snapshots (measured by predict, so compare in RMS: the RUL must match the law's own
// crossing within the reported interval).
TEST(PredictCli, ImsLayoutRecoversTheKnownLaw) {
  const fs::path run = WriteImsRun("ims", 20, 12);
  const fs::path out = FreshDir("ims_out") / "p.json";
  const CliResult r = Exec(ImsArgs(run) + " --threshold-g 4 --json " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = ReadJson(out);
  const double cf = j["threshold"]["crest_factor"].get<double>();
  const double t_on = 20 * kInterval, t_now = 31 * kInterval;
  const double t_fail = t_on + std::log(4.0 / cf / kR0) / kRate;  // r(t_fail)·CF = 4 g.
  const double truth = t_fail - t_now;
  EXPECT_NEAR(j["law"]["b_per_s"].get<double>(), kRate, 0.25 * kRate);
  EXPECT_LE(j["lower95_s"].get<double>(), truth);
  EXPECT_GE(j["upper95_s"].is_null() ? INFINITY : j["upper95_s"].get<double>(), truth);
  EXPECT_NEAR(j["rul_s"].get<double>(), truth, 0.25 * truth);
  EXPECT_EQ(j["provenance"]["inputs"].size(), 32u);
  EXPECT_FALSE(j["provenance"]["git_commit"].get<std::string>().empty());
}

// --prior with a real calibrate export (results/xjtu_2_5.json, committed): it is read, recorded
// with its checksum, and, being of another condition, used as the whole fleet.
TEST(PredictCli, PriorFromACalibrationFile) {
  const fs::path prior = fs::path(BT_SOURCE_DIR) / "results" / "xjtu_2_5.json";
  const fs::path run = WriteImsRun("ims_prior", 20, 12);
  const fs::path out = FreshDir("ims_prior_out") / "p.json";
  const CliResult r =
      Exec(ImsArgs(run) + " --threshold-g 4 --prior " + prior.string() + " --json " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = ReadJson(out);
  ASSERT_TRUE(j["prior"].is_object());
  EXPECT_EQ(j["prior"]["sources"][0].get<std::string>(), prior.string());
  EXPECT_FALSE(j["prior"]["same_condition"].get<bool>());
  EXPECT_EQ(j["provenance"]["inputs"].size(), 33u);  // 32 snapshots and the prior.
  EXPECT_GT(j["law"]["b_per_s"].get<double>(), 0.0);
}

// A plateau after a step has no growth law: without --prior predict refuses it (exit 3, no
// file); with one the JSON carries the fleet reliability estimate, labelled, the law marked not
// usable, and the life the prior file records (its last snapshot time − its FPT time).
TEST(PredictCli, PlateauGetsALabelledFleetEstimateOnlyWithAPrior) {
  const fs::path prior = fs::path(BT_SOURCE_DIR) / "results" / "xjtu_2_5.json";
  const fs::path run = WriteImsRun("ims_plateau", 20, 12, 0.0, 5.0);
  const fs::path dir = FreshDir("ims_plateau_out");
  const CliResult alone =
      Exec(ImsArgs(run) + " --threshold-g 4 --json " + (dir / "a.json").string());
  EXPECT_EQ(alone.code, 3) << alone.out;
  EXPECT_NE(alone.out.find("no degradation trend"), std::string::npos) << alone.out;
  EXPECT_FALSE(fs::exists(dir / "a.json"));
  const CliResult r = Exec(ImsArgs(run) + " --threshold-g 4 --prior " + prior.string() +
                           " --json " + (dir / "p.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = ReadJson(dir / "p.json");
  EXPECT_EQ(j["estimate"].get<std::string>(), "fleet_reliability");
  EXPECT_FALSE(j["law"]["usable"].get<bool>());
  EXPECT_NE(j["law"]["refusal"].get<std::string>().find("no degradation trend"), std::string::npos);
  const auto p = ReadJson(prior);
  const double life =
      p["snapshots"].back()["time_s"].get<double>() - p["fpt"]["time_s"].get<double>();
  ASSERT_EQ(j["life_distribution"]["post_fpt_lives_s"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["life_distribution"]["post_fpt_lives_s"][0].get<double>(), life);
  EXPECT_LE(j["lower95_s"].get<double>(), j["rul_s"].get<double>());
  EXPECT_LE(j["rul_s"].get<double>(), j["upper95_s"].get<double>());
  EXPECT_GT(j["rul_s"].get<double>(), 0.0);
}

TEST(PredictCli, BadPriorFileIsNamedAndNothingIsWritten) {
  const fs::path dir = FreshDir("bad_prior");
  const fs::path prior = dir / "not_a_calibration.json";
  std::ofstream(prior) << "{\"hello\": 1}\n";
  const fs::path run = WriteImsRun("ims_bad_prior", 20, 12);
  const CliResult r = Exec(ImsArgs(run) + " --threshold-g 4 --prior " + prior.string() +
                           " --json " + (dir / "p.json").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find(prior.string()), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "p.json"));
}

TEST(PredictCli, HealthyRunSaysSoAndWritesNothing) {
  const fs::path run = WriteImsRun("ims_healthy", 30, 0);
  const fs::path out = FreshDir("ims_healthy_out") / "p.json";
  const CliResult r = Exec(ImsArgs(run) + " --threshold-g 4 --json " + out.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("healthy"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(run.string()), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(PredictCli, ThresholdBelowCurrentLevelIsRefused) {
  const fs::path run = WriteImsRun("ims_low", 20, 12);
  const fs::path out = FreshDir("ims_low_out") / "p.json";
  const CliResult r = Exec(ImsArgs(run) + " --threshold-g 0.05 --json " + out.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("current level"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(PredictCli, TooFewSnapshotsIsRefused) {
  const fs::path run = WriteImsRun("ims_short", 8, 0);
  const fs::path out = FreshDir("ims_short_out") / "p.json";
  const CliResult r = Exec(ImsArgs(run) + " --threshold-g 4 --json " + out.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("only 8 snapshots"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(PredictCli, UnknownRunAndMissingThresholdAreUsageErrors) {
  const fs::path out = FreshDir("usage_out") / "p.json";
  CliResult r = Exec("predict --quiet --dataset femto 9_9 --json " + out.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("9_9"), std::string::npos) << r.out;
  const fs::path run = WriteImsRun("ims_nothr", 20, 12);
  r = Exec(ImsArgs(run) + " --json " + out.string());  // IMS records no threshold.
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--threshold-g"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

// A catalog FEMTO run takes its failure threshold from the catalog (20 g), not from a flag.
TEST(PredictCli, FemtoCatalogRunUsesTheRecordedTwentyGRule) {
  const auto root = ResolveDataRoot();
  if (!root || !fs::exists(*root / "femto" / "Learning_set" / "Bearing1_2"))
    GTEST_SKIP() << "femto/Learning_set/Bearing1_2 not under the data root (docs/data.md; FEMTO-ST "
                    "IEEE PHM 2012 Prognostic Challenge data)";
  const fs::path dir = FreshDir("femto_out");
  const CliResult r =
      Exec("predict --quiet --dataset femto 1_2 --data-root " + root->string() + " --json " +
           (dir / "p.json").string() + " --report " + (dir / "report").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = ReadJson(dir / "p.json");
  EXPECT_EQ(j["threshold"]["amplitude_g"].get<double>(), 20.0);
  EXPECT_NEAR(j["threshold"]["rms_g"].get<double>() * j["threshold"]["crest_factor"].get<double>(),
              20.0, 1e-9);
  EXPECT_LT(j["fpt_s"].get<double>(), j["t_prediction_s"].get<double>());
  EXPECT_EQ(j["provenance"]["inputs"].size(), 871u);
  EXPECT_TRUE(fs::exists(dir / "report" / "prediction.svg"));
}

// The real XJTU-SY excerpt through --folder. Its snapshots are ~15 ms (about 0.6 shaft turns at
// 37.5 Hz), so the RMS is noisy; the test checks the document, not an accuracy.
TEST(PredictCli, XjtuExcerptThroughTheSamePath) {
  const auto root = ResolveDataRoot();
  const fs::path run = root ? *root / "xjtu-sy-excerpt" / "37.5Hz11kN" / "Bearing2_5" : fs::path();
  if (!root || !fs::exists(run))
    GTEST_SKIP() << "xjtu-sy-excerpt/37.5Hz11kN/Bearing2_5 not under the data root (docs/data.md)";
  const fs::path dir = FreshDir("xjtu_out");
  const CliResult r =
      Exec("predict --quiet --folder " + run.string() +
           " --format xjtu --bearing uer204 --rpm 2250 --load 11000 --threshold-g 60 --json " +
           (dir / "p.json").string() + " --report " + (dir / "report").string());
  if (r.code == 3) {  // A data verdict (e.g. no trend) is a valid outcome; it must say why.
    EXPECT_NE(r.out.find(run.string()), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "p.json"));
    return;
  }
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = ReadJson(dir / "p.json");
  for (const char* key : {"rul_s", "lower95_s", "upper95_s", "t_prediction_s", "fpt_s", "threshold",
                          "law", "prior", "provenance"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_GT(j["t_prediction_s"].get<double>(), j["fpt_s"].get<double>());
  EXPECT_GT(j["law"]["b_per_s"].get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(dir / "report" / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "report" / "prediction.svg"));
}

}  // namespace
}  // namespace bt::prognosis
