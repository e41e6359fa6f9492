#include "twin/internal/dsp.h"

#include <cmath>
#include <numbers>

#include "common/error.h"

namespace bt::twin::internal {

std::vector<double> DesignLowPass(double cutoff, int num_taps) {
  BT_DEMAND(cutoff > 0 && cutoff < 0.5);
  BT_DEMAND(num_taps >= 1 && num_taps % 2 == 1);
  const double pi = std::numbers::pi;
  const int half = (num_taps - 1) / 2;
  std::vector<double> h(num_taps);
  double sum = 0;
  for (int i = 0; i < num_taps; ++i) {
    const int k = i - half;
    const double sinc = k == 0 ? 2 * cutoff : std::sin(2 * pi * cutoff * k) / (pi * k);
    const double w = num_taps == 1 ? 1.0
                                   : 0.42 - 0.5 * std::cos(2 * pi * i / (num_taps - 1)) +
                                         0.08 * std::cos(4 * pi * i / (num_taps - 1));
    h[i] = sinc * w;
    sum += h[i];
  }
  for (double& v : h) v /= sum;
  return h;
}

int BlackmanTapsFor(double transition) {
  BT_DEMAND(transition > 0);
  int n = static_cast<int>(std::ceil(5.5 / transition));
  return n % 2 == 1 ? n : n + 1;
}

std::uint64_t MixSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double GaussianSource::Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

double GaussianSource::Next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = 1.0 - Uniform();  // (0, 1]: log is finite.
  const double u2 = Uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

}  // namespace bt::twin::internal
