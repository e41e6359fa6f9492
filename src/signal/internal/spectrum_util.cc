#include "signal/internal/spectrum_util.h"

#include <cmath>
#include <numbers>
#include <string>

#include "common/error.h"

namespace bt::signal::internal {

void CheckSampleRate(double fs_hz, const char* where) {
  if (!(fs_hz > 0) || !std::isfinite(fs_hz))
    throw ConfigError(std::string(where) + ": fs_hz = " + std::to_string(fs_hz) +
                      "; must be finite and > 0");
}

void CheckFinite(std::span<const double> x, const char* where) {
  if (x.empty()) throw DataError(std::string(where) + ": empty signal");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw DataError(std::string(where) + ": sample " + std::to_string(i) + " is not finite");
}

void FillAmplitudes(AmplitudeSpectrum& s) {
  const std::size_t m = s.dft.size();
  s.frequency_hz.resize(m);
  s.amplitude.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    s.frequency_hz[k] = double(k) * s.resolution_hz;
    const bool edge = k == 0 || (s.record_length % 2 == 0 && 2 * k == s.record_length);
    s.amplitude[k] = (edge ? 1.0 : 2.0) * std::abs(s.dft[k]) / s.window_sum;
  }
}

double WindowGain(Window window, double delta, std::size_t n) {
  const double pi = std::numbers::pi;
  const double ad = std::fabs(delta);
  if (ad < 1e-12) return 1.0;
  if (window == Window::kRectangular)
    return std::fabs(std::sin(pi * ad) / (double(n) * std::sin(pi * ad / double(n))));
  if (std::fabs(ad - 1.0) < 1e-9) return 0.5;
  return std::fabs(std::sin(pi * ad) / (pi * ad) / (1.0 - ad * ad));
}

}  // namespace bt::signal::internal
