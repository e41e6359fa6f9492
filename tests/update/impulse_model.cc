#include "update/impulse_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bt::testing {
namespace {

// splitmix64 (Steele, Lea & Flood 2014) with Box–Muller: a small generator of its own, so that
// the signal does not depend on the twin's noise sources.
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : state_(seed) {}
  double Uniform() {  // (0, 1)
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (static_cast<double>(z >> 11) + 0.5) / 9007199254740992.0;
  }
  double Next() {
    const double r = std::sqrt(-2.0 * std::log(Uniform()));
    return r * std::cos(2.0 * std::numbers::pi * Uniform());
  }

 private:
  std::uint64_t state_;
};

}  // namespace

double ImpulseModel::Bpfo() const {
  return 0.5 * num_balls * shaft_hz *
         (1.0 - ball_diameter_m / pitch_diameter_m * std::cos(contact_angle_rad));
}

std::vector<double> ImpulseModel::Generate() const {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const std::size_t n = static_cast<std::size_t>(std::llround(fs_hz * duration_s));
  std::vector<double> x(n, 0.0);
  Normal rng(seed);
  if (outer_race_fault) {
    const double wn = kTwoPi * resonance_hz;
    const double wd = wn * std::sqrt(1.0 - damping_ratio * damping_ratio);
    const double decay = damping_ratio * wn;
    const double tail_s = 12.0 / decay;  // exp(−12): below any noise floor.
    const double period = 1.0 / Bpfo();
    double t = rng.Uniform() * period;  // The first impact at a random phase.
    while (t < duration_s) {
      const double a = impulse_g * (1.0 + load_modulation * std::cos(kTwoPi * shaft_hz * t));
      const std::size_t first = static_cast<std::size_t>(std::ceil(t * fs_hz));
      const std::size_t last = std::min(n, static_cast<std::size_t>((t + tail_s) * fs_hz) + 1);
      for (std::size_t i = first; i < last; ++i) {
        const double tau = static_cast<double>(i) / fs_hz - t;
        x[i] += a * std::exp(-decay * tau) * std::sin(wd * tau);
      }
      t += period * (1.0 + slip_fraction * rng.Next());
    }
  }
  std::vector<double> phases;
  for (std::size_t m = 0; m < shaft_orders_g.size() + line_harmonics_g.size(); ++m)
    phases.push_back(kTwoPi * rng.Uniform());
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fs_hz;
    double s = 0;
    for (std::size_t m = 0; m < shaft_orders_g.size(); ++m)
      s += shaft_orders_g[m] * std::cos(kTwoPi * (m + 1) * shaft_hz * t + phases[m]);
    for (std::size_t h = 0; h < line_harmonics_g.size(); ++h) {
      s += line_harmonics_g[h] *
           std::cos(kTwoPi * (h + 1) * line_hz * t + phases[shaft_orders_g.size() + h]);
    }
    x[i] += s + noise_g * rng.Next();
  }
  return x;
}

}  // namespace bt::testing
