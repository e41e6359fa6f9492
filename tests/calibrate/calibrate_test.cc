// Calibration on twin-generated runs whose degradation law is known by construction.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "calibrate/calibrate.h"
#include "calibrate/calibration_json.h"
#include "calibrate/generate.h"
#include "common/error.h"
#include "support/fresh_dir.h"
#include "support/known_run.h"

namespace bt::calibrate {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  return bt::test_support::FreshDir("bt_calibrate_", name);
}

SyntheticRun KnownRun() { return test_support::KnownShortRun(); }

class KnownTruth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(FreshDir("known"));
    spec_ = new SyntheticRun(KnownRun());
    const RunSource run = WriteSyntheticRun(*spec_, *dir_ / "run", 2, Progress(true));
    CalibrateOptions o;
    o.seed = 5;           // The twin map's noise differs from the run's.
    o.twin_map.jobs = 3;  // Deterministic compares it with a one-thread calibration.
    calibration_ = new Calibration(Calibrate(run, o, Progress(true)));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete calibration_;
    delete spec_;
    delete dir_;
  }
  static fs::path* dir_;
  static SyntheticRun* spec_;
  static Calibration* calibration_;
};
fs::path* KnownTruth::dir_ = nullptr;
SyntheticRun* KnownTruth::spec_ = nullptr;
Calibration* KnownTruth::calibration_ = nullptr;

// The FPT falls after the onset of the defect and within a few snapshots of it.
TEST_F(KnownTruth, FptFollowsOnset) {
  const Calibration& c = *calibration_;
  ASSERT_TRUE(c.fpt.found);
  EXPECT_GE(c.fpt_time_s, spec_->onset_s - spec_->interval_s);
  EXPECT_LE(c.fpt_time_s, spec_->onset_s + 8 * spec_->interval_s);
}

// The structure step ran on a snapshot after the FPT and left the twin map's resonator where
// the generator had it: the run was made by this twin, so every resonance it shows is one the
// twin already has (docs/identify.md), whether or not it stands clearly above the noise.
TEST_F(KnownTruth, StructureStepKeepsTheGeneratorsResonator) {
  const Calibration& c = *calibration_;
  ASSERT_TRUE(c.structure.has_value());
  EXPECT_FALSE(c.structure_snapshot.empty());
  EXPECT_FALSE(c.structure_applied);
  EXPECT_EQ(c.map.base.structure.resonator_frequency_hz,
            twin::DefaultTwinParameters(spec_->bearing_id).structure.resonator_frequency_hz);
}

// The law fitted to d(t) recovers the true rate and the true size at the FPT within its own
// 95% intervals.
TEST_F(KnownTruth, LawParametersWithinTheirIntervals) {
  const Calibration& c = *calibration_;
  ASSERT_TRUE(c.defect_law.usable) << c.defect_law.message;
  const auto* c1 = c.defect_law.FindParameter("c1");
  const auto* c0 = c.defect_law.FindParameter("c0");
  ASSERT_NE(c1, nullptr);
  ASSERT_NE(c0, nullptr);
  EXPECT_LE(c1->ci95_low, spec_->rate_per_s);
  EXPECT_GE(c1->ci95_high, spec_->rate_per_s);
  const double true_c0 = spec_->WidthAt(c.fpt_time_s);
  EXPECT_LE(c0->ci95_low, true_c0);
  EXPECT_GE(c0->ci95_high, true_c0);
}

// The defect trajectory through the twin is within 10% of the truth from the FPT on.
TEST_F(KnownTruth, TrajectoryWithin10Percent) {
  const Calibration& c = *calibration_;
  int checked = 0;
  for (const auto& p : c.defect) {
    if (p.time_s < c.fpt_time_s) continue;
    const double truth = spec_->WidthAt(p.time_s);
    EXPECT_NEAR(DefectWidthAt(c, p.time_s), truth, 0.10 * truth)
        << "fitted curve at t = " << p.time_s;
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

// The same run and seed give a bit-identical calibration, on one thread as on three.
TEST_F(KnownTruth, Deterministic) {
  CalibrateOptions o;
  o.seed = 5;
  o.twin_map.jobs = 1;
  const Calibration again = Calibrate(calibration_->run, o, Progress(true));
  EXPECT_EQ(ToJson(again).dump(), ToJson(*calibration_).dump());
}

// Export and re-import keep what generate needs, and the export matches the published schema.
TEST_F(KnownTruth, JsonRoundTripAndSchema) {
  const Calibration& c = *calibration_;
  const nlohmann::json j = ToJson(c);
  const auto errors = ValidateCalibrationSchema(j);
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors.front());
  const Calibration back = CalibrationFromJson(j, "memory");
  EXPECT_EQ(back.trend.snapshots.size(), c.trend.snapshots.size());
  EXPECT_EQ(back.map.points.size(), c.map.points.size());
  EXPECT_DOUBLE_EQ(back.defect_law.rate_per_s, c.defect_law.rate_per_s);
  for (const auto& p : c.defect)
    EXPECT_DOUBLE_EQ(DefectWidthAt(back, p.time_s), DefectWidthAt(c, p.time_s));
  nlohmann::json wrong = j;
  wrong["schema_version"] = "bearingtwin.calibration/0";
  EXPECT_THROW(CalibrationFromJson(wrong, "wrong.json"), DataError);
  nlohmann::json missing = j;
  missing.erase("degradation_curve");
  EXPECT_THROW(CalibrationFromJson(missing, "missing.json"), DataError);
  // Found by fuzz_calibration_json (docs/reliability.md finding 8): a covariance smaller than
  // num_fitted made ConfidenceBand read past it (ASan heap-buffer-overflow in ToJson).
  for (int rows : {0, 1}) {
    nlohmann::json small = j;
    auto& cov = small["degradation_curve"]["covariance"];
    cov = nlohmann::json::array();
    for (int r = 0; r < rows; ++r) cov.push_back(nlohmann::json::array({1e-9}));
    small["degradation_curve"]["num_fitted"] = 2;
    if (rows == 0) {
      EXPECT_NO_THROW(CalibrationFromJson(small, "nocov.json"));  // No covariance: no band.
      continue;
    }
    try {
      CalibrationFromJson(small, "small.json");
      ADD_FAILURE() << "a 1x1 covariance for 2 fitted parameters was accepted";
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find("small.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("degradation_curve.num_fitted"), std::string::npos)
          << e.what();
    }
  }
}

// generate, then calibrate on the generated run, gives back the same curve within its
// confidence intervals.
TEST_F(KnownTruth, RoundTripThroughGenerate) {
  const Calibration& c = *calibration_;
  GenerateOptions g;
  g.out_dir = *dir_ / "generated";
  g.seed = 77;
  const TrendComparison cmp = Generate(c, g, Progress(true));
  EXPECT_EQ(cmp.time_s.size(), c.trend.snapshots.size());
  EXPECT_TRUE(fs::exists(g.out_dir / "generate_report.json"));
  RunSource again = c.run;
  again.folder = g.out_dir;
  // The same calibrate settings (and so the same twin map) as the first calibration: the
  // intervals describe the scatter of the measured indicators, not the Monte-Carlo error of the
  // map itself (docs/calibration.md, "What the intervals cover").
  CalibrateOptions o;
  o.seed = 5;
  const Calibration c2 = Calibrate(again, o, Progress(true));
  const auto* r1 = c.defect_law.FindParameter("c1");
  const auto* r2 = c2.defect_law.FindParameter("c1");
  // Both rates are estimates with their own noise: they agree when their difference lies in
  // the 95% interval of a difference of two independent estimates.
  EXPECT_LE(std::fabs(r2->value - r1->value), 1.96 * std::hypot(r1->std_error, r2->std_error))
      << "rates " << r1->value << " ± " << r1->std_error << " and " << r2->value << " ± "
      << r2->std_error;
  // Pointwise, the two curves' 95% intervals overlap.
  for (const auto& p : c.defect) {
    if (p.time_s < std::max(c.fpt_time_s, c2.fpt_time_s)) continue;
    const auto b1 = fit::ConfidenceBand(c.defect_law, p.time_s - c.fpt_time_s);
    const auto b2 = fit::ConfidenceBand(c2.defect_law, p.time_s - c2.fpt_time_s);
    EXPECT_TRUE(b1.first <= b2.second && b2.first <= b1.second)
        << "t = " << p.time_s << ": [" << b1.first << ", " << b1.second << "] vs [" << b2.first
        << ", " << b2.second << "]";
  }
}

// Bad runs are refused with a DataError before anything is fitted.
TEST(CalibrateBadInput, TooFewSnapshotsAndFlatTrend) {
  const fs::path dir = FreshDir("bad");
  SyntheticRun few = KnownRun();
  few.num_snapshots = 5;
  few.snapshot_length = 2048;
  const RunSource run_few = WriteSyntheticRun(few, dir / "few", 2, Progress(true));
  try {
    Calibrate(run_few, CalibrateOptions{}, Progress(true));
    ADD_FAILURE() << "five snapshots were accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("only 5 snapshots"), std::string::npos) << e.what();
  }
  SyntheticRun flat = KnownRun();
  flat.snapshot_length = 2048;
  flat.num_snapshots = 20;
  flat.onset_s = 1e9;  // Never degrades.
  const RunSource run_flat = WriteSyntheticRun(flat, dir / "flat", 2, Progress(true));
  try {
    Calibrate(run_flat, CalibrateOptions{}, Progress(true));
    ADD_FAILURE() << "a flat trend was accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("flat"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace bt::calibrate
