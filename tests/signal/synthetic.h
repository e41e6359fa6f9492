// Test signals made at test time: tones, white noise, and a bearing-like train of impacts that
// ring a structural resonance.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace bt::signal::testing {

inline std::vector<double> Tone(std::size_t n, double fs_hz, double f_hz, double amplitude,
                                double phase_rad = 0.0) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = amplitude * std::cos(2 * std::numbers::pi * f_hz * double(i) / fs_hz + phase_rad);
  return x;
}

inline std::vector<double> WhiteNoise(std::size_t n, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = g(rng);
  return x;
}

struct ImpactTrain {
  double fs_hz = 12000.0;
  std::size_t n = 1 << 15;
  double rate_hz = 100.0;        ///< Impacts per second.
  double resonance_hz = 3000.0;  ///< Rung by each impact.
  double damping_ratio = 0.05;
  double amplitude = 1.0;      ///< Peak of one ring-down.
  double jitter = 0.0;         ///< Random spacing jitter, fraction of the period (slip).
  double modulation_hz = 0.0;  ///< Impact amplitude × (1 + depth·cos 2π f_mod t) (inner race).
  double modulation_depth = 0.0;
  double noise_sigma = 0.0;
  std::uint64_t seed = 1;
};

inline std::vector<double> MakeImpacts(const ImpactTrain& p) {
  std::vector<double> x =
      p.noise_sigma > 0 ? WhiteNoise(p.n, p.noise_sigma, p.seed) : std::vector<double>(p.n, 0.0);
  std::mt19937_64 rng(p.seed + 1000);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double w = 2 * std::numbers::pi * p.resonance_hz;
  const double decay = p.damping_ratio * w;
  const double duration = double(p.n) / p.fs_hz;
  const std::size_t ring = std::size_t(std::ceil(8.0 / decay * p.fs_hz));  // e^-8 ≈ 3e-4
  for (double t0 = 0.5 / p.rate_hz; t0 < duration; t0 += 1.0 / p.rate_hz) {
    const double t = t0 + p.jitter * u(rng) / p.rate_hz;
    const double a = p.amplitude * (1.0 + p.modulation_depth *
                                              std::cos(2 * std::numbers::pi * p.modulation_hz * t));
    const std::size_t i0 = std::size_t(std::ceil(t * p.fs_hz));
    for (std::size_t i = i0; i < std::min(p.n, i0 + ring); ++i) {
      const double tau = double(i) / p.fs_hz - t;
      x[i] += a * std::exp(-decay * tau) * std::sin(w * tau);
    }
  }
  return x;
}

}  // namespace bt::signal::testing
