// Deterministic synthetic data for the fit tests: std::mt19937_64 with our own Box–Muller
// transform (std::normal_distribution is implementation-defined, so it would make the data,
// and the tests' outcomes, depend on the standard library).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace bt::fit::testing {

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in (0, 1]: 53 random bits, never 0 (so that log(u) is finite).
  double Uniform() { return (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53; }

  /// Standard normal by Box–Muller (one value per call; the sine partner is dropped).
  double Normal() {
    const double u1 = Uniform();
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 engine_;
};

/// n times evenly spaced over [t_begin, t_end].
inline std::vector<double> Linspace(double t_begin, double t_end, int n) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = t_begin + (t_end - t_begin) * i / (n - 1);
  return t;
}

}  // namespace bt::fit::testing
