#include "fit/fpt.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"

namespace bt::fit {
namespace {

// Running mean and sample variance (Welford), plus min and max so that a constant segment
// gives exactly μ = value, σ = 0 (a rounded mean could otherwise sit one ulp below the value
// and turn a flat series into an alarm).
class RunningStats {
 public:
  void Add(double x) {
    ++n_;
    const double delta = x - mean_;
    mean_ += delta / static_cast<double>(n_);
    m2_ += delta * (x - mean_);
    min_ = n_ == 1 ? x : std::min(min_, x);
    max_ = n_ == 1 ? x : std::max(max_, x);
  }
  double mean() const { return min_ == max_ ? min_ : mean_; }
  double std() const {
    if (n_ < 2 || min_ == max_) return 0.0;
    return std::sqrt(std::max(m2_, 0.0) / static_cast<double>(n_ - 1));
  }

 private:
  long n_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
  double min_ = 0.0;
  double max_ = 0.0;
};

template <typename T>
void RequireAtLeast(const char* field, T value, T minimum) {
  if (value < minimum) {
    std::ostringstream os;
    os << "FptOptions::" << field << " = " << value << "; must be >= " << minimum;
    throw ConfigError(os.str());
  }
}

// True when hi[first .. first+count-1] all exceed `threshold` (and all exist).
bool AllExceed(const std::vector<double>& hi, std::size_t first, std::size_t count,
               double threshold) {
  if (first + count > hi.size()) return false;
  for (std::size_t j = first; j < first + count; ++j) {
    if (!(hi[j] > threshold)) return false;
  }
  return true;
}

// True when at least `fraction` of hi[first..end] exceed `threshold` (degradation persists).
bool Persists(const std::vector<double>& hi, std::size_t first, double threshold, double fraction) {
  std::size_t above = 0;
  for (std::size_t j = first; j < hi.size(); ++j) above += hi[j] > threshold ? 1 : 0;
  return static_cast<double>(above) >= fraction * static_cast<double>(hi.size() - first);
}

void SetStats(const RunningStats& stats, double m, FptResult* result) {
  result->healthy_mean = stats.mean();
  result->healthy_std = stats.std();
  result->threshold = result->healthy_mean + m * result->healthy_std;
}

FptResult DetectAdaptive(const std::vector<double>& hi, const FptOptions& options) {
  FptResult result;
  result.rule = FptRuleName(options.rule);
  const auto min_healthy = static_cast<std::size_t>(options.min_healthy_points);
  RunningStats stats;
  for (std::size_t j = 0; j < min_healthy; ++j) stats.Add(hi[j]);

  std::size_t run_length = static_cast<std::size_t>(options.initial_run_length);  // l + 1
  int consecutive_alarms = 0;
  std::size_t run_start = 0;
  FptResult at_run_start;  // Statistics at the first alarm of the current run.
  for (std::size_t i = min_healthy; i < hi.size(); ++i) {
    // Here `stats` covers hi[0 .. i-1], i.e. all points before the candidate i.
    const double threshold = stats.mean() + options.sigma_multiplier * stats.std();
    if (AllExceed(hi, i, run_length, threshold)) {
      ++result.alarms;
      if (consecutive_alarms == 0) {
        run_start = i;
        SetStats(stats, options.sigma_multiplier, &at_run_start);
      }
      ++consecutive_alarms;
      ++run_length;  // l grows after every alarm, so that the next one is harder.
      if (consecutive_alarms >= options.required_alarms &&
          !Persists(hi, run_start, at_run_start.threshold, options.min_persistence_fraction)) {
        ++result.transients;  // A blip: the indicator fell back; keep searching after it.
        consecutive_alarms = 0;
      } else if (consecutive_alarms >= options.required_alarms) {
        result.found = true;
        result.index = run_start;
        result.healthy_mean = at_run_start.healthy_mean;
        result.healthy_std = at_run_start.healthy_std;
        result.threshold = at_run_start.threshold;
        return result;
      }
    } else {
      consecutive_alarms = 0;  // The run is broken; l keeps its value.
    }
    stats.Add(hi[i]);
  }
  SetStats(stats, options.sigma_multiplier, &result);  // Whole series when not found.
  return result;
}

FptResult DetectFixed(const std::vector<double>& hi, const FptOptions& options) {
  FptResult result;
  result.rule = FptRuleName(options.rule);
  const auto n_base = static_cast<std::size_t>(options.baseline_points);
  const auto k = static_cast<std::size_t>(options.consecutive_points);
  RunningStats stats;
  for (std::size_t j = 0; j < n_base; ++j) stats.Add(hi[j]);
  SetStats(stats, options.sigma_multiplier, &result);
  for (std::size_t i = n_base; i + k <= hi.size(); ++i) {
    if (!(hi[i] > result.threshold)) continue;
    ++result.alarms;
    if (AllExceed(hi, i, k, result.threshold)) {
      if (!Persists(hi, i, result.threshold, options.min_persistence_fraction)) {
        ++result.transients;
        continue;
      }
      result.found = true;
      result.index = i;
      return result;
    }
  }
  return result;
}

}  // namespace

const char* FptRuleName(FptRule rule) {
  switch (rule) {
    case FptRule::kAdaptive3Sigma:
      return "adaptive-3sigma";
    case FptRule::kFixedBaseline:
      return "fixed-baseline";
  }
  return "unknown";
}

FptOptions PersistentFptOptions() {
  FptOptions o;
  o.min_persistence_fraction = 0.5;
  return o;
}

void FptOptions::Validate() const {
  if (!(std::isfinite(sigma_multiplier) && sigma_multiplier >= 0.0)) {
    std::ostringstream os;
    os << "FptOptions::sigma_multiplier = " << sigma_multiplier << "; must be finite and >= 0";
    throw ConfigError(os.str());
  }
  if (!(min_persistence_fraction >= 0.0 && min_persistence_fraction <= 1.0)) {
    std::ostringstream os;
    os << "FptOptions::min_persistence_fraction = " << min_persistence_fraction
       << "; must be in [0, 1]";
    throw ConfigError(os.str());
  }
  RequireAtLeast("min_healthy_points", min_healthy_points, 2);
  RequireAtLeast("initial_run_length", initial_run_length, 1);
  RequireAtLeast("required_alarms", required_alarms, 1);
  RequireAtLeast("baseline_points", baseline_points, 2);
  RequireAtLeast("consecutive_points", consecutive_points, 1);
  if (rule != FptRule::kAdaptive3Sigma && rule != FptRule::kFixedBaseline) {
    throw ConfigError("FptOptions::rule = " + std::to_string(static_cast<int>(rule)) +
                      "; must be kAdaptive3Sigma or kFixedBaseline");
  }
}

FptResult DetectFpt(const std::vector<double>& hi, const FptOptions& options) {
  options.Validate();
  const std::size_t needed =
      options.rule == FptRule::kAdaptive3Sigma
          ? static_cast<std::size_t>(options.min_healthy_points) + 1
          : static_cast<std::size_t>(options.baseline_points + options.consecutive_points);
  if (hi.size() < needed) {
    std::ostringstream os;
    os << "DetectFpt: health indicator has " << hi.size() << " points; rule "
       << FptRuleName(options.rule) << " needs at least " << needed
       << (options.rule == FptRule::kAdaptive3Sigma ? " (min_healthy_points + 1)"
                                                    : " (baseline_points + consecutive_points)");
    throw DataError(os.str());
  }
  for (std::size_t i = 0; i < hi.size(); ++i) {
    if (!std::isfinite(hi[i])) {
      std::ostringstream os;
      os << "DetectFpt: health indicator value " << i << " is " << hi[i] << "; must be finite";
      throw DataError(os.str());
    }
  }
  return options.rule == FptRule::kAdaptive3Sigma ? DetectAdaptive(hi, options)
                                                  : DetectFixed(hi, options);
}

}  // namespace bt::fit
