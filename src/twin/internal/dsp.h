// Small numerical helpers of the twin: FIR design, seeded Gaussian numbers.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace bt::twin::internal {

/// Linear-phase low-pass FIR, Blackman-windowed sinc with cutoff `cutoff` in cycles per sample
/// (0 < cutoff < 0.5) and an odd number of taps; taps sum to 1 (unit DC gain).
std::vector<double> DesignLowPass(double cutoff, int num_taps);

/// Odd number of taps for a Blackman low-pass whose transition band is `transition` cycles
/// per sample wide (about 5.5/N for this window).
int BlackmanTapsFor(double transition);

/// Independent 64-bit seeds for named streams of one run (SplitMix64 of seed and stream id).
std::uint64_t MixSeed(std::uint64_t seed, std::uint64_t stream);

/// Standard normal numbers by Box–Muller on std::mt19937_64, so that the sequence is the
/// same with every standard library (std::normal_distribution is implementation-defined).
class GaussianSource {
 public:
  explicit GaussianSource(std::uint64_t seed) : engine_(seed) {}
  double Next();

 private:
  double Uniform();  // In [0, 1), 53 random bits.
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace bt::twin::internal
