// prognosis: remaining useful life (RUL) from the degradation law, with a 95 % interval, and a
// Bayesian prior on the law from the calibrations of other runs (Gebraeel et al. 2005).
//
//   feature trend → indicator channel → FPT → log-linear law ln y = a + b·(t − t_FPT) + ε on the
//   RMS after the FPT, updated from a fleet prior → first passage of the failure threshold.
//
// Model, threshold, interval and the measured scores: docs/prognosis.md.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "calibrate/calibrate.h"
#include "calibrate/feature_trend.h"
#include "fit/fpt.h"
#include "ingest/recording.h"

namespace bt::prognosis {

/// One prior run: the law calibrate fitted to it, in the log-linear parameters of the model.
struct FleetRun {
  std::string source;  ///< The calibration file (or a name in tests).
  ingest::OperatingCondition condition;
  double log_amplitude = 0;             ///< a = ln c0, c0 in m/s² at the run's FPT.
  double rate_per_s = 0;                ///< b = c1 [1/s].
  double cov[2][2] = {{0, 0}, {0, 0}};  ///< Of (a, b), from the fit's covariance (delta method).
  double log_noise_var = 0;             ///< σ²: variance of ln y about the law after the FPT.
  double post_fpt_life_s = 0;           ///< Last snapshot time − FPT time.
  /// false: the run's law is not usable (flat, falling, offset); it gives its post-FPT life to
  /// the fleet's life distribution but nothing to the prior on (a, b).
  bool has_law = true;
  std::string law_refusal;  ///< Why has_law is false.
};

/// A run whose indicator law is unusable or not growing gives a life-only run (has_law false);
/// DataError naming `source` when it has no FPT or no post-FPT life either.
FleetRun FleetRunFromCalibration(const calibrate::Calibration& c, const std::string& source);

/// The fleet's post-FPT lives L as a log-normal: ln L ~ N(log_mean, log_sd²), for the
/// reliability estimate of a run without a usable law (docs/prognosis.md §4b).
struct LifeDistribution {
  std::vector<std::string> sources;
  std::vector<double> lives_s;
  bool same_condition = false;  ///< false: no run at this condition, the whole fleet.
  double log_mean = 0;          ///< Mean of ln L.
  double log_sd = 0;            ///< sqrt(sample variance of ln L + 1/k).
  double min_life_s = 0;
};

/// From every run of `fleet` (with or without a law) at `condition`, else the whole fleet.
/// DataError when `fleet` is empty.
LifeDistribution BuildLifeDistribution(const std::vector<FleetRun>& fleet,
                                       const ingest::OperatingCondition& condition,
                                       double condition_tolerance);

/// Quantile q of the remaining life R of a unit that has survived to age_s under `life`:
/// P(R <= r | L > age_s) = q. +infinity when the age lies beyond what the double range resolves.
double ConditionalRemainingLife(const LifeDistribution& life, double age_s, double q);

/// The prior on (a, b) built from the fleet's runs with a law (has_law) for one operating
/// condition.
struct Prior {
  std::vector<std::string> sources;  ///< The runs it was built from.
  bool same_condition = false;       ///< false: no run at this condition, the whole fleet.
  double mean[2] = {0, 0};
  double cov[2][2] = {{0, 0}, {0, 0}};
  double log_noise_var = 0;        ///< Median σ² of the runs.
  double min_post_fpt_life_s = 0;  ///< Shortest post-FPT life: the healthy lower bound.
};

struct PredictOptions {
  /// Indicator channel; "" = the channel whose RMS at the end (median of the last 5 snapshots)
  /// stands highest above its start (median of the first 20 %).
  std::string channel;
  /// Failure: the vibration amplitude (peak) exceeds this [g]. > 0.
  double threshold_g = 0;
  fit::FptOptions fpt = fit::PersistentFptOptions();
  /// Post-FPT snapshots needed without a prior (with a prior, 2 are enough: it dominates).
  int min_degradation_points = 5;
  /// Runs whose speed and load both lie within this relative distance share a condition.
  double condition_tolerance = 0.05;
  /// The first-passage search stops at this many seconds after the prediction time; a quantile
  /// not reached by then is reported as unbounded.
  double horizon_s = 1e8;
  void Validate() const;  ///< ConfigError naming the field.
};

/// How the RUL was obtained.
inline constexpr const char* kGrowthLawEstimate = "growth_law";
/// The law was refused (no growth); the RUL is the fleet's conditional remaining life.
inline constexpr const char* kFleetReliabilityEstimate = "fleet_reliability";

struct Prediction {
  std::string estimate = kGrowthLawEstimate;
  bool law_usable = true;   ///< false with the fleet reliability estimate.
  std::string law_refusal;  ///< Why the law is not usable.
  LifeDistribution life;    ///< Filled when a fleet is given.
  std::string channel;
  std::vector<double> time_s;       ///< Snapshot times.
  std::vector<double> indicator_g;  ///< RMS of the channel [g].
  fit::FptResult fpt;
  double fpt_s = 0;
  double t_prediction_s = 0;   ///< Time of the last snapshot.
  double threshold_g = 0;      ///< Failure amplitude [g].
  double crest_factor = 0;     ///< Median peak/RMS after the FPT.
  double threshold_rms_g = 0;  ///< threshold_g / crest_factor: the RMS at failure.
  int num_degradation_points = 0;
  /// Posterior (or, without a prior, least-squares) law ln y = a + b·(t − fpt_s), y in m/s².
  double log_amplitude = 0, rate_per_s = 0;
  double cov[2][2] = {{0, 0}, {0, 0}};
  double log_noise_var = 0;
  double r_squared = 0;  ///< Of the mean curve against the post-FPT RMS [m/s²].
  bool used_prior = false;
  Prior prior;
  /// RUL = failure time − t_prediction_s: median and 95 % interval of the first passage;
  /// +infinity when the quantile is not reached within horizon_s.
  double rul_s = 0, lower95_s = 0, upper95_s = 0;
  std::vector<std::string> notes;
};

/// The indicator of a run: its channel, RMS series and FPT (found or not).
struct IndicatorTrend {
  std::string channel;
  std::vector<double> time_s;  ///< Snapshot times.
  std::vector<double> rms_g;   ///< RMS of the channel [g].
  fit::FptResult fpt;
};

/// The first step of Predict: channel choice (PredictOptions::channel) and FPT. DataError for
/// too few snapshots or non-increasing times.
IndicatorTrend DetectIndicator(const calibrate::FeatureTrend& trend, const PredictOptions& options,
                               const std::string& where);

/// The prior for `condition` from the runs of `fleet` with a law (docs/prognosis.md §3).
/// DataError when there is none.
Prior BuildPrior(const std::vector<FleetRun>& fleet, const ingest::OperatingCondition& condition,
                 double condition_tolerance);

/// The prediction at the last snapshot of `trend`. `where` names the run in messages.
/// DataError for too few snapshots, no FPT ("healthy", with the lower bound the fleet gives),
/// no degradation trend (rate <= 0 or R² below the floor) without a fleet (with one, the
/// estimate is the fleet's conditional remaining life, law_usable false), and a threshold at or
/// below the current level.
Prediction Predict(const calibrate::FeatureTrend& trend,
                   const ingest::OperatingCondition& condition, const std::vector<FleetRun>& fleet,
                   const PredictOptions& options, const std::string& where);

/// The fitted mean indicator at run time t_s [g].
double MeanIndicatorG(const Prediction& p, double t_s);

/// The PHM 2012 accuracy of one prediction: Er = 100·(true − predicted)/true, A = exp(ln 2·Er/5)
/// for Er <= 0 (late), exp(−ln 2·Er/20) for Er > 0 (early). 0 for a non-finite prediction.
double Phm2012Accuracy(double true_rul_s, double predicted_rul_s);

}  // namespace bt::prognosis
