// The update CLI: bad input gives a clear error, a non-zero exit code and no output file.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

std::filesystem::path Bin() {
  const char* dir = std::getenv("BT_BIN_DIR");
  return std::filesystem::path(dir ? dir : BT_BINARY_DIR "/bin") / "update";
}

int RunCli(const std::string& args, std::string* err) {
  const auto log = std::filesystem::temp_directory_path() / "bt_update_cli_test.err";
  const int rc =
      std::system((Bin().string() + " " + args + " > /dev/null 2> " + log.string()).c_str());
  std::ifstream in(log);
  err->assign(std::istreambuf_iterator<char>(in), {});
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class UpdateCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(Bin())) GTEST_SKIP() << "missing " << Bin().string();
    dir_ = std::filesystem::temp_directory_path() / "bt_update_cli_test";
    std::filesystem::create_directories(dir_);
    out_ = dir_ / "out.json";
    std::filesystem::remove(out_);
  }
  std::filesystem::path dir_, out_;
};

// A file that is not a recording: DataError (exit 3) naming the file, no JSON.
TEST_F(UpdateCliTest, GarbageFileIsADataError) {
  const auto bad = dir_ / "bad.csv";
  std::ofstream(bad) << "not,a\nrecording\n";
  std::string err;
  const int rc = RunCli("--file " + bad.string() +
                            " --format xjtu --bearing uer204 --rpm 2250 "
                            "--fault outer --json " +
                            out_.string(),
                        &err);
  EXPECT_NE(rc, 0);
  EXPECT_NE(err.find("bad.csv"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(out_));
}

// Missing required flags: usage error (exit 2), no JSON.
TEST_F(UpdateCliTest, NoInputIsAUsageError) {
  std::string err;
  EXPECT_EQ(RunCli("--json " + out_.string(), &err), 2);
  EXPECT_NE(err.find("--file"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(out_));
}

// An unknown catalog record: a clear error, no JSON.
TEST_F(UpdateCliTest, UnknownDatasetRecordIsRejected) {
  std::string err;
  const int rc = RunCli("--dataset cwru 99999 --json " + out_.string(), &err);
  EXPECT_NE(rc, 0);
  EXPECT_FALSE(std::filesystem::exists(out_));
}

}  // namespace
