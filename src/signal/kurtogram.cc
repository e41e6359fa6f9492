#include "signal/kurtogram.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "common/error.h"
#include "signal/internal/spectrum_util.h"

namespace bt::signal {
namespace {

using Complex = std::complex<double>;
using CVec = std::vector<Complex>;
constexpr double kPi = std::numbers::pi;
// Antoni drops length(h) − 1 = 16 leading outputs of every filter as start-up transient.
constexpr std::size_t kTransient = 16;

struct FilterBank {
  CVec h, g, h1, h2, h3;
};

FilterBank MakeFilterBank() {
  FilterBank fb;
  const std::vector<double> b = Fir1(16, 0.4);
  for (int n = 0; n <= 16; ++n) fb.h.push_back(b[n] * std::polar(1.0, 2 * kPi * 0.125 * n));
  // Quadrature mirror of h as in Fast_kurtogram.m: g(i) = h(1 + mod(1 − n, 16))·(−1)^(1 − n)
  // for MATLAB n = 2..17, i.e. 16 taps g[i] = −(−1)^i·h[15 − i].
  for (int i = 0; i < 16; ++i) fb.g.push_back((i % 2 == 0 ? -1.0 : 1.0) * fb.h[15 - i]);
  const std::vector<double> b1 = Fir1(24, 2.0 / 3.0 * 0.4);
  for (int n = 0; n <= 24; ++n) {
    const Complex c1 = b1[n] * std::polar(1.0, 2 * kPi * n * 0.25 / 3.0);
    fb.h1.push_back(c1);
    fb.h2.push_back(c1 * std::polar(1.0, 2 * kPi * n / 6.0));
    fb.h3.push_back(c1 * std::polar(1.0, 2 * kPi * n / 3.0));
  }
  return fb;
}

// y[m] = Σ_i f[i]·x[step·m + phase − i] (causal, zero initial state): MATLAB's
// filter(f, 1, x) followed by taking every step-th output from index `phase` (0-based).
CVec FilterDecimate(const CVec& x, const CVec& f, std::size_t step) {
  const std::size_t phase = step - 1;
  const std::size_t m_count = x.size() / step;
  CVec y(m_count);
  for (std::size_t m = 0; m < m_count; ++m) {
    const std::size_t t = step * m + phase;
    Complex acc = 0.0;
    const std::size_t taps = std::min(f.size(), t + 1);
    for (std::size_t i = 0; i < taps; ++i) acc += f[i] * x[t - i];
    y[m] = acc;
  }
  return y;
}

// kurt2 of Fast_kurtogram.m on c[skip:]: mean removed, ⟨|c|⁴⟩/⟨|c|²⟩² − 2 (− 3 if real).
double Kurt2(const CVec& c, std::size_t skip, bool real_signal) {
  if (c.size() <= skip + 1) return 0.0;
  const double n = double(c.size() - skip);
  Complex mean = 0.0;
  for (std::size_t i = skip; i < c.size(); ++i) mean += c[i];
  mean /= n;
  double e2 = 0.0, e4 = 0.0;
  for (std::size_t i = skip; i < c.size(); ++i) {
    const double a = std::norm(c[i] - mean);
    e2 += a;
    e4 += a * a;
  }
  e2 /= n;
  e4 /= n;
  if (e2 < std::numeric_limits<double>::epsilon()) return 0.0;
  return e4 / (e2 * e2) - (real_signal ? 3.0 : 2.0);
}

struct Walker {
  const FilterBank& fb;
  int max_level;
  // binary[k][b]: level k, band b; ternary[k][b]: level k + log2(3) − 1 (k = 1..max_level−1).
  std::vector<std::vector<double>> binary, ternary;

  // `x` is node `band` of binary depth `depth`, shifted so its band occupies [0, 1/2] of its rate.
  void Visit(const CVec& x, int depth, std::size_t band, bool real_signal) {
    binary[depth][band] = Kurt2(x, depth == 0 ? 0 : kTransient, real_signal);
    if (depth + 1 < max_level) {
      // Ternary split; its bands are leaves, so their position after decimation is irrelevant.
      const CVec* t[3] = {&fb.h1, &fb.h2, &fb.h3};
      for (int j = 0; j < 3; ++j)
        ternary[depth + 1][3 * band + j] = Kurt2(FilterDecimate(x, *t[j], 3), kTransient, false);
    }
    if (depth == max_level) return;
    CVec a = FilterDecimate(x, fb.h, 2);
    CVec d = FilterDecimate(x, fb.g, 2);
    // The upper half lands on [−1/2, 0] after decimation; (−1)^m moves it back to [0, 1/2]
    // (Antoni multiplies by (−1)^(1:N), i.e. starting at −1).
    for (std::size_t m = 0; m < d.size(); ++m) d[m] *= (m % 2 == 0 ? -1.0 : 1.0);
    Visit(a, depth + 1, 2 * band, false);
    a = CVec();
    Visit(d, depth + 1, 2 * band + 1, false);
  }
};

}  // namespace

void KurtogramOptions::Validate() const {
  if (max_level < 0 || max_level > 30)
    throw ConfigError("KurtogramOptions::max_level = " + std::to_string(max_level) +
                      "; must be 0 (automatic) or in [1, 30]");
  if (!(min_bandwidth_hz >= 0) || !std::isfinite(min_bandwidth_hz))
    throw ConfigError("KurtogramOptions::min_bandwidth_hz = " + std::to_string(min_bandwidth_hz) +
                      "; must be finite and >= 0");
}

std::vector<double> Fir1(int order, double cutoff) {
  if (order < 1) throw ConfigError("Fir1: order = " + std::to_string(order) + "; must be >= 1");
  if (!(cutoff > 0 && cutoff < 1))
    throw ConfigError("Fir1: cutoff = " + std::to_string(cutoff) + "; must be in (0, 1)");
  std::vector<double> h(order + 1);
  double sum = 0.0;
  for (int i = 0; i <= order; ++i) {
    const double t = i - 0.5 * order;
    const double sinc = t == 0 ? 1.0 : std::sin(kPi * cutoff * t) / (kPi * cutoff * t);
    const double hamming = 0.54 - 0.46 * std::cos(2 * kPi * i / order);
    h[i] = cutoff * sinc * hamming;
    sum += h[i];
  }
  for (double& v : h) v /= sum;
  return h;
}

Kurtogram FastKurtogram(std::span<const double> x, double fs_hz, const KurtogramOptions& options) {
  options.Validate();
  internal::CheckSampleRate(fs_hz, "FastKurtogram");
  internal::CheckFinite(x, "FastKurtogram");
  const int auto_level = int(std::floor(std::log2(double(x.size())))) - 7;
  if (auto_level < 1)
    throw DataError("FastKurtogram: " + std::to_string(x.size()) +
                    " samples are too few; need at least 256");
  if (options.max_level > auto_level)
    throw ConfigError("KurtogramOptions::max_level = " + std::to_string(options.max_level) +
                      "; must be <= floor(log2 N) − 7 = " + std::to_string(auto_level) +
                      " for N = " + std::to_string(x.size()));
  const int levels = options.max_level > 0 ? options.max_level : auto_level;

  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= double(x.size());
  CVec c(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) c[i] = x[i] - mean;

  static const FilterBank fb = MakeFilterBank();
  Walker w{fb, levels, {}, {}};
  w.binary.resize(levels + 1);
  w.ternary.resize(levels);
  for (int k = 0; k <= levels; ++k) w.binary[k].assign(std::size_t(1) << k, 0.0);
  for (int k = 1; k < levels; ++k) w.ternary[k].assign(3 * (std::size_t(1) << (k - 1)), 0.0);
  w.Visit(c, 0, 0, true);

  Kurtogram kg;
  kg.max_level = levels;
  auto add_row = [&](double level, std::vector<double> values) {
    for (double& v : values) v = std::max(v, 0.0);  // Antoni keeps positive values only.
    kg.rows.push_back({level, fs_hz / std::pow(2.0, level + 1.0), std::move(values)});
  };
  add_row(0.0, w.binary[0]);
  for (int k = 1; k < levels; ++k) {
    add_row(k, w.binary[k]);
    add_row(k + std::log2(3.0) - 1.0, w.ternary[k]);
  }
  add_row(levels, w.binary[levels]);

  if (options.min_bandwidth_hz > 0.5 * fs_hz)
    throw ConfigError(
        "KurtogramOptions::min_bandwidth_hz = " + std::to_string(options.min_bandwidth_hz) +
        "; must be <= fs/2 = " + std::to_string(0.5 * fs_hz));
  kg.best_kurtosis = -1.0;
  for (const KurtogramRow& row : kg.rows) {
    if (row.bandwidth_hz < options.min_bandwidth_hz * (1 - 1e-12)) continue;
    for (std::size_t b = 0; b < row.kurtosis.size(); ++b) {
      if (row.kurtosis[b] > kg.best_kurtosis) {
        kg.best_kurtosis = row.kurtosis[b];
        kg.best_level = row.level;
        kg.best_bandwidth_hz = row.bandwidth_hz;
        kg.best_center_hz = (double(b) + 0.5) * row.bandwidth_hz;
      }
    }
  }
  return kg;
}

}  // namespace bt::signal
