// Small fleet inputs written at test time: twin-generated run folders short enough to calibrate
// in about a second, a manifest over them with one row that fails, and a tree comparison.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "calibrate/generate.h"
#include "support/known_run.h"

namespace bt::fleet::test {

namespace fs = std::filesystem;

inline std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline nlohmann::json ReadJson(const fs::path& p) { return nlohmann::json::parse(ReadText(p)); }

/// A shorter run of the known law (tests/support/known_run.h): 24 snapshots of 2048 samples,
/// healthy for 9 min, then growing from 0.3 mm to 1 mm by the last snapshot. With `snapshots`
/// < 8 it is too short to calibrate.
inline void WriteRun(const fs::path& dir, std::uint64_t seed, long snapshots = 24) {
  calibrate::SyntheticRun s = test_support::KnownShortRun();
  s.snapshot_length = 2048;
  s.seed = seed;
  s.num_snapshots = snapshots;
  s.onset_s = 9 * 60;
  s.rate_per_s = std::log(1.0 / 0.3) / (14 * 60.0);
  calibrate::WriteSyntheticRun(s, dir, 2, Progress(true));
}

/// runs.csv in `dir`: row "a", then "few", whose 4 snapshots are too few (a DataError, exit
/// code 3), then rows "b", "c", ... up to `good` calibratable runs in all.
inline fs::path WriteManifest(const fs::path& dir, int good) {
  std::vector<std::string> ids = {"a", "few"};
  for (int k = 1; k < good; ++k) ids.push_back(std::string(1, static_cast<char>('a' + k)));
  std::ofstream m(dir / "runs.csv");
  m << "id,folder,format,bearing,rpm,load_n,fault\n";
  std::uint64_t seed = 11;
  for (const auto& id : ids) {
    WriteRun(dir / "runs" / id, seed++, id == "few" ? 4 : 24);
    m << id << ",runs/" << id << ",xjtu,uer204,2250,11000,outer\n";
  }
  return dir / "runs.csv";
}

/// Every file under `root`, relative path → bytes; summary.json without its provenance (the
/// fields that name the process layout, docs/fleet.md).
inline std::map<std::string, std::string> Tree(const fs::path& root) {
  std::map<std::string, std::string> t;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = e.path().lexically_relative(root).generic_string();
    std::string bytes = ReadText(e.path());
    if (rel == "summary.json") {
      nlohmann::json j = nlohmann::json::parse(bytes);
      j.erase("provenance");
      bytes = j.dump(1);
    }
    t[rel] = bytes;
  }
  return t;
}

/// The trees hold the same files with the same bytes.
inline void ExpectSameTree(const fs::path& a, const fs::path& b) {
  const auto ta = Tree(a), tb = Tree(b);
  std::vector<std::string> na, nb;
  for (const auto& [k, v] : ta) na.push_back(k);
  for (const auto& [k, v] : tb) nb.push_back(k);
  ASSERT_EQ(na, nb);
  for (const auto& [k, v] : ta) EXPECT_TRUE(v == tb.at(k)) << k << " differs";
}

}  // namespace bt::fleet::test
