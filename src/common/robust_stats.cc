#include "common/robust_stats.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace bt {

double Median(std::vector<double> values) {
  BT_DEMAND(!values.empty());
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + mid);
  return 0.5 * (lower + upper);
}

double FiniteMedian(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }),
      values.end());
  return values.empty() ? std::numeric_limits<double>::quiet_NaN() : Median(std::move(values));
}

double MadScale(const std::vector<double>& values) {
  const double center = Median(values);
  std::vector<double> deviations(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) deviations[i] = std::abs(values[i] - center);
  // 1.4826 = 1/Φ⁻¹(3/4), which makes the MAD consistent for the Gaussian σ.
  return 1.482602218505602 * Median(std::move(deviations));
}

double StudentT975(int dof) {
  BT_DEMAND(dof >= 1);
  // Two-sided 95 % points of Student's t (e.g. Abramowitz & Stegun Table 26.10).
  static constexpr std::array<double, 10> kTable = {12.7062047, 4.3026527, 3.1824463, 2.7764451,
                                                    2.5705818,  2.4469119, 2.3646243, 2.3060041,
                                                    2.2621572,  2.2281389};
  if (dof <= 10) return kTable[static_cast<std::size_t>(dof - 1)];
  const double z = 1.959963984540054;  // Φ⁻¹(0.975).
  const double z2 = z * z;
  const double z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2, z9 = z7 * z2;
  const double g1 = (z3 + z) / 4.0;
  const double g2 = (5.0 * z5 + 16.0 * z3 + 3.0 * z) / 96.0;
  const double g3 = (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / 384.0;
  const double g4 = (79.0 * z9 + 776.0 * z7 + 1482.0 * z5 - 1920.0 * z3 - 945.0 * z) / 92160.0;
  const double v = static_cast<double>(dof);
  return z + g1 / v + g2 / (v * v) + g3 / (v * v * v) + g4 / (v * v * v * v);
}

}  // namespace bt
