// Runs the freqs CLI ($BT_BIN_DIR/freqs) and checks what it prints.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "support/cli_run.h"

namespace {

using CliRun = bt::test_support::CommandResult;

std::string FreqsPath() {
  const char* dir = std::getenv("BT_BIN_DIR");
  return std::string(dir && *dir ? dir : BT_BINARY_DIR "/bin") + "/freqs";
}

CliRun RunFreqs(const std::string& args) {
  return bt::test_support::RunCommand(FreqsPath() + " " + args, /*with_stderr=*/false);
}

class FreqsCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(FreqsPath())) GTEST_SKIP() << "missing " << FreqsPath();
  }
};

// The Paderborn 6203 (6.75 / 28.55 mm, 8 balls) at 1500 rpm: the seed paper's Table 3 values
// (exact: docs/signal.md §2.1).
TEST_F(FreqsCliTest, JsonFor6203At1500Rpm) {
  const CliRun r = RunFreqs("--bearing 6203 --rpm 1500 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("shaft_speed_hz").get<double>(), 25.0, 1e-12);
  EXPECT_NEAR(j.at("ftf_hz").get<double>(), 9.5447, 1e-4);
  EXPECT_NEAR(j.at("bpfo_hz").get<double>(), 76.357, 1e-3);
  EXPECT_NEAR(j.at("bpfi_hz").get<double>(), 123.643, 1e-3);
  EXPECT_NEAR(j.at("bsf_spin_hz").get<double>(), 49.915, 1e-3);
  EXPECT_NEAR(j.at("bsf_2x_hz").get<double>(), 99.830, 1e-3);
}

// --geometry takes d_mm,D_mm,n,alpha_deg; 1797 rpm on the CWRU 6205 ([CWRU] geometry) gives the
// lines of docs/signal.md §2.1 (BPFI 162.19, BPFO 107.36, FTF 11.93, BSF 70.58, 2×BSF 141.17 Hz).
TEST_F(FreqsCliTest, TableForAdHocGeometry) {
  const CliRun r = RunFreqs("--geometry 7.94,39.04,9,0 --rpm 1797");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::pair<const char*, double> expected[] = {
      {"FTF", 11.93}, {"BPFO", 107.36}, {"BPFI", 162.19}, {"BSF", 70.58}, {"2xBSF", 141.17}};
  for (const auto& [name, hz] : expected) {
    std::istringstream lines(r.out);
    std::string line;
    bool seen = false;
    while (std::getline(lines, line)) {
      std::istringstream fields(line);
      std::string first;
      double value = 0;
      if (fields >> first && first == name && fields >> value) {
        seen = true;
        EXPECT_NEAR(value, hz, 0.005) << name;  // docs/signal.md §2.1 rounds to 0.01 Hz
      }
    }
    EXPECT_TRUE(seen) << name << " not in\n" << r.out;
  }
}

// Usage errors exit with code 2 (docs/errors.md).
TEST_F(FreqsCliTest, UsageErrors) {
  EXPECT_EQ(RunFreqs("--rpm 1500").exit_code, 2);                          // no bearing
  EXPECT_EQ(RunFreqs("--bearing 6203").exit_code, 2);                      // no speed
  EXPECT_EQ(RunFreqs("--bearing nosuch --rpm 1500").exit_code, 2);         // unknown id
  EXPECT_EQ(RunFreqs("--geometry 7.94,39.04,9 --rpm 1500").exit_code, 2);  // 3 values
  EXPECT_EQ(RunFreqs("--geometry 40,39.04,9,0 --rpm 1500").exit_code, 2);  // d > D
  EXPECT_EQ(RunFreqs("--bearing 6203 --rpm -5").exit_code, 2);
}

}  // namespace
