// calibrate --manifest and generate --grid end to end: the per-row files are those of the
// single-run command, a failing row is recorded and the others go on, --jobs changes no byte,
// and a second run skips what is up to date.
#include <gtest/gtest.h>

#include "calibrate/calibration_json.h"
#include "common/json_schema.h"
#include "fleet/fleet.h"
#include "fleet_fixture.h"
#include "support/fresh_dir.h"
#include "support/run_cli.h"

namespace bt::fleet {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::ReadJson;
using test::ReadText;
using test_support::Exec;

// summary.json against the published schema (docs/fleet-summary.schema.json).
void ExpectSummarySchema(const fs::path& out_dir) {
  const json schema = ReadJson(fs::path(BT_SOURCE_DIR) / "docs" / "fleet-summary.schema.json");
  const auto errors = ValidateJsonSchema(schema, ReadJson(out_dir / "summary.json"));
  EXPECT_TRUE(errors.empty()) << errors.front();
}

TEST(CalibrateManifest, SerialAndThreadedAgreeAndResume) {
  const fs::path d = test_support::FreshDir("bt_fleetcli_", "calibrate");
  const fs::path manifest = test::WriteManifest(d, 1);  // Small: the suite also runs under ASan.
  const fs::path out = d / "out";
  const std::string cmd =
      "calibrate --manifest " + manifest.string() + " --out-dir " + out.string();
  const auto serial = Exec(cmd + " --jobs 1");
  EXPECT_EQ(serial.code, 3) << "the failing row's exit code\n" << serial.out;
  EXPECT_NE(serial.out.find("few FAILED"), std::string::npos) << serial.out;
  EXPECT_NE(serial.out.find("[2/2]"), std::string::npos) << "one progress line per run\n"
                                                         << serial.out;

  // The row's JSON is the one the single-run command writes, and names that command.
  const json a = ReadJson(out / "a" / "calibration.json");
  EXPECT_TRUE(calibrate::ValidateCalibrationSchema(a).empty());
  const std::string single = a["provenance"]["command_line"].get<std::string>();
  EXPECT_NE(single.find("--out " + (out / "a" / "calibration.json").string()), std::string::npos)
      << single;
  fs::rename(out, d / "serial");
  const char* bin = std::getenv("BT_BIN_DIR");
  const std::string path = "PATH=" + std::string(bin ? bin : BT_BINARY_DIR "/bin") + ":$PATH ";
  ASSERT_EQ(std::system((path + single + " >/dev/null 2>&1").c_str()), 0) << single;
  EXPECT_EQ(ReadText(out / "a" / "calibration.json"),
            ReadText(d / "serial" / "a" / "calibration.json"));
  EXPECT_EQ(ReadText(out / "a" / "report" / "report.md"),
            ReadText(d / "serial" / "a" / "report" / "report.md"));
  fs::remove_all(out);

  // --jobs 2: the same bytes in every file; the summary differs only in its provenance.
  const auto threaded = Exec(cmd + " --jobs 2 --quiet");
  EXPECT_EQ(threaded.code, 3) << threaded.out;
  test::ExpectSameTree(d / "serial", out);
  ExpectSummarySchema(out);
  const json summary = ReadJson(out / "summary.json");
  EXPECT_EQ(summary["provenance"]["layout"]["jobs"], 2);
  ASSERT_EQ(summary["runs"].size(), 2u);
  EXPECT_EQ(summary["runs"][1]["id"], "few");
  EXPECT_EQ(summary["runs"][1]["status"], "failed");
  EXPECT_EQ(summary["runs"][1]["exit_code"], 3);
  EXPECT_FALSE(fs::exists(out / "few")) << "a failed row writes nothing";
  // The headline figures are those of the row's own JSON.
  EXPECT_EQ(summary["runs"][0]["headline"]["fpt_time_s"], a["fpt"]["time_s"]);
  EXPECT_EQ(summary["runs"][0]["headline"]["defect_rate_per_s"],
            a["degradation_curve"]["rate_per_s"]);

  // Again: the finished row is skipped, the failed one is tried again.
  const auto again = Exec(cmd);
  EXPECT_EQ(again.code, 3) << again.out;
  EXPECT_NE(again.out.find("1 of 2 rows up to date"), std::string::npos) << again.out;
  const json resumed = ReadJson(out / "summary.json");
  EXPECT_EQ(resumed["runs"][0]["status"], "skipped");
  EXPECT_EQ(resumed["runs"][0]["headline"], summary["runs"][0]["headline"]);
  EXPECT_EQ(resumed["counts"]["skipped"], 1);
  fs::remove_all(d);
}

TEST(CalibrateManifest, BadManifestExitsWithDataErrorAndWritesNothing) {
  const fs::path d = test_support::FreshDir("bt_fleetcli_", "bad");
  std::ofstream(d / "runs.csv") << "id,run\nx,2_5\n";
  const auto r = Exec("calibrate --manifest " + (d / "runs.csv").string() + " --out-dir " +
                      (d / "out").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find((d / "runs.csv").string() + ":1: the header needs"), std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
  const auto usage =
      Exec("calibrate --manifest " + (d / "runs.csv").string() + " --dataset xjtu 2_5");
  EXPECT_EQ(usage.code, 2) << usage.out;
  fs::remove_all(d);
}

const char* kGrid = R"({"format": "cwru", "bearing": "6205", "rpm": [1730, 1797],
  "fault": ["none", "outer"], "defect_width_mm": 0.5,
  "effects": [{}, {"unbalance_kg_m": 2e-4}], "seed": [1], "duration_s": 0.05, "fs_hz": 12000})";

TEST(GenerateGrid, OneRecordPerCombinationIndexAndThreads) {
  const fs::path d = test_support::FreshDir("bt_fleetcli_", "grid");
  std::ofstream(d / "grid.json") << kGrid;
  const std::string cmd =
      "generate --grid " + (d / "grid.json").string() + " --out " + (d / "out").string();
  const auto serial = Exec(cmd + " --jobs 1 --quiet");
  ASSERT_EQ(serial.code, 0) << serial.out;
  fs::rename(d / "out", d / "serial");
  const auto threaded = Exec(cmd + " --jobs 2 --quiet");
  ASSERT_EQ(threaded.code, 0) << threaded.out;
  test::ExpectSameTree(d / "serial", d / "out");
  // 2 rpm x 2 faults x 2 effects = 8 records; the last axis varies fastest.
  for (int k = 1; k <= 8; ++k) {
    const std::string id = "r000" + std::to_string(k);
    EXPECT_TRUE(fs::exists(d / "out" / id / (id + ".mat"))) << id;
  }
  const json r6 = json::parse(ReadText(d / "out" / "r0006" / "r0006.params.json"));
  EXPECT_EQ(r6["labels"]["rpm"], 1797);
  EXPECT_EQ(r6["labels"]["fault"], "none");
  EXPECT_EQ(r6["labels"]["effects"]["unbalance_kg_m"], 2e-4);
  EXPECT_EQ(r6["parameters"]["effects"]["unbalance_kg_m"], 2e-4);
  EXPECT_DOUBLE_EQ(r6["parameters"]["operating"]["shaft_speed_hz"].get<double>(), 1797 / 60.0);
  // The effect changes the signal: records 5 and 6 differ only in it.
  ExpectSummarySchema(d / "out");
  const json s = json::parse(ReadText(d / "out" / "summary.json"));
  EXPECT_NE(s["runs"][4]["headline"]["rms_vertical_g"], s["runs"][5]["headline"]["rms_vertical_g"]);
  // pandas reads the index: one row per record, labels as columns, parameter JSON that parses.
  // Debian's python3-pandas (scripts/setup.sh) belongs to /usr/bin/python3.
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if (std::system((python + " -c 'import pandas' 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "no pandas";
  const std::string py =
      "import json, pandas as pd; t = pd.read_csv('" + (d / "out" / "index.csv").string() +
      "'); p = [json.loads(x) for x in t.params_json]; "
      "assert len(t) == 8 and list(t.rpm) == [1730]*4 + [1797]*4, t; "
      "assert all(abs(q['parameters']['operating']['shaft_speed_hz'] - r / 60) < 1e-12 "
      "for q, r in zip(p, t.rpm)); assert list(t.fault[:2]) == ['none', 'none']; "
      "assert t.file[0] == 'r0001/r0001.mat'";
  EXPECT_EQ(std::system((python + " -c \"" + py + "\"").c_str()), 0);
  fs::remove_all(d);
}

TEST(GenerateGrid, BadGridAndBadRows) {
  const fs::path d = test_support::FreshDir("bt_fleetcli_", "badgrid");
  std::ofstream(d / "axes.json") << R"({"rpm": [1750], "colour": ["red"]})";
  const auto r = Exec("generate --quiet --grid " + (d / "axes.json").string() + " --out " +
                      (d / "o1").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("key 'colour': unknown axis"), std::string::npos) << r.out;
  // An unknown effect field fails its rows only (ConfigError, exit 2); the others are written.
  std::ofstream(d / "effects.json")
      << R"({"rpm": 1750, "duration_s": 0.02, "effects": [{}, {"wobble": 1}]})";
  const auto e = Exec("generate --quiet --grid " + (d / "effects.json").string() + " --out " +
                      (d / "o2").string());
  EXPECT_EQ(e.code, 2) << e.out;
  EXPECT_TRUE(fs::exists(d / "o2" / "r0001" / "r0001.csv"));
  EXPECT_FALSE(fs::exists(d / "o2" / "r0002"));
  const json s = json::parse(ReadText(d / "o2" / "summary.json"));
  EXPECT_NE(s["runs"][1]["error"].get<std::string>().find("wobble"), std::string::npos) << s.dump();
  fs::remove_all(d);
}

}  // namespace
}  // namespace bt::fleet
