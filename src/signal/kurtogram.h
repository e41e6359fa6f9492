// Fast kurtogram (Antoni 2007, MSSP 21:108–124), following his MATLAB Fast_kurtogram.m
// ([Antoni2007] in docs/references.md).
#pragma once

#include <span>
#include <vector>

namespace bt::signal {

struct KurtogramOptions {
  /// Deepest binary level; 0 = the default floor(log2 N) − 7. Must not exceed that default
  /// (deeper bands would hold fewer than ~128 samples).
  int max_level = 0;
  /// The best band is chosen among bands at least this wide (the table is always complete).
  /// Envelope analysis needs it: an SES holds no line above its band's width. 0 = any band.
  double min_bandwidth_hz = 0.0;
  void Validate() const;
};

/// One row of the kurtogram: level k (binary) or k + log2(3) − 1 (ternary). Band b spans
/// [b·bandwidth_hz, (b+1)·bandwidth_hz], bandwidth_hz = fs / 2^(level+1).
struct KurtogramRow {
  double level = 0.0;
  double bandwidth_hz = 0.0;
  std::vector<double> kurtosis;  ///< kurt2 per band, clipped at 0.
};

struct Kurtogram {
  int max_level = 0;
  std::vector<KurtogramRow> rows;  ///< Levels 0, 1, 1.585, 2, 2.585, …, max_level.
  /// The band with the largest kurtosis among those at least min_bandwidth_hz wide (ties: lowest
  /// level, then lowest frequency).
  double best_level = 0.0;
  double best_center_hz = 0.0;
  double best_bandwidth_hz = 0.0;
  double best_kurtosis = 0.0;
  double best_low_hz() const { return best_center_hz - 0.5 * best_bandwidth_hz; }
  double best_high_hz() const { return best_center_hz + 0.5 * best_bandwidth_hz; }
};

/// The 1/3-binary tree: binary step h = fir1(16, 0.4)·e^{jπn/4} and its quadrature mirror g,
/// decimation by 2; ternary step three fir1(24, 0.4·2/3) filters modulated to the thirds of the
/// band, decimation by 3. Each band's measure is kurt2: ⟨|c|⁴⟩/⟨|c|²⟩² − 2 for the complex
/// band signal c (− 3 for the real level-0 signal), after dropping the first 16 (transient)
/// samples. Throws DataError if x has fewer than 256 samples (no level >= 1 exists) or is not
/// finite; ConfigError for bad options or fs_hz.
Kurtogram FastKurtogram(std::span<const double> x, double fs_hz,
                        const KurtogramOptions& options = {});

/// Windowed-sinc low-pass FIR like MATLAB's fir1(order, cutoff): order + 1 taps, Hamming window,
/// cutoff as a fraction of Nyquist (0 < cutoff < 1), scaled to unit gain at DC.
std::vector<double> Fir1(int order, double cutoff);

}  // namespace bt::signal
