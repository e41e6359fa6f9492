#include "signal/time_stats.h"

#include <cmath>
#include <limits>
#include <string>

#include "common/error.h"

namespace bt::signal {

TimeStats ComputeTimeStats(std::span<const double> x) {
  if (x.empty()) throw DataError("ComputeTimeStats: empty signal");
  const double n = static_cast<double>(x.size());
  double sum = 0.0, abs_sum = 0.0, sqrt_abs_sum = 0.0;
  double lo = x[0], hi = x[0];
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double v = x[i];
    if (!std::isfinite(v))
      throw DataError("ComputeTimeStats: sample " + std::to_string(i) + " is not finite");
    sum += v;
    abs_sum += std::fabs(v);
    sqrt_abs_sum += std::sqrt(std::fabs(v));
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  const double mean = sum / n;
  // Second pass on deviations; `d1` is the rounding residue of the mean (the "corrected
  // two-pass" algorithm), which keeps m2 accurate when |mean| >> std.
  double d1 = 0.0, d2 = 0.0, d3 = 0.0, d4 = 0.0;
  for (double v : x) {
    const double d = v - mean;
    const double dd = d * d;
    d1 += d;
    d2 += dd;
    d3 += dd * d;
    d4 += dd * dd;
  }
  const double m2 = (d2 - d1 * d1 / n) / n;
  const double m3 = d3 / n;
  const double m4 = d4 / n;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto ratio = [nan](double a, double b) { return b > 0 ? a / b : nan; };

  TimeStats s;
  s.mean = mean;
  s.std_dev = std::sqrt(std::max(m2, 0.0));
  s.rms = std::sqrt(std::max(m2, 0.0) + mean * mean);
  s.peak = std::max(std::fabs(lo), std::fabs(hi));
  s.peak_to_peak = hi - lo;
  s.crest_factor = ratio(s.peak, s.rms);
  s.kurtosis = m2 > 0 ? m4 / (m2 * m2) : nan;
  s.skewness = m2 > 0 ? m3 / std::pow(m2, 1.5) : nan;
  const double mean_abs = abs_sum / n;
  const double mean_sqrt_abs = sqrt_abs_sum / n;
  s.shape_factor = ratio(s.rms, mean_abs);
  s.impulse_factor = ratio(s.peak, mean_abs);
  s.margin_factor = ratio(s.peak, mean_sqrt_abs * mean_sqrt_abs);
  return s;
}

}  // namespace bt::signal
