#include "signal/spectrum.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "common/error.h"
#include "signal/internal/fftw.h"
#include "signal/internal/spectrum_util.h"

namespace bt::signal {

const char* WindowName(Window window) {
  switch (window) {
    case Window::kRectangular:
      return "rectangular";
    case Window::kHann:
      return "hann";
  }
  return "unknown";
}

void PeakOptions::Validate() const {
  if (!(noise_half_width_hz >= 0) || !std::isfinite(noise_half_width_hz))
    throw ConfigError("PeakOptions::noise_half_width_hz = " + std::to_string(noise_half_width_hz) +
                      "; must be finite and >= 0");
  if (noise_exclude_bins < 1)
    throw ConfigError("PeakOptions::noise_exclude_bins = " + std::to_string(noise_exclude_bins) +
                      "; must be >= 1");
}

AmplitudeSpectrum ComputeAmplitudeSpectrum(std::span<const double> x, double fs_hz, Window window) {
  internal::CheckSampleRate(fs_hz, "ComputeAmplitudeSpectrum");
  internal::CheckFinite(x, "ComputeAmplitudeSpectrum");
  const std::size_t n = x.size();
  internal::RealBuffer in(n);
  double wsum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = window == Window::kHann
                         ? 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * double(i) / double(n))
                         : 1.0;
    in[i] = w * x[i];
    wsum += w;
  }
  if (n == 1) wsum = 1.0;  // The periodic Hann of length 1 is 0; treat it as rectangular.
  if (n == 1) in[0] = x[0];
  internal::ComplexBuffer out(n / 2 + 1);
  internal::ForwardReal(in, n, out);
  AmplitudeSpectrum s;
  s.window = window;
  s.record_length = n;
  s.window_sum = wsum;
  s.resolution_hz = fs_hz / double(n);
  s.dft.assign(out.data(), out.data() + n / 2 + 1);
  internal::FillAmplitudes(s);
  return s;
}

double SubBinOffset(const AmplitudeSpectrum& s, std::size_t k) {
  BT_DEMAND(k >= 1 && k + 1 < s.size());
  double delta = 0.0;
  if (s.window == Window::kHann) {
    // Duda 2012, 3-point interpolated DFT for the Hann window (exact for one noiseless tone,
    // apart from the negative-frequency image).
    const double am = std::abs(s.dft[k - 1]), a0 = std::abs(s.dft[k]), ap = std::abs(s.dft[k + 1]);
    const double den = am + 2.0 * a0 + ap;
    delta = den > 0 ? 2.0 * (ap - am) / den : 0.0;
  } else {
    // Jacobsen's estimator, then Candan's (2011) factor tan(π/N)/(π/N) that removes its bias.
    const std::complex<double> xm = s.dft[k - 1], x0 = s.dft[k], xp = s.dft[k + 1];
    const std::complex<double> den = 2.0 * x0 - xm - xp;
    delta = std::abs(den) > 0 ? std::real((xm - xp) / den) : 0.0;
    const double a = std::numbers::pi / double(s.record_length);
    delta *= std::tan(a) / a;
  }
  return std::clamp(delta, -1.0, 1.0);
}

SpectralPeak FindPeak(const AmplitudeSpectrum& s, double center_hz, double half_width_hz,
                      const PeakOptions& options) {
  options.Validate();
  SpectralPeak p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.frequency_hz = p.amplitude = p.bin_amplitude = p.noise_floor = p.snr = nan;
  if (s.size() < 3 || !(s.resolution_hz > 0) || !std::isfinite(center_hz) ||
      !std::isfinite(half_width_hz))
    return p;
  const double res = s.resolution_hz;
  const double hw = std::max(std::fabs(half_width_hz), res);
  // Bins 0 and size−1 have no two neighbours for the interpolator; leave them out.
  const long lo = std::max<long>(1, long(std::ceil((center_hz - hw) / res - 1e-9)));
  const long hi =
      std::min<long>(long(s.size()) - 2, long(std::floor((center_hz + hw) / res + 1e-9)));
  if (lo > hi) return p;
  long k = lo;
  for (long i = lo; i <= hi; ++i)
    if (s.amplitude[i] > s.amplitude[k]) k = i;
  const double delta = SubBinOffset(s, std::size_t(k));
  p.found = true;
  p.bin = std::size_t(k);
  p.frequency_hz = (double(k) + delta) * res;
  p.bin_amplitude = s.amplitude[k];
  p.amplitude = s.amplitude[k] / internal::WindowGain(s.window, delta, s.record_length);

  const double noise_hw = options.noise_half_width_hz > 0 ? options.noise_half_width_hz : 5.0 * hw;
  const long nlo = std::max<long>(1, long(std::ceil((center_hz - noise_hw) / res)));
  const long nhi =
      std::min<long>(long(s.size()) - 1, long(std::floor((center_hz + noise_hw) / res)));
  std::vector<double> noise;
  for (long i = nlo; i <= nhi; ++i)
    if (std::labs(i - k) > options.noise_exclude_bins) noise.push_back(s.amplitude[i]);
  if (!noise.empty()) {
    const std::size_t mid = noise.size() / 2;
    std::nth_element(noise.begin(), noise.begin() + mid, noise.end());
    double med = noise[mid];
    if (noise.size() % 2 == 0) {
      const double below = *std::max_element(noise.begin(), noise.begin() + mid);
      med = 0.5 * (med + below);
    }
    p.noise_floor = med;
    p.snr = med > 0 ? p.bin_amplitude / med : std::numeric_limits<double>::infinity();
  }
  return p;
}

}  // namespace bt::signal
