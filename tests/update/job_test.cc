// UpdateJob: each record at its own condition (issue 12 item 4, docs/update.md §4). A held-out
// file takes its speed from the file (CWRU X###RPM), else from the catalog, else from
// --holdout-rpm; otherwise the job refuses, naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/data_root.h"
#include "common/error.h"
#include "ingest/catalog.h"
#include "support/fresh_dir.h"
#include "update/job.h"

namespace bt::update {
namespace {

namespace fs = std::filesystem;

// A 4096-sample XJTU-SY-format CSV: no speed in the format and not a catalog record.
fs::path WriteXjtuCsv(const fs::path& dir, const std::string& name) {
  const fs::path file = dir / name;
  std::ofstream out(file);
  out << "Horizontal_vibration_signals,Vertical_vibration_signals\n";
  for (int i = 0; i < 4096; ++i)
    out << std::sin(0.1 * i) << "," << std::cos(0.37 * i) + 0.01 * (i % 7) << "\n";
  return file;
}

UpdateJob CsvJob(const fs::path& fit, const fs::path& hold) {
  UpdateJob job;
  job.file = fit.string();
  job.format = "xjtu";
  job.bearing = "6205";
  job.rpm = 1797;
  job.fault = "outer";
  job.channel = "vertical";
  job.holdout_files = {hold.string()};
  return job;
}

TEST(UpdateJobTest, HeldOutFileWithoutSpeedIsRefusedNamingTheFile) {
  const fs::path dir = test_support::FreshDir("bt_update_job_", "refuse");
  const UpdateJob job = CsvJob(WriteXjtuCsv(dir, "fit.csv"), WriteXjtuCsv(dir, "other_load.csv"));
  Provenance prov;
  try {
    ResolveUpdateProblem(job, &prov);
    FAIL() << "a held-out file without a speed was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("other_load.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("--holdout-rpm"), std::string::npos) << what;
  }
}

TEST(UpdateJobTest, HoldoutRpmGivesEachFileItsOwnSpeed) {
  const fs::path dir = test_support::FreshDir("bt_update_job_", "rpm");
  UpdateJob job = CsvJob(WriteXjtuCsv(dir, "fit.csv"), WriteXjtuCsv(dir, "other_load.csv"));
  job.holdout_rpm = {1730};
  Provenance prov;
  const UpdateProblem p = ResolveUpdateProblem(job, &prov);
  ASSERT_EQ(p.fit.size(), 1u);
  ASSERT_EQ(p.holdout.size(), 1u);
  EXPECT_DOUBLE_EQ(p.fit[0].declared.operating.shaft_speed_hz, 1797.0 / 60.0);
  EXPECT_DOUBLE_EQ(p.holdout[0].declared.operating.shaft_speed_hz, 1730.0 / 60.0);
  EXPECT_NE(p.holdout[0].condition_source.find("--holdout-rpm"), std::string::npos)
      << p.holdout[0].condition_source;
  // One speed per held-out file, or none.
  job.holdout_rpm = {1730, 1750};
  EXPECT_THROW(ResolveUpdateProblem(job, &prov), ConfigError);
}

// The case: 131 ran at another load and speed than 130 and carries its RPM. The file
// form must build the same held-out problem as the catalog form, and so give the same
// held-out errors (checked on the declared twin with a short run).
TEST(UpdateJobTest, CwruFileFormMatchesTheCatalogForm) {
  const auto root = ResolveDataRoot();
  if (!root) GTEST_SKIP() << "no data root: " << DataRootHelp();
  const ingest::RecordSpec s130 = ingest::ResolveRecord("cwru", "130", *root);
  const ingest::RecordSpec s131 = ingest::ResolveRecord("cwru", "131", *root);
  if (!fs::exists(s130.file) || !fs::exists(s131.file))
    GTEST_SKIP() << "missing " << s130.file << " or " << s131.file;
  UpdateJob by_file;
  by_file.file = s130.file.string();
  by_file.format = "cwru";
  by_file.bearing = "6205";
  by_file.rpm = 1796;
  by_file.fault = "outer";
  by_file.holdout_files = {s131.file.string()};
  UpdateJob by_catalog;
  by_catalog.dataset = "cwru";
  by_catalog.record_id = "130";
  by_catalog.holdout_records = {{"cwru", "131"}};
  Provenance prov;
  const UpdateProblem a = ResolveUpdateProblem(by_file, &prov);
  const UpdateProblem b = ResolveUpdateProblem(by_catalog, &prov);
  ASSERT_EQ(a.holdout.size(), 1u);
  ASSERT_EQ(b.holdout.size(), 1u);
  EXPECT_DOUBLE_EQ(a.holdout[0].declared.operating.shaft_speed_hz,
                   b.holdout[0].declared.operating.shaft_speed_hz);
  // 131 does not run at the fit record's speed.
  EXPECT_GT(std::abs(a.holdout[0].declared.operating.shaft_speed_hz - 1796.0 / 60.0), 0.1);
  EXPECT_EQ(a.holdout[0].samples, b.holdout[0].samples);
  EXPECT_EQ(a.holdout[0].family, b.holdout[0].family);

  UpdateOptions o;
  o.max_steps = 0;  // The declared twin's errors only: the problems are the same either way.
  o.twin_replicates = 1;
  o.twin_duration_s = 0.5;
  const UpdateResult ra = RunUpdate(a, o, Progress(true));
  const UpdateResult rb = RunUpdate(b, o, Progress(true));
  ASSERT_EQ(ra.cases.size(), rb.cases.size());
  for (std::size_t i = 0; i < ra.cases.size(); ++i) {
    EXPECT_NEAR(ra.cases[i].error_before_pct, rb.cases[i].error_before_pct, 0.01)
        << ra.cases[i].label;
  }
  // A --holdout-rpm that contradicts the file's own speed is refused, naming the file.
  by_file.holdout_rpm = {1500};
  try {
    ResolveUpdateProblem(by_file, &prov);
    FAIL() << "a contradicting --holdout-rpm was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("131"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bt::update
