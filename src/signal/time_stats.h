// Time-domain statistics of one channel (docs/signal.md §1).
#pragma once

#include <span>

namespace bt::signal {

/// Population (biased, 1/N) moments of x. Units are those of the samples unless noted.
/// Kurtosis is Pearson (a Gaussian gives 3), as in Smith & Randall's CWRU tables.
struct TimeStats {
  double mean = 0.0;
  double std_dev = 0.0;         ///< sqrt(m2), m_k = mean((x − mean)^k).
  double rms = 0.0;             ///< sqrt(mean(x²)), DC included.
  double peak = 0.0;            ///< max |x|.
  double peak_to_peak = 0.0;    ///< max x − min x.
  double crest_factor = 0.0;    ///< peak / rms.
  double kurtosis = 0.0;        ///< m4 / m2² (Pearson). NaN if m2 = 0.
  double skewness = 0.0;        ///< m3 / m2^1.5. NaN if m2 = 0.
  double shape_factor = 0.0;    ///< rms / mean(|x|).
  double impulse_factor = 0.0;  ///< peak / mean(|x|).
  double margin_factor = 0.0;   ///< peak / mean(sqrt|x|)² (clearance factor).
};

/// Two-pass statistics of `x`. Throws DataError if `x` is empty or holds a non-finite sample.
/// Ratios whose denominator is zero (an all-zero signal) are NaN.
TimeStats ComputeTimeStats(std::span<const double> x);

}  // namespace bt::signal
