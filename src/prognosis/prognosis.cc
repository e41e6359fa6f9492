#include "prognosis/prognosis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/error.h"
#include "common/robust_stats.h"

namespace bt::prognosis {
namespace {

constexpr double kG = 9.80665;  // g → m/s²: calibrate's laws are in m/s².
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string F(double v, int digits = 4) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// Inverse of a symmetric 2×2 matrix; false when it is singular.
bool Invert(const double m[2][2], double out[2][2]) {
  const double det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
  if (!(std::abs(det) > 0) || !std::isfinite(det)) return false;
  out[0][0] = m[1][1] / det;
  out[1][1] = m[0][0] / det;
  out[0][1] = out[1][0] = -m[0][1] / det;
  return true;
}

// Variance of ln y about a + b·t.
double LogResidualVar(const std::vector<double>& t, const std::vector<double>& z, double a,
                      double b) {
  if (t.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  double ss = 0;
  for (std::size_t i = 0; i < t.size(); ++i) ss += std::pow(z[i] - a - b * t[i], 2);
  return ss / static_cast<double>(t.size() - 2);
}

// Standard normal CDF.
double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// P(T <= t) for the first passage of ln D by the log indicator at time t after the FPT
// (Gebraeel et al. 2005, eq. 9): Φ((m(t) − ln D)/sqrt(v(t))).
double FailureCdf(const Prediction& p, double log_d, double t) {
  const double m = p.log_amplitude + p.rate_per_s * t;
  const double v = p.cov[0][0] + 2 * t * p.cov[0][1] + t * t * p.cov[1][1] + p.log_noise_var;
  return Phi((m - log_d) / std::sqrt(std::max(v, 1e-300)));
}

// The first time after t0 (both after the FPT) where FailureCdf reaches q, by a geometric scan
// then bisection; +infinity when not reached within `horizon`.
double FirstPassageQuantile(const Prediction& p, double log_d, double t0, double q,
                            double horizon) {
  if (FailureCdf(p, log_d, t0) >= q) return t0;
  double lo = t0, step = 1.0;
  for (double hi = t0 + step; hi - t0 <= horizon; step *= 1.05, hi = t0 + step) {
    if (FailureCdf(p, log_d, hi) >= q) {
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (FailureCdf(p, log_d, mid) >= q ? hi : lo) = mid;
      }
      return hi;
    }
    lo = hi;
  }
  return kInf;
}

bool SameCondition(const ingest::OperatingCondition& a, const ingest::OperatingCondition& b,
                   double tol) {
  auto close = [tol](double x, double y) {
    return std::abs(x - y) <= tol * std::max(std::abs(x), std::abs(y));
  };
  return close(a.shaft_speed_hz, b.shaft_speed_hz) && close(a.radial_load_n, b.radial_load_n);
}

// The runs of `fleet` at `condition`, or the whole fleet when none is. `fleet` is not empty.
std::vector<const FleetRun*> AtCondition(const std::vector<FleetRun>& fleet,
                                         const ingest::OperatingCondition& condition, double tol) {
  std::vector<const FleetRun*> use;
  for (const auto& r : fleet)
    if (SameCondition(r.condition, condition, tol)) use.push_back(&r);
  if (use.empty())
    for (const auto& r : fleet) use.push_back(&r);
  return use;
}

// ln Φ(−w), finite far into the tail (erfc underflows only beyond w ≈ 37).
double LogUpperTail(double w) { return std::log(Phi(-w)); }

}  // namespace

void PredictOptions::Validate() const {
  auto fail = [](const std::string& field, double v, const std::string& rule) {
    throw ConfigError("PredictOptions::" + field + " = " + F(v) + "; must be " + rule);
  };
  if (!(std::isfinite(threshold_g) && threshold_g > 0))
    fail("threshold_g", threshold_g, "finite and > 0 (give --threshold-g; docs/prognosis.md)");
  if (min_degradation_points < 3) fail("min_degradation_points", min_degradation_points, ">= 3");
  if (!(condition_tolerance >= 0 && condition_tolerance < 1))
    fail("condition_tolerance", condition_tolerance, "in [0, 1)");
  if (!(horizon_s > 0)) fail("horizon_s", horizon_s, "> 0");
  fpt.Validate();
}

FleetRun FleetRunFromCalibration(const calibrate::Calibration& c, const std::string& source) {
  const fit::DegradationFit& law = c.indicator_law;
  FleetRun r;
  r.source = source;
  r.condition = c.run.condition;
  r.post_fpt_life_s =
      c.trend.snapshots.empty() ? 0 : c.trend.snapshots.back().time_s - c.fpt_time_s;
  if (!law.usable || law.covariance.size() < 2 || !(law.amplitude > 0))
    r.law_refusal = "the indicator law is not usable";
  else if (!(law.rate_per_s > 0))
    r.law_refusal = "the indicator law's rate " + F(law.rate_per_s) + " 1/s is not positive";
  else if (law.has_offset)
    r.law_refusal =
        "the indicator law has an offset (priors need the seed law without offset, "
        "calibrate's default)";
  if (!r.law_refusal.empty()) {
    // No law for the prior; the run still tells how long a bearing lived after its onset.
    if (!c.fpt.found || !(r.post_fpt_life_s > 0))
      throw DataError("'" + source + "': " + r.law_refusal +
                      " and the run has no post-FPT life, "
                      "so it cannot serve as a prior");
    r.has_law = false;
    return r;
  }
  r.log_amplitude = std::log(law.amplitude);
  r.rate_per_s = law.rate_per_s;
  // Delta method: a = ln c0, so d a / d c0 = 1/c0.
  r.cov[0][0] = law.covariance[0][0] / (law.amplitude * law.amplitude);
  r.cov[0][1] = r.cov[1][0] = law.covariance[0][1] / law.amplitude;
  r.cov[1][1] = law.covariance[1][1];
  std::vector<double> t, z;
  for (const auto& s : c.trend.snapshots) {
    if (s.time_s < c.fpt_time_s) continue;
    const double y = s.Channel(c.indicator_channel).rms_g * kG;
    if (!(y > 0)) continue;
    t.push_back(s.time_s - c.fpt_time_s);
    z.push_back(std::log(y));
  }
  r.log_noise_var = LogResidualVar(t, z, r.log_amplitude, r.rate_per_s);
  if (!std::isfinite(r.log_noise_var))
    throw DataError("'" + source +
                    "': fewer than 3 snapshots after the FPT; the noise of the law "
                    "cannot be estimated");
  return r;
}

Prior BuildPrior(const std::vector<FleetRun>& fleet, const ingest::OperatingCondition& condition,
                 double condition_tolerance) {
  std::vector<FleetRun> with_law;
  for (const auto& r : fleet)
    if (r.has_law) with_law.push_back(r);
  if (with_law.empty()) throw DataError("BuildPrior: no prior run with a usable law given");
  const std::vector<const FleetRun*> use = AtCondition(with_law, condition, condition_tolerance);
  Prior p;
  p.same_condition = SameCondition(use.front()->condition, condition, condition_tolerance);
  const double k = static_cast<double>(use.size());
  std::vector<double> noise;
  p.min_post_fpt_life_s = kInf;
  for (const FleetRun* r : use) {
    p.sources.push_back(r->source);
    p.mean[0] += r->log_amplitude / k;
    p.mean[1] += r->rate_per_s / k;
    noise.push_back(r->log_noise_var);
    p.min_post_fpt_life_s = std::min(p.min_post_fpt_life_s, r->post_fpt_life_s);
  }
  p.log_noise_var = Median(noise);
  // Σ0 = between-run covariance + mean within-run covariance + a floor F/k, F = diag(1, b̄²):
  // a fleet of one or two runs cannot show its own spread, so the prior allows a factor e on
  // c0 and 100 % on c1 (one standard deviation), shrinking as runs are added.
  for (const FleetRun* r : use) {
    const double d[2] = {r->log_amplitude - p.mean[0], r->rate_per_s - p.mean[1]};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        if (k > 1) p.cov[i][j] += d[i] * d[j] / (k - 1);
        p.cov[i][j] += r->cov[i][j] / k;
      }
  }
  p.cov[0][0] += 1.0 / k;
  p.cov[1][1] += p.mean[1] * p.mean[1] / k;
  return p;
}

LifeDistribution BuildLifeDistribution(const std::vector<FleetRun>& fleet,
                                       const ingest::OperatingCondition& condition,
                                       double condition_tolerance) {
  if (fleet.empty()) throw DataError("BuildLifeDistribution: no prior runs given");
  const std::vector<const FleetRun*> use = AtCondition(fleet, condition, condition_tolerance);
  LifeDistribution d;
  d.same_condition = SameCondition(use.front()->condition, condition, condition_tolerance);
  d.min_life_s = kInf;
  const double k = static_cast<double>(use.size());
  for (const FleetRun* r : use) {
    if (!(r->post_fpt_life_s > 0))
      throw DataError("'" + r->source + "': post-FPT life " + F(r->post_fpt_life_s) +
                      " s is not positive");
    d.sources.push_back(r->source);
    d.lives_s.push_back(r->post_fpt_life_s);
    d.log_mean += std::log(r->post_fpt_life_s) / k;
    d.min_life_s = std::min(d.min_life_s, r->post_fpt_life_s);
  }
  // Sample variance of ln L plus the floor 1/k (one standard deviation of a factor e, shrinking
  // as runs are added), the same assumption as the prior's floor on a: a fleet of one or two
  // runs cannot show its own spread.
  double var = 1.0 / k;
  if (k > 1)
    for (double l : d.lives_s) var += std::pow(std::log(l) - d.log_mean, 2) / (k - 1);
  d.log_sd = std::sqrt(var);
  return d;
}

double ConditionalRemainingLife(const LifeDistribution& life, double age_s, double q) {
  BT_DEMAND(q > 0 && q < 1 && life.log_sd > 0);
  // Survival S(x) = Φ(−w(x)), w(x) = (ln x − μ)/s. P(R <= r | L > age) = q
  // ⇔ S(age + r) = (1 − q)·S(age): solve ln Φ(−w) = ln(1 − q) + ln Φ(−w_age) for w >= w_age by
  // bisection in log space, which stays finite where S(age) itself is tiny.
  const double w_age = age_s > 0 ? (std::log(age_s) - life.log_mean) / life.log_sd : -40.0;
  const double target = std::log(1 - q) + LogUpperTail(w_age);
  if (!std::isfinite(target)) return kInf;
  double lo = w_age, hi = std::max(w_age, 0.0) + 1;
  while (LogUpperTail(hi) > target) {
    lo = hi;
    hi += 2;
    if (!std::isfinite(LogUpperTail(hi))) return kInf;
  }
  for (int k = 0; k < 80; ++k) {
    const double mid = 0.5 * (lo + hi);
    (LogUpperTail(mid) > target ? lo : hi) = mid;
  }
  return std::max(0.0, std::exp(life.log_mean + life.log_sd * hi) - std::max(age_s, 0.0));
}

double MeanIndicatorG(const Prediction& p, double t_s) {
  return std::exp(p.log_amplitude + p.rate_per_s * (t_s - p.fpt_s)) / kG;
}

double Phm2012Accuracy(double true_rul_s, double predicted_rul_s) {
  if (!std::isfinite(predicted_rul_s) || !(true_rul_s > 0)) return 0.0;
  const double er = 100.0 * (true_rul_s - predicted_rul_s) / true_rul_s;
  return er <= 0 ? std::exp(std::log(2.0) * er / 5.0) : std::exp(-std::log(2.0) * er / 20.0);
}

IndicatorTrend DetectIndicator(const calibrate::FeatureTrend& trend, const PredictOptions& options,
                               const std::string& where) {
  const auto& snaps = trend.snapshots;
  const std::size_t needed = static_cast<std::size_t>(options.fpt.min_healthy_points) + 1 +
                             static_cast<std::size_t>(options.min_degradation_points);
  if (snaps.size() < needed)
    throw DataError(where + ": only " + std::to_string(snaps.size()) +
                    " snapshots; a prediction "
                    "needs at least " +
                    std::to_string(needed) +
                    " (min_healthy_points + 1 of "
                    "the FPT rule, then min_degradation_points)");
  for (std::size_t i = 1; i < snaps.size(); ++i)
    if (!(snaps[i].time_s > snaps[i - 1].time_s))
      throw DataError(where + ": snapshot times are not increasing at '" + snaps[i].file + "'");
  IndicatorTrend h;
  // The channel that stands highest now against its start, unless one is named.
  double best = -kInf;
  for (const auto& ch : snaps.front().channels) {
    std::vector<double> r;
    for (const auto& s : snaps) r.push_back(s.Channel(ch.channel).rms_g);
    const std::size_t head = std::max<std::size_t>(1, r.size() / 5),
                      tail = std::min<std::size_t>(5, r.size());
    const double start = Median(std::vector<double>(r.begin(), r.begin() + head));
    const double rise = Median(std::vector<double>(r.end() - tail, r.end())) / start;
    if (options.channel.empty() ? rise > best : ch.channel == options.channel) {
      best = rise;
      h.channel = ch.channel;
      h.rms_g = r;
    }
  }
  if (h.channel.empty())
    throw ConfigError(where + ": channel '" + options.channel + "' is not in the run (snapshot '" +
                      snaps.front().file + "')");
  for (const auto& s : snaps) h.time_s.push_back(s.time_s);
  h.fpt = fit::DetectFpt(h.rms_g, options.fpt);
  return h;
}

Prediction Predict(const calibrate::FeatureTrend& trend,
                   const ingest::OperatingCondition& condition, const std::vector<FleetRun>& fleet,
                   const PredictOptions& options, const std::string& where) {
  options.Validate();
  const auto& snaps = trend.snapshots;
  IndicatorTrend h = DetectIndicator(trend, options, where);
  Prediction p;
  p.threshold_g = options.threshold_g;
  p.channel = h.channel;
  p.indicator_g = std::move(h.rms_g);
  p.time_s = std::move(h.time_s);
  p.fpt = h.fpt;
  p.t_prediction_s = snaps.back().time_s;

  const bool with_fleet = !fleet.empty();
  const bool with_prior =
      std::any_of(fleet.begin(), fleet.end(), [](const FleetRun& r) { return r.has_law; });
  if (with_prior) p.prior = BuildPrior(fleet, condition, options.condition_tolerance);
  if (with_fleet) p.life = BuildLifeDistribution(fleet, condition, options.condition_tolerance);

  if (!p.fpt.found) {
    std::string bound =
        "no lower bound can be given without --prior (the post-FPT life of "
        "other runs)";
    if (with_fleet)
      bound = "RUL at least " + F(p.life.min_life_s) +
              " s (the shortest post-FPT "
              "life of the " +
              std::to_string(p.life.sources.size()) + " prior run(s))";
    throw DataError(where + ": healthy at " + F(p.t_prediction_s) +
                    " s: no first predicting "
                    "time yet (the RMS of channel '" +
                    p.channel +
                    "' stays in its healthy "
                    "band, rule " +
                    p.fpt.rule + "); " + bound + ". No prediction is written.");
  }
  const std::size_t k0 = p.fpt.index, n = snaps.size();
  p.fpt_s = snaps[k0].time_s;
  p.num_degradation_points = static_cast<int>(n - k0);
  const int min_points = with_prior ? 2 : options.min_degradation_points;
  if (p.num_degradation_points < min_points)
    throw DataError(where + ": the FPT is at snapshot '" + snaps[k0].file + "', leaving only " +
                    std::to_string(p.num_degradation_points) +
                    " snapshot(s) of degradation (at "
                    "least " +
                    std::to_string(min_points) + " are needed" +
                    (with_prior ? "" : "; a --prior lowers this to 2") + ")");

  // Threshold on the RMS: the amplitude rule divided by the crest factor after the FPT.
  std::vector<double> crest, t, z;
  for (std::size_t i = k0; i < n; ++i) {
    const auto& c = snaps[i].Channel(p.channel);
    if (c.rms_g > 0) crest.push_back(c.peak_g / c.rms_g);
    if (!(c.rms_g > 0)) continue;
    t.push_back(snaps[i].time_s - p.fpt_s);
    z.push_back(std::log(c.rms_g * kG));
  }
  if (t.size() < 2) throw DataError(where + ": fewer than 2 positive RMS values after the FPT");
  p.crest_factor = Median(crest);
  p.threshold_rms_g = p.threshold_g / p.crest_factor;
  const double now_g = p.indicator_g.back();
  if (now_g >= p.threshold_rms_g)
    throw DataError(where + ": the failure threshold " + F(p.threshold_g) + " g (RMS " +
                    F(p.threshold_rms_g) + " g at the crest factor " + F(p.crest_factor) +
                    ") is at or below the current level (RMS " + F(now_g) + " g at '" +
                    snaps.back().file + "'): the bearing has failed by this rule");

  // Ordinary least squares in log space (X = [1, t]), then the conjugate Gaussian update.
  const double m = static_cast<double>(t.size());
  double st = 0, stt = 0, sz = 0, stz = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i], stt += t[i] * t[i], sz += z[i], stz += t[i] * z[i];
  }
  const double xtx[2][2] = {{m, st}, {st, stt}};
  const double xtz[2] = {sz, stz};
  double xtx_inv[2][2] = {{0, 0}, {0, 0}};
  const bool ols_ok = Invert(xtx, xtx_inv);
  double ols[2] = {0, 0};
  if (ols_ok) {
    ols[0] = xtx_inv[0][0] * xtz[0] + xtx_inv[0][1] * xtz[1];
    ols[1] = xtx_inv[1][0] * xtz[0] + xtx_inv[1][1] * xtz[1];
  }
  const double data_noise = ols_ok ? LogResidualVar(t, z, ols[0], ols[1]) : kInf;
  // σ²: the data's own once they can tell it (5 points), else the fleet's.
  double noise = data_noise;
  if (with_prior && !(t.size() >= 5 && std::isfinite(data_noise))) noise = p.prior.log_noise_var;
  if (!(std::isfinite(noise) && noise > 0))
    throw DataError(where + ": the noise of the law cannot be estimated from " +
                    std::to_string(t.size()) + " post-FPT points");
  p.log_noise_var = noise;
  if (with_prior) {
    double prior_prec[2][2], post_prec[2][2];
    if (!Invert(p.prior.cov, prior_prec)) throw DataError("the prior covariance is singular");
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) post_prec[i][j] = prior_prec[i][j] + xtx[i][j] / noise;
    if (!Invert(post_prec, p.cov)) throw DataError(where + ": the posterior is singular");
    double rhs[2];
    for (int i = 0; i < 2; ++i)
      rhs[i] =
          prior_prec[i][0] * p.prior.mean[0] + prior_prec[i][1] * p.prior.mean[1] + xtz[i] / noise;
    p.log_amplitude = p.cov[0][0] * rhs[0] + p.cov[0][1] * rhs[1];
    p.rate_per_s = p.cov[1][0] * rhs[0] + p.cov[1][1] * rhs[1];
    p.used_prior = true;
  } else {
    if (!ols_ok) throw DataError(where + ": the post-FPT times do not determine a rate");
    p.log_amplitude = ols[0];
    p.rate_per_s = ols[1];
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) p.cov[i][j] = noise * xtx_inv[i][j];
  }
  // R² of the mean curve in y units, like FitDegradation's.
  double mean_y = 0, ssr = 0, sst = 0;
  for (double v : z) mean_y += std::exp(v) / m;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double y = std::exp(z[i]);
    ssr += std::pow(y - std::exp(p.log_amplitude + p.rate_per_s * t[i]), 2);
    sst += (y - mean_y) * (y - mean_y);
  }
  p.r_squared = sst > 0 ? 1 - ssr / sst : 0;

  // Acceptance as a degradation law (docs/fit.md §7). With a prior, R² is judged only when the
  // data, not the prior, determine the rate (their precision on b is the larger): otherwise
  // the prior carries the law and the few points' R² says nothing about it.
  if (!(p.rate_per_s > 0))
    p.law_refusal = "no degradation trend: the rate after the FPT is " + F(p.rate_per_s) +
                    " 1/s (not positive); no RUL can be extrapolated";
  bool judge_r2 = !with_prior;
  if (with_prior) {
    double prior_prec[2][2];
    judge_r2 = !Invert(p.prior.cov, prior_prec) || xtx[1][1] / p.log_noise_var > prior_prec[1][1];
  }
  if (p.law_refusal.empty() && judge_r2 && p.r_squared < fit::kMinDegradationRSquared)
    p.law_refusal =
        "no degradation trend: the law explains too little of the RMS after the FPT "
        "(R^2 = " +
        F(p.r_squared) + ", floor " + F(fit::kMinDegradationRSquared) + ", docs/fit.md section 7)";
  if (!p.law_refusal.empty()) {
    if (!with_fleet) throw DataError(where + ": " + p.law_refusal);
    // No law to extrapolate: the fleet's remaining life given survival to this age (§4b).
    p.law_usable = false;
    p.estimate = kFleetReliabilityEstimate;
    const double age = p.t_prediction_s - p.fpt_s;
    p.lower95_s = ConditionalRemainingLife(p.life, age, 0.025);
    p.rul_s = ConditionalRemainingLife(p.life, age, 0.5);
    p.upper95_s = ConditionalRemainingLife(p.life, age, 0.975);
    if (!std::isfinite(p.rul_s))
      throw DataError(where + ": " + p.law_refusal + "; the age " + F(age) +
                      " s after the FPT "
                      "lies beyond the fleet's life distribution");
    p.notes.push_back("fleet reliability estimate, not a law extrapolation: " + p.law_refusal +
                      "; RUL = remaining life of a log-normal fitted to the post-FPT lives of " +
                      std::to_string(p.life.sources.size()) + " prior run(s), given survival to " +
                      F(age) + " s after the FPT");
    if (!p.life.same_condition)
      p.notes.push_back(
          "no prior run shares this operating condition; the life distribution is "
          "the whole fleet's");
    return p;
  }

  const double log_d = std::log(p.threshold_rms_g * kG);
  const double t0 = p.t_prediction_s - p.fpt_s;
  const double lo = FirstPassageQuantile(p, log_d, t0, 0.025, options.horizon_s);
  const double med = FirstPassageQuantile(p, log_d, t0, 0.5, options.horizon_s);
  const double hi = FirstPassageQuantile(p, log_d, t0, 0.975, options.horizon_s);
  p.lower95_s = lo - t0;
  p.rul_s = med - t0;
  p.upper95_s = hi - t0;
  if (!std::isfinite(p.rul_s))
    throw DataError(where + ": the law does not reach the threshold within " +
                    F(options.horizon_s) + " s");
  if (!std::isfinite(p.upper95_s))
    p.notes.push_back(
        "the upper 95% bound is unbounded: the rate is too uncertain to rule out "
        "that the threshold is never reached");
  if (with_prior && !p.prior.same_condition)
    p.notes.push_back("no prior run shares this operating condition; the prior is the whole fleet");
  return p;
}

}  // namespace bt::prognosis
