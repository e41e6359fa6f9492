// A fresh, empty scratch folder for a test: <temp>/<prefix><name>_<pid>, emptied if it exists.
// The pid keeps parallel ctest processes apart.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace bt::test_support {

inline std::filesystem::path FreshDir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (prefix + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace bt::test_support
