// The calibrate and generate CLIs on the real excerpts, and their bad-input behaviour: a clear
// error, a named non-zero exit code, and no output file.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "calibrate/calibration_json.h"
#include "calibrate/generate.h"
#include "common/data_root.h"
#include "ingest/recording.h"
#include "ingest/write_recording.h"
#include "support/fresh_dir.h"
#include "support/run_cli.h"

namespace bt::calibrate {
namespace {

namespace fs = std::filesystem;

using bt::test_support::CliResult;
using bt::test_support::Exec;

fs::path FreshDir(const std::string& name) {
  return bt::test_support::FreshDir("bt_calcli_", name);
}

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// The checks of a successful calibration on a real run.
void ExpectSoundCalibration(const fs::path& out) {
  const nlohmann::json j = ReadJson(out);
  const auto errors = ValidateCalibrationSchema(j);
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors.front());
  EXPECT_FALSE(j["source"]["synthetic"].get<bool>());
  // The FPT comes before the final degradation: later than the first snapshot, and with
  // snapshots after it.
  const double t_fpt = j["fpt"]["time_s"].get<double>();
  EXPECT_GT(t_fpt, j["sampling"]["first_time_s"].get<double>());
  EXPECT_LT(t_fpt, j["sampling"]["last_time_s"].get<double>());
  // Both fitted curves increase, and their R² is reported.
  EXPECT_GT(j["indicator_law"]["rate_per_s"].get<double>(), 0);
  EXPECT_GT(j["degradation_curve"]["rate_per_s"].get<double>(), 0);
  EXPECT_TRUE(j["quality"]["indicator_r_squared"].is_number());
  EXPECT_TRUE(j["quality"]["defect_r_squared"].is_number());
  EXPECT_FALSE(j["provenance"]["git_commit"].get<std::string>().empty());
  EXPECT_EQ(j["provenance"]["inputs"].size(), j["snapshots"].size());
}

TEST(CalibrateCli, XjtuExcerpt) {
  const auto root = ResolveDataRoot();
  if (!root || !fs::exists(*root / "xjtu-sy-excerpt"))
    GTEST_SKIP() << "xjtu-sy-excerpt not under the data root";
  const fs::path d = FreshDir("xjtu");
  const CliResult r = Exec("calibrate --dataset xjtu 2_5 --quiet --no-synthetic --out " +
                           (d / "x.json").string() + " --report " + (d / "report").string());
  ASSERT_EQ(r.code, 0) << r.out;
  ExpectSoundCalibration(d / "x.json");
  EXPECT_TRUE(fs::exists(d / "report" / "report.md"));
  EXPECT_TRUE(fs::exists(d / "report" / "defect.svg"));
  // generate writes one snapshot per measured time, in the source's format and length.
  const CliResult g =
      Exec("generate --quiet --from " + (d / "x.json").string() + " --out " + (d / "gen").string());
  ASSERT_EQ(g.code, 0) << g.out;
  const nlohmann::json j = ReadJson(d / "x.json");
  for (const auto& s : j["snapshots"])
    EXPECT_TRUE(fs::exists(d / "gen" / s["file"].get<std::string>()));
  EXPECT_TRUE(fs::exists(d / "gen" / "generate_report.md"));
  fs::remove_all(d);
}

TEST(CalibrateCli, FemtoBearing1_2) {
  const auto root = ResolveDataRoot();
  if (!root || !fs::exists(*root / "femto")) GTEST_SKIP() << "femto not under the data root";
  const fs::path d = FreshDir("femto");
  const CliResult r =
      Exec("calibrate --dataset femto 1_2 --quiet --no-synthetic --out " + (d / "f.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  ExpectSoundCalibration(d / "f.json");
  fs::remove_all(d);
}

// Without the data, the main job still shows itself on a twin-generated run and says so.
TEST(CalibrateCli, MissingDataShowsTheJobOnSyntheticRun) {
  const fs::path d = FreshDir("synthetic");
  const CliResult r =
      Exec("calibrate --dataset xjtu 2_5 --quiet --data-root " + (d / "nowhere").string() +
           " --synthetic-snapshot-length 2048 --out " + (d / "s.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("SHOWING THE JOB ON A RUN THAT THE TWIN GENERATES"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("Bearing2_5"), std::string::npos)
      << "the message should name what is missing";
  const nlohmann::json j = ReadJson(d / "s.json");
  EXPECT_TRUE(j["source"]["synthetic"].get<bool>());
  EXPECT_TRUE(ValidateCalibrationSchema(j).empty());
  // With --no-synthetic the same command fails with the missing-data error and writes nothing.
  const CliResult f = Exec("calibrate --dataset xjtu 2_5 --quiet --no-synthetic --data-root " +
                           (d / "nowhere").string() + " --out " + (d / "t.json").string());
  EXPECT_EQ(f.code, 3) << f.out;
  EXPECT_FALSE(fs::exists(d / "t.json"));
  fs::remove_all(d);
}

// Each bad input: its exit code, a message naming the problem, and no output file.
TEST(CalibrateCli, BadInputWritesNothing) {
  const fs::path d = FreshDir("bad");
  const std::string out = (d / "out.json").string();
  struct Case {
    std::string args;
    int code;
    std::string needle;
  };
  // A FEMTO run whose clock goes back by an hour between two files.
  fs::create_directories(d / "backwards");
  for (int i = 1; i <= 12; ++i) {
    ingest::Recording rec;
    rec.sample_rate_hz = 25600;
    rec.time_s = 8 * 3600 + 10.0 * i - (i > 6 ? 3600 : 0);
    rec.channels = {{"horizontal", "g", std::vector<double>(256, 0.1 * i)},
                    {"vertical", "g", std::vector<double>(256, -0.1 * i)}};
    char name[32];
    std::snprintf(name, sizeof name, "acc_%05d.csv", i);
    ingest::WriteRecording(d / "backwards" / name, rec, ingest::Format::kFemto);
  }
  fs::create_directories(d / "empty");
  SyntheticRun few;
  few.num_snapshots = 4;
  few.snapshot_length = 1024;
  WriteSyntheticRun(few, d / "few", 1, Progress(true));
  const std::string folder =
      " --format xjtu --bearing uer204 --rpm 2250 --load 11000 --fault outer --quiet --out " + out;
  const std::vector<Case> cases = {
      {"calibrate --dataset nosuch 1 --quiet --out " + out, 2, "nosuch"},
      {"calibrate --dataset xjtu 9_9 --quiet --out " + out, 2, "9_9"},
      {"calibrate --folder " + (d / "few").string() +
           " --format xjtu --bearing nosuch --rpm 2250 --quiet --out " + out,
       2, "nosuch"},
      {"calibrate --folder " + (d / "few").string() + folder, 3, "only 4 snapshots"},
      {"calibrate --folder " + (d / "empty").string() + folder, 3, "empty"},
      {"calibrate --folder " + (d / "backwards").string() +
           " --format femto --bearing femto --rpm 1800 --load 4000 --quiet --out " + out,
       3, "backwards"},
      {"calibrate --folder " + (d / "missing").string() + folder, 3, "missing"},
      {"generate --from " + (d / "nosuch.json").string() + " --out " + (d / "gen").string(), 2,
       "nosuch.json"},
  };
  for (const auto& c : cases) {
    const CliResult r = Exec(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // A calibration file with a wrong schema_version is refused by generate, which writes nothing.
  std::ofstream(d / "v0.json") << R"({"schema_version": "bearingtwin.calibration/0"})";
  const CliResult g =
      Exec("generate --from " + (d / "v0.json").string() + " --out " + (d / "gen").string());
  EXPECT_EQ(g.code, 3) << g.out;
  EXPECT_NE(g.out.find("schema_version"), std::string::npos) << g.out;
  EXPECT_FALSE(fs::exists(d / "gen"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace bt::calibrate
