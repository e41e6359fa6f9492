// Monotone cubic (PCHIP, Fritsch–Carlson) interpolation on a uniform grid, shared by the twin
// map and size inversions.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

namespace bt::calibrate::internal {

/// Slopes of y over a uniform grid: no overshoot between points, so a monotone map stays
/// monotone, and far less interpolation bias than straight lines on the steep part of a map.
/// A non-finite value makes every slope NaN (Hermite then falls back to lines).
inline std::vector<double> PchipSlopes(const std::vector<double>& y) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = y.size();
  std::vector<double> m(n, 0.0);
  for (double v : y)
    if (!std::isfinite(v)) return std::vector<double>(n, kNaN);
  if (n < 2) return m;
  std::vector<double> d(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) d[k] = y[k + 1] - y[k];
  m[0] = d[0];
  m[n - 1] = d[n - 2];
  for (std::size_t k = 1; k + 1 < n; ++k)
    m[k] = (d[k - 1] * d[k] <= 0) ? 0.0 : 2.0 / (1.0 / d[k - 1] + 1.0 / d[k]);
  return m;
}

/// Cubic Hermite between y0 and y1 with slopes m0, m1 (per grid step) at u in [0, 1].
inline double Hermite(double y0, double y1, double m0, double m1, double u) {
  if (!std::isfinite(m0) || !std::isfinite(m1)) return y0 + u * (y1 - y0);
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * y1 +
         (u3 - u2) * m1;
}

}  // namespace bt::calibrate::internal
