#include "signal/envelope.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "common/error.h"
#include "common/validate.h"
#include "signal/internal/fftw.h"
#include "signal/internal/spectrum_util.h"

namespace bt::signal {
namespace {

using internal::ComplexBuffer;
using internal::RealBuffer;

// The positive-frequency bins [k_lo, k_hi] of the band and their weights: 1 in the middle,
// raised-cosine edges of width edge_fraction·(band width) inside the band.
struct Band {
  std::size_t k_lo = 0, k_hi = 0;
  std::vector<double> weight;
};

Band MakeBand(std::size_t n, double fs_hz, double low_hz, double high_hz, double edge_fraction) {
  const double res = fs_hz / double(n);
  if (high_hz > 0.5 * fs_hz * (1 + 1e-12))
    throw ConfigError("EnvelopeOptions::band_high_hz = " + FormatValue(high_hz) +
                      "; must be <= fs/2 = " + FormatValue(0.5 * fs_hz));
  Band b;
  // Bin 0 (DC) and the Nyquist bin carry no analytic-signal content; keep 1..ceil(N/2)−1.
  const double k_lo = std::max(1.0, std::ceil(low_hz / res - 1e-9));
  const double k_hi = std::min(double((n - 1) / 2), std::floor(high_hz / res + 1e-9));
  if (k_hi < k_lo)
    throw ConfigError("EnvelopeOptions band [" + FormatValue(low_hz) + ", " + FormatValue(high_hz) +
                      "] Hz holds no frequency bin of a " + std::to_string(n) +
                      "-sample record at " + FormatValue(fs_hz) + " Hz (bin width " +
                      FormatValue(res) + " Hz)");
  b.k_lo = std::size_t(k_lo);
  b.k_hi = std::size_t(k_hi);
  const double taper_hz = edge_fraction * (high_hz - low_hz);
  b.weight.resize(b.k_hi - b.k_lo + 1, 1.0);
  if (taper_hz > 0) {
    for (std::size_t k = b.k_lo; k <= b.k_hi; ++k) {
      const double f = double(k) * res;
      const double u = std::min(f - low_hz, high_hz - f);
      if (u < taper_hz)
        b.weight[k - b.k_lo] = 0.5 - 0.5 * std::cos(std::numbers::pi * std::max(u, 0.0) / taper_hz);
    }
  }
  return b;
}

// Spectrum X of x (bins 0..N/2), unnormalised.
ComplexBuffer RealSpectrum(std::span<const double> x) {
  const std::size_t n = x.size();
  RealBuffer in(n);
  std::copy(x.begin(), x.end(), in.data());
  ComplexBuffer out(n / 2 + 1);
  internal::ForwardReal(in, n, out);
  return out;
}

// The analytic band signal, frequency-shifted by −k_lo bins, sampled at m·N/M, m = 0..M−1:
// y[m] = (1/N)·Σ_p 2·w_p·X[k_lo + p]·e^{j2πpm/M}. |y|² equals |z|² at those instants.
ComplexBuffer BandSignal(const ComplexBuffer& spectrum, std::size_t n, const Band& band,
                         std::size_t m) {
  ComplexBuffer shifted(m);
  for (std::size_t p = 0; p < band.weight.size(); ++p)
    shifted[p] = (2.0 * band.weight[p] / double(n)) * spectrum[band.k_lo + p];
  ComplexBuffer y(m);
  internal::BackwardComplex(shifted, m, y);
  return y;
}

void ResolveBand(std::span<const double> x, double fs_hz, const EnvelopeOptions& o,
                 EnvelopeSpectrum& s) {
  if (o.band_low_hz == 0 && o.band_high_hz == 0) {
    const Kurtogram kg = FastKurtogram(x, fs_hz, o.kurtogram);
    s.band_low_hz = kg.best_low_hz();
    s.band_high_hz = kg.best_high_hz();
    s.band_from_kurtogram = true;
    s.band_kurtosis = kg.best_kurtosis;
    s.band_level = kg.best_level;
  } else {
    s.band_low_hz = o.band_low_hz;
    s.band_high_hz = o.band_high_hz;
  }
}

}  // namespace

void EnvelopeOptions::Validate() const {
  if (!std::isfinite(band_low_hz) || band_low_hz < 0)
    RejectOption("EnvelopeOptions", "band_low_hz", band_low_hz, "finite and >= 0");
  if (!std::isfinite(band_high_hz) || band_high_hz < 0)
    RejectOption("EnvelopeOptions", "band_high_hz", band_high_hz, "finite and >= 0");
  const bool automatic = band_low_hz == 0 && band_high_hz == 0;
  if (!automatic && !(band_high_hz > band_low_hz))
    RejectOption("EnvelopeOptions", "band_high_hz", band_high_hz,
                 "> band_low_hz = " + FormatValue(band_low_hz) + " (or both 0)");
  if (!(edge_fraction >= 0 && edge_fraction <= 0.5))
    RejectOption("EnvelopeOptions", "edge_fraction", edge_fraction, "in [0, 0.5]");
  if (!std::isfinite(max_frequency_hz) || max_frequency_hz < 0)
    RejectOption("EnvelopeOptions", "max_frequency_hz", max_frequency_hz, "finite and >= 0");
  kurtogram.Validate();
}

EnvelopeSpectrum ComputeEnvelopeSpectrum(std::span<const double> x, double fs_hz,
                                         const EnvelopeOptions& options) {
  options.Validate();
  internal::CheckSampleRate(fs_hz, "ComputeEnvelopeSpectrum");
  internal::CheckFinite(x, "ComputeEnvelopeSpectrum");
  const std::size_t n = x.size();
  EnvelopeSpectrum s;
  ResolveBand(x, fs_hz, options, s);
  const Band band = MakeBand(n, fs_hz, s.band_low_hz, s.band_high_hz, options.edge_fraction);
  const std::size_t kb = band.weight.size();
  // |z|² has content at |j| <= kb − 1 bins; M >= 2·kb samples per record hold it unaliased.
  const std::size_t m = internal::NextFastSize(2 * kb);

  const ComplexBuffer y = BandSignal(RealSpectrum(x), n, band, m);
  RealBuffer e(m);
  for (std::size_t i = 0; i < m; ++i) e[i] = std::norm(y[i]);
  ComplexBuffer ehat(m / 2 + 1);
  internal::ForwardReal(e, m, ehat);

  // Bins 0..kb−1 of the full-length DFT of |z|² are (N/M)·ehat; DC set to 0 = mean removed.
  std::size_t bins = kb;  // bin kb (the Hann kernel's right neighbour) is 0 up to rounding
  if (options.max_frequency_hz > 0)
    bins =
        std::min(bins, std::size_t(std::floor(options.max_frequency_hz * double(n) / fs_hz)) + 1);
  bins = std::max<std::size_t>(bins, 1);
  const double scale = double(n) / double(m);
  std::vector<std::complex<double>> full(bins + 1, 0.0);
  for (std::size_t j = 1; j <= bins; ++j) full[j] = scale * ehat[j];

  s.window = options.window;
  s.record_length = n;
  s.resolution_hz = fs_hz / double(n);
  s.dft.resize(bins);
  if (options.window == Window::kHann) {
    // Periodic Hann on the time grid = 3-tap kernel (−1/4, 1/2, −1/4) on the DFT; E[−1] = E[1]*.
    s.window_sum = 0.5 * double(n);
    for (std::size_t j = 0; j < bins; ++j) {
      const std::complex<double> left = j == 0 ? std::conj(full[1]) : full[j - 1];
      const std::complex<double> right = full[j + 1];
      s.dft[j] = 0.5 * full[j] - 0.25 * (left + right);
    }
  } else {
    s.window_sum = double(n);
    for (std::size_t j = 0; j < bins; ++j) s.dft[j] = full[j];
  }
  internal::FillAmplitudes(s);
  return s;
}

std::vector<double> ComputeSquaredEnvelope(std::span<const double> x, double fs_hz,
                                           const EnvelopeOptions& options) {
  options.Validate();
  internal::CheckSampleRate(fs_hz, "ComputeSquaredEnvelope");
  internal::CheckFinite(x, "ComputeSquaredEnvelope");
  if (options.band_low_hz == 0 && options.band_high_hz == 0)
    throw ConfigError("ComputeSquaredEnvelope: EnvelopeOptions band must be given (not 0, 0)");
  const std::size_t n = x.size();
  const Band band =
      MakeBand(n, fs_hz, options.band_low_hz, options.band_high_hz, options.edge_fraction);
  // Full length, no shift: the shift changes only the phase of z, not |z|².
  const ComplexBuffer y = BandSignal(RealSpectrum(x), n, band, n);
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = std::norm(y[i]);
  return out;
}

}  // namespace bt::signal
