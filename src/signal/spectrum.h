// One-sided line spectra and the measurement of one spectral line (docs/signal.md §4).
#pragma once

#include <complex>
#include <cstddef>
#include <span>
#include <vector>

namespace bt::signal {

enum class Window {
  kRectangular,  ///< Sub-bin estimator: Jacobsen with Candan's bias correction.
  kHann,         ///< Periodic Hann; sub-bin estimator: Duda's 3-point Hann interpolation.
};
/// "rectangular", "hann".
const char* WindowName(Window window);

/// A one-sided spectrum on the grid f_k = k·resolution_hz, k = 0..size−1.
///
/// `amplitude[k]` = c·|dft[k]| / Σw with c = 2 except at DC and Nyquist (c = 1), so a sinusoid
/// A·cos(2πf t) with f on a bin reads A at that bin (off-bin, FindPeak corrects the scalloping).
struct AmplitudeSpectrum {
  std::vector<double> frequency_hz;
  std::vector<double> amplitude;          ///< Unit of the input signal.
  std::vector<std::complex<double>> dft;  ///< Windowed DFT bins, unnormalised.
  double resolution_hz = 0.0;             ///< fs / record_length.
  std::size_t record_length = 0;          ///< N, the DFT length behind the grid.
  double window_sum = 0.0;                ///< Σw over the N samples (N or N/2).
  Window window = Window::kHann;
  std::size_t size() const { return amplitude.size(); }
};

/// Amplitude spectrum of x (DC kept), bins 0..N/2. Throws DataError if x is empty or not
/// finite, ConfigError if fs_hz is not finite and > 0.
AmplitudeSpectrum ComputeAmplitudeSpectrum(std::span<const double> x, double fs_hz,
                                           Window window = Window::kHann);

struct PeakOptions {
  /// Half-width of the window whose median is the noise floor; 0 = 5 × the search half-width.
  double noise_half_width_hz = 0.0;
  /// Bins on each side of the peak left out of the noise window (the window's main lobe).
  int noise_exclude_bins = 3;
  void Validate() const;
};

/// One spectral line found by FindPeak. All NaN (found = false) when the search window holds
/// no usable bin.
struct SpectralPeak {
  bool found = false;
  double frequency_hz = 0.0;   ///< Interpolated (sub-bin) frequency.
  double amplitude = 0.0;      ///< Scalloping-corrected amplitude of the line.
  double bin_amplitude = 0.0;  ///< Amplitude of the highest bin itself.
  double noise_floor = 0.0;    ///< Median bin amplitude of the noise window.
  double snr = 0.0;            ///< bin_amplitude / noise_floor (a ratio, not dB).
  std::size_t bin = 0;
};

/// Highest bin in [center_hz − half_width_hz, center_hz + half_width_hz] (the window is widened
/// to at least ±1 bin), refined by the sub-bin estimator of the spectrum's window.
SpectralPeak FindPeak(const AmplitudeSpectrum& spectrum, double center_hz, double half_width_hz,
                      const PeakOptions& options = {});

/// Sub-bin offset δ (in bins, |δ| <= 1) of a line near bin k, from bins k−1, k, k+1.
double SubBinOffset(const AmplitudeSpectrum& spectrum, std::size_t k);

}  // namespace bt::signal
