// Scratch folders for tests, the one home of the idea:
// - FreshDir(prefix, name): <temp>/<prefix><name>_<pid>, emptied if it exists, left for
//   inspection after the test;
// - TempDir: a fresh folder named after the running GoogleTest case, removed at its end.
// The pid keeps parallel ctest processes apart.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace bt::test_support {

inline std::filesystem::path FreshDir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (prefix + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "bt_") {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name =
        info ? std::string(info->test_suite_name()) + "_" + info->name() : std::string("x");
    for (auto& c : name) {
      if (c == '/') c = '_';  // Parameterised test names hold slashes.
    }
    path_ = FreshDir(prefix, name);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace bt::test_support
