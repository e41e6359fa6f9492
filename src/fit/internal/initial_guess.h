// Starting points for the exponential fit, in the scaled working variables of
// degradation_model.h: a log-linear least-squares guess, the variable-projection profile over
// the rate k (the amplitude and offset enter linearly, so for a fixed k they have a closed
// form), and an NLopt GN_DIRECT_L global search of that one-dimensional profile.
#pragma once

#include <optional>
#include <vector>

namespace bt::fit::internal {

/// Observations in working variables. inv_w[i] = 1/w_i is the relative weight's inverse.
struct ScaledData {
  std::vector<double> tau;
  std::vector<double> y;
  std::vector<double> inv_w;
};

/// x = (a, k, φ̃); phi is ignored when the law has no offset.
struct WorkingPoint {
  double a = 0.0;
  double k = 0.0;
  double phi = 0.0;
};

/// For a fixed rate k: the weighted least-squares amplitude exp(a) (kept positive: a
/// non-positive LS amplitude is replaced by a tiny one) and offset, and the weighted sum of
/// squared residuals at that point.
double ProfileAtRate(const ScaledData& data, bool has_offset, double k, WorkingPoint* point);

/// Line fit of ln(ỹ − φ̃₀) against τ over the points with ỹ > φ̃₀, where φ̃₀ = 0 without offset
/// and slightly below min ỹ with one. nullopt when fewer than two points qualify.
std::optional<WorkingPoint> LogLinearGuess(const ScaledData& data, bool has_offset);

/// Global minimum of the profile over k ∈ [−k_bound, k_bound] by GN_DIRECT_L (deterministic).
/// nullopt if NLopt fails.
std::optional<WorkingPoint> DirectSearchRate(const ScaledData& data, bool has_offset,
                                             double k_bound);

}  // namespace bt::fit::internal
