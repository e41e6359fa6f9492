// Test-time fixtures for the ingest tests: a scratch folder, text files, and a check that a
// call throws DataError whose message names what it should.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

#include "common/error.h"
#include "support/fresh_dir.h"

namespace bt::ingest::testing {

/// A fresh folder under the system temp folder, removed at the end of the test.
class TempDir : public test_support::TempDir {
 public:
  TempDir() : test_support::TempDir("bt_ingest_") {}
};

inline void WriteText(const std::filesystem::path& path, const std::string& bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// Deterministic samples with a few decimals, like the real files.
inline std::vector<double> Samples(std::size_t n, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, scale);
  std::vector<double> v(n);
  for (auto& x : v) x = g(rng);
  return v;
}

inline double Rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0 : std::sqrt(s / static_cast<double>(v.size()));
}

/// Expects `fn` to throw bt::DataError whose message contains every string in `parts`.
inline void ExpectDataError(const std::function<void()>& fn,
                            std::initializer_list<std::string> parts) {
  try {
    fn();
    ADD_FAILURE() << "expected DataError containing '" << *parts.begin() << "', nothing thrown";
  } catch (const DataError& e) {
    const std::string what = e.what();
    for (const auto& p : parts)
      EXPECT_NE(what.find(p), std::string::npos) << "message: " << what << "\nmissing: " << p;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected DataError, got another exception: " << e.what();
  }
}

}  // namespace bt::ingest::testing
