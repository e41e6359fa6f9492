// Every CLI answers --version with the version and git commit that its exported results record
// as provenance (apps/common/app_main.h).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "common/provenance.h"
#include "support/cli_run.h"

namespace {

std::string BinDir() {
  const char* dir = std::getenv("BT_BIN_DIR");
  return dir && *dir ? dir : BT_BINARY_DIR "/bin";
}

// The apps/ folders, listed by CMake, so a new CLI is covered without editing this test.
std::vector<std::string> Tools() {
  std::vector<std::string> tools;
  std::stringstream s(BT_APP_NAMES);
  for (std::string t; std::getline(s, t, ',');) tools.push_back(t);
  return tools;
}

TEST(VersionCli, EveryToolPrintsVersionAndCommit) {
  ASSERT_FALSE(Tools().empty());
  // The commit as the build recorded it: 40 hex digits (optionally "-dirty"), or "unknown"
  // outside a git checkout.
  EXPECT_TRUE(std::regex_match(bt::GitCommit(), std::regex("[0-9a-f]{40}(-dirty)?|unknown")))
      << bt::GitCommit();
  EXPECT_EQ(bt::ToolVersion(), BT_PROJECT_VERSION);
  for (const std::string& tool : Tools()) {
    const std::string path = BinDir() + "/" + tool;
    if (!std::filesystem::exists(path)) {
      ADD_FAILURE() << "missing " << path;
      continue;
    }
    const auto r = bt::test_support::RunCommand(path + " --version");
    EXPECT_EQ(r.exit_code, 0) << tool << ": " << r.out;
    EXPECT_EQ(r.out,
              tool + " (bearingtwin) " + BT_PROJECT_VERSION + ", git " + bt::GitCommit() + "\n")
        << tool;
    // --help names the flag, so users can find it.
    EXPECT_NE(bt::test_support::RunCommand(path + " --help").out.find("--version"),
              std::string::npos)
        << tool;
  }
}

}  // namespace
