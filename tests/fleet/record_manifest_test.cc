// size --manifest and update --manifest end to end on real CWRU records: each row's JSON is the
// one its recorded single-run command writes, --jobs changes no byte, and a bad row is recorded
// while the others go on. Skipped when the CWRU records are absent (docs/data.md).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "common/data_root.h"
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

std::optional<fs::path> CwruFile(const std::string& number) {
  const auto root = ResolveDataRoot(std::nullopt);
  if (!root || !fs::exists(*root / "cwru" / (number + ".mat"))) return std::nullopt;
  return *root / "cwru" / (number + ".mat");
}

// Runs the command a row's JSON records (with the tools on PATH, as a user would) into a fresh
// tree and returns the JSON it writes at `json_path`.
std::string RerunRecordedCommand(const fs::path& json_path) {
  const std::string single = ReadJson(json_path)["provenance"]["command_line"].get<std::string>();
  const std::string text = ReadText(json_path);
  fs::remove(json_path);
  const char* bin = std::getenv("BT_BIN_DIR");
  const std::string path = "PATH=" + std::string(bin ? bin : BT_BINARY_DIR "/bin") + ":$PATH ";
  EXPECT_EQ(std::system((path + single + " >/dev/null 2>&1").c_str()), 0) << single;
  EXPECT_EQ(ReadText(json_path), text) << "the single-run command writes other bytes: " << single;
  return text;
}

TEST(SizeManifest, RowsAreTheSingleRunFilesAndJobsChangeNoByte) {
  const auto file = CwruFile("105");
  if (!file || !CwruFile("234")) GTEST_SKIP() << "CWRU records 105 and 234 absent (docs/data.md)";
  const fs::path d = test_support::FreshDir("bt_fleetrec_", "size");
  {
    std::ofstream m(d / "records.csv");
    m << "id,dataset,run,folder,format,bearing,rpm,load_n,fault\n"
      << "or021,cwru,234,,,,,,\n"
      << "ir007,,," << file->string() << ",cwru,6205,1797,,inner\n"
      << "bad,cwru,999,,,,,,\n";
  }
  const std::string cmd =
      "size --manifest " + (d / "records.csv").string() + " --out-dir " + (d / "out").string();
  const auto serial = Exec(cmd + " --jobs 1");
  EXPECT_EQ(serial.code, 3) << "the invalid row's exit code\n" << serial.out;
  EXPECT_NE(serial.out.find("records.csv:4"), std::string::npos) << serial.out;
  const json summary = ReadJson(d / "out" / "summary.json");
  ASSERT_EQ(summary["runs"].size(), 3u);
  EXPECT_EQ(summary["runs"][0]["status"], "ok");
  EXPECT_EQ(summary["runs"][1]["status"], "ok");
  EXPECT_EQ(summary["runs"][2]["status"], "invalid");
  EXPECT_FALSE(fs::exists(d / "out" / "bad"));
  for (const char* id : {"or021", "ir007"}) {
    const json row = ReadJson(d / "out" / id / "size.json");
    EXPECT_EQ(summary["runs"][id == std::string("or021") ? 0 : 1]["headline"]["defect_width_mm"],
              row["defect_width_mm"]);
  }
  EXPECT_EQ(ReadJson(d / "out" / "ir007" / "size.json")["fault"], "inner");
  fs::rename(d / "out", d / "serial");
  const auto threaded = Exec(cmd + " --jobs 2 --quiet");
  EXPECT_EQ(threaded.code, 3) << threaded.out;
  test::ExpectSameTree(d / "serial", d / "out");
  for (const char* id : {"or021", "ir007"}) RerunRecordedCommand(d / "out" / id / "size.json");
  fs::remove_all(d);
}

TEST(UpdateManifest, RowIsTheSingleRunUpdate) {
  if (!CwruFile("130")) GTEST_SKIP() << "CWRU record 130 absent (docs/data.md)";
  const fs::path d = test_support::FreshDir("bt_fleetrec_", "update");
  {
    std::ofstream m(d / "records.csv");
    m << "id,dataset,run\nor007,cwru,130\n";
  }
  // Short twins keep the row to seconds; the options are recorded in the row's command.
  const auto r = Exec(
      "update --manifest " + (d / "records.csv").string() + " --out-dir " + (d / "out").string() +
      " --twin-seconds 0.5 --twin-replicates 1 --bootstrap 0 --max-steps 1 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("| step |"), std::string::npos) << "rows print no table\n" << r.out;
  const json row = ReadJson(d / "out" / "or007" / "update.json");
  const json summary = ReadJson(d / "out" / "summary.json");
  EXPECT_EQ(summary["runs"][0]["headline"]["verdict"], row["verdict"]);
  EXPECT_EQ(summary["runs"][0]["headline"]["fault_frequency_error_after_pct"],
            row["records"][0]["fault_frequency_error_after_pct"]);
  EXPECT_TRUE(fs::exists(d / "out" / "or007" / "report" / "report.md"));
  RerunRecordedCommand(d / "out" / "or007" / "update.json");
  fs::remove_all(d);
}

}  // namespace
}  // namespace bt::fleet
