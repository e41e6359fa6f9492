// Fitting an exponential degradation law to a trend y(t) (a defect size, or a feature such as
// RMS after the FPT), with parameter covariance, standard errors and 95 % intervals.
// Equations, identifiability, covariance and loss choices: docs/fit.md.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace bt::fit {

enum class DegradationLaw {
  /// Seed paper's law, A(t) = ζ·A0·exp(B·ζ·t) (+ φ if fit_offset). Fitted as
  /// y(t) = φ + c0·exp(c1·t) with c0 = ζ·A0 > 0 and c1 = B·ζ; ζ, A0, B are reported only when
  /// FitOptions::zeta is given (ζ and A0, and B and ζ, are not separable from y(t)).
  kSeedExponential,
  /// Gebraeel 2005 / MATLAB exponentialDegradationModel: h(t) = φ + θ·exp(β·t + ε − σ²/2),
  /// ε ~ N(0, σ²). φ, θ > 0 and β are fitted to the mean curve E[h] = φ + θ·exp(β·t) with
  /// weights 1/(θ·exp(β·t)); σ² is estimated from the log-space residuals.
  kGebraeel,
};

enum class RobustLoss { kNone, kHuber, kCauchy, kSoftL1 };

/// "seed-exponential", "gebraeel"; "none", "huber", "cauchy", "soft-l1".
const char* DegradationLawName(DegradationLaw law);
const char* RobustLossName(RobustLoss loss);

/// A starting point in physical units, for when the caller knows roughly where the answer is.
struct StartingPoint {
  double amplitude = 1.0;   ///< c0 (seed law) or θ (Gebraeel) [y unit]; > 0.
  double rate_per_s = 0.0;  ///< c1 or β [1/s].
  double offset = 0.0;      ///< φ [y unit]; used only when the law has an offset.
};

struct FitOptions {
  DegradationLaw law = DegradationLaw::kSeedExponential;
  /// Seed law only: fit the offset φ too. The Gebraeel law always fits φ.
  bool fit_offset = false;
  /// Seed law only: a fixed decay rate ζ in (0, 1). When given, A0 = c0/ζ and B = c1/ζ are
  /// reported as derived parameters; ζ itself is never fitted.
  std::optional<double> zeta;

  /// Robust loss on the standardized residual u = (y − model)/(s·w): Huber by default,
  /// because it keeps 95 % efficiency on Gaussian noise, bounds the pull of gross outliers, and
  /// is convex, so it adds no local minima (docs/fit.md §5).
  RobustLoss loss = RobustLoss::kHuber;
  /// Loss parameter in units of the noise scale s; unset = the usual 95 %-efficiency tuning
  /// constant (Huber 1.345, Cauchy 2.385, soft-L1 1.345). > 0.
  std::optional<double> loss_scale;

  /// Global initialisation: NLopt GN_DIRECT_L over the scaled rate plus a grid of starts, each
  /// refined by Ceres; the lowest robust cost wins. Off = only the log-linear guess and
  /// `initial_guess`.
  bool global_search = true;
  /// Bound on |rate·(t_max − t_min)| searched globally (a growth of up to e^30 over the data).
  double max_rate_span = 30.0;
  /// Extra local starts spread evenly over the rate range (global_search only). >= 0.
  int num_grid_starts = 6;
  std::optional<StartingPoint> initial_guess;

  int max_iterations = 200;  ///< Ceres iterations per start. >= 1.
  /// Robust noise-scale re-estimation passes (fit, MAD of residuals, refit). >= 1.
  int max_scale_passes = 4;

  std::string value_unit = "1";  ///< Unit of y, copied into ParameterEstimate::unit.

  /// Acceptance of the result as a *degradation* law (docs/fit.md §7). Off by default, because
  /// the fitter also serves decaying curves; GrowthLawOptions() turns both on.
  /// A rate <= 0 (the curve does not grow) makes the fit not usable.
  bool require_positive_rate = false;
  /// R² below this makes the fit not usable (the law explains too little of the trend).
  /// -infinity = no floor.
  double min_r_squared = -std::numeric_limits<double>::infinity();

  void Validate() const;  ///< Throws ConfigError naming the field, its value and the rule.
};

/// The R² floor of a degradation law (docs/fit.md §7): below it the residual scatter is more
/// than 84 % (sqrt(1 − 0.3)) of the trend's own spread, and an extrapolation follows the noise.
inline constexpr double kMinDegradationRSquared = 0.3;

/// FitOptions for a degradation law: require_positive_rate and min_r_squared =
/// kMinDegradationRSquared, everything else default. Calibrate and prognosis use it.
FitOptions GrowthLawOptions();

struct ParameterEstimate {
  enum class Kind {
    kFitted,   ///< Estimated directly; has a row in DegradationFit::covariance.
    kDerived,  ///< A function of fitted parameters; std_error by the delta method.
    kFixed,    ///< Given by the caller (ζ); std_error = 0.
    kNoise,    ///< A noise statistic (Gebraeel σ²), estimated from residuals after the fit.
  };
  std::string name;  ///< "c0", "c1", "phi", "zeta", "A0", "B", "theta", "beta", "sigma2".
  std::string unit;  ///< e.g. "m/s^2", "1/s", "1".
  Kind kind = Kind::kFitted;
  double value = 0.0;
  double std_error = 0.0;  ///< NaN when the covariance is not available.
  double ci95_low = 0.0;   ///< value ∓ t(0.975, n − p)·std_error.
  double ci95_high = 0.0;
};

enum class FitTermination { kConvergence, kNoConvergence, kFailure };

struct DegradationFit {
  DegradationLaw law = DegradationLaw::kSeedExponential;
  bool has_offset = false;

  /// Mean curve y(t) = offset + amplitude·exp(rate_per_s·t), physical units.
  double amplitude = 0.0;   ///< c0 or θ [y unit].
  double rate_per_s = 0.0;  ///< c1 or β [1/s].
  double offset = 0.0;      ///< φ [y unit]; 0 when !has_offset.

  /// The fitted parameters first (amplitude, rate, then offset), in `covariance` order, then
  /// fixed, derived and noise entries.
  std::vector<ParameterEstimate> params;
  /// Covariance of the fitted parameters (row-major, num_fitted × num_fitted); empty when not
  /// available.
  std::vector<std::vector<double>> covariance;
  int num_fitted = 0;

  double r_squared = 0.0;  ///< 1 − SSR/SST, unweighted, in y units.
  double rmse = 0.0;       ///< sqrt(SSR/n) [y unit].
  /// Noise scale s [y unit]: 1.4826·MAD of the residuals for robust losses, the RMS residual
  /// sqrt(SSR/(n − p)) for kNone. Gebraeel: at unit relative weight.
  double noise_scale = 0.0;
  int num_points = 0;
  int num_downweighted = 0;    ///< Points where the robust loss is below full weight (|u| > a).
  int degrees_of_freedom = 0;  ///< n − num_fitted.

  FitTermination termination = FitTermination::kFailure;
  std::string message;     ///< Solver message, or why the fit is unusable.
  int num_iterations = 0;  ///< Ceres iterations of the final solve.
  double final_cost = 0.0;
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 0.0;  ///< The loss parameter actually used, in units of s.
  /// Converged, finite, the covariance was computed, and the acceptance rules of FitOptions
  /// (positive rate, R² floor) hold. Callers must check it.
  bool usable = false;

  /// nullptr when there is no parameter `name`.
  const ParameterEstimate* FindParameter(std::string_view name) const;
};

/// Fits `options.law` to samples (t_s[i], y[i]). t_s must be finite and strictly increasing,
/// y finite, with equal lengths and at least num_fitted + 2 points, else DataError. Bad options
/// throw ConfigError. Non-convergence is reported in the result (usable = false), never thrown.
DegradationFit FitDegradation(const std::vector<double>& t_s, const std::vector<double>& y,
                              const FitOptions& options = {});

/// The fitted mean curve at t_s [y unit].
double Evaluate(const DegradationFit& fit, double t_s);

/// Pointwise 95 % interval of the mean curve at t_s (delta method on the fitted parameters'
/// covariance, t quantile with the fit's degrees of freedom). NaN bounds when the covariance is
/// not available.
std::pair<double, double> ConfidenceBand(const DegradationFit& fit, double t_s);

/// A few lines: law, termination, parameters with intervals, R², RMSE, points.
std::string BriefReport(const DegradationFit& fit);

}  // namespace bt::fit
