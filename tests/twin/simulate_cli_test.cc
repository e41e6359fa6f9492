// The simulate binary: output files on success, exit 2 and no files on bad flags.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/fresh_dir.h"
#include "twin/twin_parameters_json.h"

namespace bt::twin {
namespace {

namespace fs = std::filesystem;

std::string Binary() {
  const char* dir = std::getenv("BT_BIN_DIR");
  return (fs::path(dir ? dir : BT_BINARY_DIR "/bin") / "simulate").string();
}

int RunSimulate(const std::string& args) {
  const int rc = std::system((Binary() + " " + args + " 2>/dev/null").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

fs::path TempDir(const std::string& name) {
  return bt::test_support::FreshDir("bt_twin_cli_", name);
}

TEST(SimulateCli, WritesCsvMatAndSidecar) {
  const fs::path d = TempDir("ok");
  const fs::path out = d / "run.csv";
  ASSERT_EQ(RunSimulate("--bearing 6203 --rpm 1500 --load 1000 --fault inner --defect-width-mm 0.8 "
                        "--defect-depth-mm 0.2 --duration 0.25 --fs 12000 --seed 9 --out " +
                        out.string()),
            0);
  ASSERT_TRUE(fs::exists(out));
  EXPECT_TRUE(fs::exists(d / "run.mat"));
  ASSERT_TRUE(fs::exists(d / "run.params.json"));
  std::ifstream csv(out);
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "Horizontal_vibration_signals,Vertical_vibration_signals");
  long rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 3000);
  std::ifstream side(d / "run.params.json");
  const auto j = nlohmann::json::parse(side);
  const TwinParameters p = j.at("parameters").get<TwinParameters>();
  EXPECT_EQ(p.defect.location, DefectLocation::kInnerRace);
  EXPECT_DOUBLE_EQ(p.defect.width_m, 0.8e-3);
  EXPECT_DOUBLE_EQ(p.operating.shaft_speed_hz, 25.0);
  EXPECT_EQ(j.at("provenance").at("seed").get<int>(), 9);
  EXPECT_NE(j.at("provenance").at("command_line").get<std::string>().find("--seed 9"),
            std::string::npos);
  // The sidecar's parameters reproduce the run through --params.
  const fs::path again = d / "again.csv";
  ASSERT_EQ(RunSimulate("--params " + (d / "run.params.json").string() +
                        " --duration 0.25 --seed 9 "
                        "--out " +
                        again.string()),
            2);  // The sidecar is not a bare parameter file: strict JSON rejects it as config.
  std::ofstream(d / "p.json") << j.at("parameters").dump();
  ASSERT_EQ(RunSimulate("--params " + (d / "p.json").string() +
                        " --duration 0.25 --fs 12000 --seed 9 "
                        "--out " +
                        again.string()),
            0);
  std::ifstream a(out), b(again);
  std::string sa((std::istreambuf_iterator<char>(a)), {}),
      sb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(sa, sb);
}

TEST(SimulateCli, BadFlagsExit2WithoutFiles) {
  const fs::path d = TempDir("bad");
  const std::string out = (d / "x.csv").string();
  EXPECT_EQ(RunSimulate("--bearing 6207 --out " + out), 2);
  EXPECT_EQ(RunSimulate("--fault crack --out " + out), 2);
  EXPECT_EQ(RunSimulate("--fs -5 --out " + out), 2);
  EXPECT_EQ(RunSimulate("--duration 0.1"), 2);  // --out missing.
  EXPECT_EQ(RunSimulate("--defect-width-mm 9 --fault outer --out " + out),
            2);  // Wider than the ball.
  EXPECT_EQ(RunSimulate("--duration 0.1 --out " + (d / "x.txt").string()), 2);
  EXPECT_TRUE(fs::is_empty(d));
}

}  // namespace
}  // namespace bt::twin
