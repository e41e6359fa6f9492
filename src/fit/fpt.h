// First predicting time (FPT): the index at which a health indicator (HI) leaves its healthy
// band, i.e. where degradation fitting should start (docs/fit.md §3).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace bt::fit {

enum class FptRule {
  /// Li, Lei, Lin, Ding 2015 (IEEE TIE 62(12)): μ, σ over *all* points before the candidate
  /// index i; an alarm fires when the l + 1 points hi[i..i+l] all exceed μ + m·σ; l starts at
  /// `initial_run_length - 1`, grows by one after every alarm and never shrinks. The FPT is the
  /// first index of `required_alarms` alarms at consecutive candidate indices ("persists").
  kAdaptive3Sigma,
  /// μ, σ over the first `baseline_points` points; the FPT is the first index i >= N such
  /// that hi[i..i+k-1] (k = `consecutive_points`) all exceed μ + m·σ.
  kFixedBaseline,
};

/// "adaptive-3sigma" or "fixed-baseline".
const char* FptRuleName(FptRule rule);

struct FptOptions {
  FptRule rule = FptRule::kAdaptive3Sigma;
  /// m in μ + m·σ (both rules). Li et al. use 3.
  double sigma_multiplier = 3.0;

  // kAdaptive3Sigma.
  /// The first candidate index; μ, σ then use at least this many healthy points. >= 2.
  int min_healthy_points = 10;
  /// l + 1 at the first alarm (Li et al.: l = 0, so 1). >= 1.
  int initial_run_length = 1;
  /// Consecutive alarms needed before the FPT is declared. 1 = take the first alarm. >= 1.
  int required_alarms = 3;

  // kFixedBaseline.
  /// N: points forming the healthy baseline. >= 2.
  int baseline_points = 50;
  /// k: consecutive exceeding points needed. >= 1.
  int consecutive_points = 3;

  // Both rules.
  /// Degradation does not heal: a candidate FPT c (confirmed by the rule above) is kept only if
  /// at least this fraction of hi[c..end] exceeds its threshold; otherwise it was a transient
  /// (a blip) and the search goes on after it. 0 = off (the published rules as they are);
  /// PersistentFptOptions() sets 0.5. In [0, 1].
  double min_persistence_fraction = 0.0;

  void Validate() const;  ///< Throws ConfigError naming the field, its value and the rule.
};

/// The default options with min_persistence_fraction = 0.5 (docs/fit.md §3): what calibrate and
/// predict use.
FptOptions PersistentFptOptions();

struct FptResult {
  bool found = false;
  std::size_t index = 0;      ///< Valid when found: the FPT index into the HI series.
  double healthy_mean = 0.0;  ///< μ used at the FPT (or, if not found, see docs/fit.md §3).
  double healthy_std = 0.0;   ///< σ (sample standard deviation, n - 1) matching healthy_mean.
  double threshold = 0.0;     ///< μ + m·σ matching healthy_mean.
  int alarms = 0;             ///< Alarms raised in total, including the confirming run.
  int transients = 0;         ///< Candidates rejected by min_persistence_fraction.
  std::string rule;           ///< FptRuleName(options.rule).
};

/// Detects the FPT of `hi` (one value per snapshot, in time order).
/// Throws ConfigError for bad options, and DataError when `hi` is too short for the rule
/// (adaptive: min_healthy_points + 1 points; fixed: baseline_points + consecutive_points) or
/// holds a non-finite value. A constant healthy segment (σ = 0) is allowed: exceedance is
/// strict, so a constant series never alarms and any rise above the constant does.
/// No FPT is a normal outcome: found = false.
FptResult DetectFpt(const std::vector<double>& hi, const FptOptions& options = {});

}  // namespace bt::fit
