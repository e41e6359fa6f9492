#include "fit/fit_degradation.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/Core>

#include "common/error.h"
#include "common/robust_stats.h"
#include "fit/internal/degradation_model.h"
#include "fit/internal/initial_guess.h"

namespace bt::fit {
namespace {

using internal::ScaledData;
using internal::WorkingPoint;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Floor of the noise scale in ỹ units (ỹ = y/max|y|), so that noise-free data still give a
// finite standardized residual.
constexpr double kMinScaledNoise = 1e-9;

// The usual 95 %-efficiency tuning constants (Huber 1981; Holland & Welsch 1977 for Cauchy).
double DefaultLossScale(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone:
      return 1.0;  // Unused.
    case RobustLoss::kHuber:
      return 1.345;
    case RobustLoss::kCauchy:
      return 2.385;
    case RobustLoss::kSoftL1:
      return 1.345;
  }
  return 1.0;
}

std::unique_ptr<ceres::LossFunction> MakeLoss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::kNone:
      return nullptr;
    case RobustLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case RobustLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
    case RobustLoss::kSoftL1:
      return std::make_unique<ceres::SoftLOneLoss>(scale);
  }
  return nullptr;
}

FitTermination ToTermination(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      return FitTermination::kConvergence;
    case ceres::NO_CONVERGENCE:
      return FitTermination::kNoConvergence;
    default:
      return FitTermination::kFailure;
  }
}

// One robust least-squares problem: fixed data, noise scale and loss.
class Solver {
 public:
  Solver(const ScaledData& data, bool has_offset, double noise_scaled, RobustLoss loss,
         double loss_scale, int max_iterations)
      : data_(data),
        has_offset_(has_offset),
        noise_scaled_(noise_scaled),
        loss_(MakeLoss(loss, loss_scale)),
        max_iterations_(max_iterations) {}

  struct Outcome {
    WorkingPoint x;
    double cost = std::numeric_limits<double>::infinity();
    ceres::TerminationType termination = ceres::FAILURE;
    std::string message;
    int iterations = 0;
    bool usable = false;  // Converged, finite.
  };

  Outcome Solve(const WorkingPoint& start) const {
    double x[3] = {start.a, start.k, start.phi};
    auto problem = BuildProblem(x);
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.num_threads = 1;
    options.max_num_iterations = max_iterations_;
    options.function_tolerance = 1e-12;
    options.gradient_tolerance = 1e-12;
    options.parameter_tolerance = 1e-12;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(options, problem.get(), &summary);
    Outcome out;
    out.x = {x[0], x[1], has_offset_ ? x[2] : 0.0};
    out.cost = summary.final_cost;
    out.termination = summary.termination_type;
    out.message = summary.message;
    out.iterations = static_cast<int>(summary.iterations.size());
    out.usable = summary.termination_type == ceres::CONVERGENCE &&
                 std::isfinite(summary.final_cost) && std::isfinite(x[0]) && std::isfinite(x[1]) &&
                 std::isfinite(x[2]);
    return out;
  }

  // (JᵀJ)⁻¹ of the standardized residuals at x (loss not applied: the robust correction is
  // done by the caller with Huber's formula). Empty on failure (e.g. rank deficiency).
  Eigen::MatrixXd InverseGaussNewton(const WorkingPoint& at) const {
    double x[3] = {at.a, at.k, at.phi};
    auto problem = BuildProblem(x);
    ceres::Covariance::Options options;
    options.algorithm_type = ceres::DENSE_SVD;
    options.apply_loss_function = false;
    options.num_threads = 1;
    ceres::Covariance covariance(options);
    std::vector<std::pair<const double*, const double*>> blocks = {{x, x}};
    if (!covariance.Compute(blocks, problem.get())) return {};
    const int p = num_params();
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(p, p);
    if (!covariance.GetCovarianceBlock(x, x, c.data())) return {};
    return c;
  }

  // Standardized residuals u_i at x.
  std::vector<double> Residuals(const WorkingPoint& at) const {
    std::vector<double> u(data_.y.size());
    for (std::size_t i = 0; i < u.size(); ++i) {
      double model = std::exp(at.a + at.k * data_.tau[i]);
      if (has_offset_) model += at.phi;
      u[i] = (data_.y[i] - model) * data_.inv_w[i] / noise_scaled_;
    }
    return u;
  }

  const ceres::LossFunction* loss() const { return loss_.get(); }
  int num_params() const { return has_offset_ ? 3 : 2; }

 private:
  std::unique_ptr<ceres::Problem> BuildProblem(double* x) const {
    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    auto problem = std::make_unique<ceres::Problem>(problem_options);
    for (std::size_t i = 0; i < data_.y.size(); ++i) {
      const double inv_sd = data_.inv_w[i] / noise_scaled_;
      ceres::CostFunction* cost = nullptr;
      if (has_offset_) {
        cost = new ceres::AutoDiffCostFunction<internal::ExponentialResidual<3>, 1, 3>(
            new internal::ExponentialResidual<3>(data_.tau[i], data_.y[i], inv_sd));
      } else {
        cost = new ceres::AutoDiffCostFunction<internal::ExponentialResidual<2>, 1, 2>(
            new internal::ExponentialResidual<2>(data_.tau[i], data_.y[i], inv_sd));
      }
      problem->AddResidualBlock(cost, loss_.get(), x);
    }
    return problem;
  }

  const ScaledData& data_;
  const bool has_offset_;
  const double noise_scaled_;
  const std::unique_ptr<ceres::LossFunction> loss_;
  const int max_iterations_;
};

// ψ(u) = ρ'(u²)·u and ψ'(u) = ρ'(u²) + 2u²ρ''(u²) for Ceres's ρ(s), s = u².
void Psi(const ceres::LossFunction* loss, double u, double* psi, double* dpsi) {
  if (loss == nullptr) {
    *psi = u;
    *dpsi = 1.0;
    return;
  }
  double rho[3];
  loss->Evaluate(u * u, rho);
  *psi = rho[1] * u;
  *dpsi = rho[1] + 2.0 * u * u * rho[2];
}

// Huber (1981, Robust Statistics, §7.6) covariance of an M-estimator in regression:
//   Cov = K² · [Σψ(u)²/(n − p)] / [mean ψ'(u)]² · (JᵀJ)⁻¹,   K = 1 + (p/n)·var(ψ')/mean(ψ')².
// For the plain least squares loss it is the usual σ̂²·(JᵀJ)⁻¹ with σ̂² = SSR/(n − p).
// Returns the factor multiplying (JᵀJ)⁻¹, or NaN when mean ψ' <= 0.
double HuberCovarianceFactor(const ceres::LossFunction* loss, const std::vector<double>& u, int p) {
  const double n = static_cast<double>(u.size());
  double sum_psi2 = 0, sum_dpsi = 0, sum_dpsi2 = 0;
  for (double ui : u) {
    double psi, dpsi;
    Psi(loss, ui, &psi, &dpsi);
    sum_psi2 += psi * psi;
    sum_dpsi += dpsi;
    sum_dpsi2 += dpsi * dpsi;
  }
  const double mean_dpsi = sum_dpsi / n;
  if (!(mean_dpsi > 0)) return kNaN;
  const double var_dpsi = std::max(sum_dpsi2 / n - mean_dpsi * mean_dpsi, 0.0);
  const double k = 1.0 + (p / n) * var_dpsi / (mean_dpsi * mean_dpsi);
  return k * k * (sum_psi2 / (n - p)) / (mean_dpsi * mean_dpsi);
}

void ValidateData(const std::vector<double>& t_s, const std::vector<double>& y, int p) {
  if (t_s.size() != y.size()) {
    throw DataError("FitDegradation: t_s has " + std::to_string(t_s.size()) + " points but y has " +
                    std::to_string(y.size()) + "; they must have equal lengths");
  }
  const std::size_t needed = static_cast<std::size_t>(p) + 2;
  if (y.size() < needed) {
    throw DataError("FitDegradation: " + std::to_string(y.size()) + " points; this law fits " +
                    std::to_string(p) + " parameters and needs at least " + std::to_string(needed));
  }
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(t_s[i]) || !std::isfinite(y[i])) {
      std::ostringstream os;
      os << "FitDegradation: point " << i << " is (t_s = " << t_s[i] << ", y = " << y[i]
         << "); both must be finite";
      throw DataError(os.str());
    }
    if (i > 0 && !(t_s[i] > t_s[i - 1])) {
      std::ostringstream os;
      os << std::setprecision(17) << "FitDegradation: t_s[" << i << "] = " << t_s[i]
         << " is not greater than t_s[" << i - 1 << "] = " << t_s[i - 1]
         << "; times must be strictly increasing";
      throw DataError(os.str());
    }
  }
}

// Noise scale from first differences: for a smooth trend sampled densely, y[i+1] − y[i] is
// mostly noise (variance 2σ²), and the MAD ignores the outliers and the steep end.
double DifferenceScale(const ScaledData& data) {
  std::vector<double> d(data.y.size() - 1);
  for (std::size_t i = 0; i + 1 < data.y.size(); ++i) {
    d[i] = data.y[i + 1] * data.inv_w[i + 1] - data.y[i] * data.inv_w[i];
  }
  return MadScale(d) / std::sqrt(2.0);
}

struct StageResult {
  Solver::Outcome best;
  double noise_scaled = 0.0;
  Eigen::MatrixXd cov_working;  // Empty when not available.
  std::vector<double> u;
  const char* covariance_problem = nullptr;
};

// One complete robust fit at fixed weights: starts, scale passes, covariance.
StageResult RunStage(const ScaledData& data, bool has_offset, const FitOptions& options,
                     double loss_scale, const std::vector<WorkingPoint>& extra_starts) {
  std::vector<WorkingPoint> starts = extra_starts;
  if (auto guess = internal::LogLinearGuess(data, has_offset)) starts.push_back(*guess);
  if (options.global_search) {
    if (auto direct = internal::DirectSearchRate(data, has_offset, options.max_rate_span)) {
      starts.push_back(*direct);
    }
    const int g = options.num_grid_starts;
    for (int j = 0; j < g; ++j) {
      WorkingPoint point;
      const double k = -options.max_rate_span + (2.0 * j + 1.0) * options.max_rate_span / g;
      internal::ProfileAtRate(data, has_offset, k, &point);
      starts.push_back(point);
    }
  }
  if (starts.empty()) {  // No positive data and no global search: a flat start.
    WorkingPoint point;
    internal::ProfileAtRate(data, has_offset, 0.0, &point);
    starts.push_back(point);
  }

  // Initial noise scale: the smaller of the difference estimate and the MAD of the residuals
  // at the best least-squares start (each over-estimates in a different situation).
  double best_ssr = std::numeric_limits<double>::infinity();
  WorkingPoint best_start = starts.front();
  for (const auto& s : starts) {
    WorkingPoint profiled;
    const double ssr = internal::ProfileAtRate(data, has_offset, s.k, &profiled);
    if (ssr < best_ssr) best_ssr = ssr, best_start = profiled;
  }
  double noise = DifferenceScale(data);
  {
    const Solver probe(data, has_offset, 1.0, RobustLoss::kNone, 1.0, 1);
    noise = std::min(noise, MadScale(probe.Residuals(best_start)));
  }
  noise = std::max(noise, kMinScaledNoise);

  StageResult result;
  const int passes = options.loss == RobustLoss::kNone ? 1 : options.max_scale_passes;
  for (int pass = 0; pass < passes; ++pass) {
    const Solver solver(data, has_offset, noise, options.loss, loss_scale, options.max_iterations);
    Solver::Outcome best;
    if (pass == 0) {
      for (const auto& s : starts) {
        Solver::Outcome o = solver.Solve(s);
        const bool better =
            (o.usable && !best.usable) || (o.usable == best.usable && o.cost < best.cost);
        if (better) best = o;
      }
    } else {
      best = solver.Solve(result.best.x);
      if (!best.usable) {  // Keep the previous pass's solution and scale.
        noise = result.noise_scaled;
        break;
      }
    }
    result.best = best;
    result.noise_scaled = noise;
    if (!best.usable || options.loss == RobustLoss::kNone) break;
    // Re-estimate the scale from the robust fit's residuals, in ỹ units.
    const double next = std::max(noise * MadScale(solver.Residuals(best.x)), kMinScaledNoise);
    const bool settled = std::abs(next - noise) <= 1e-3 * noise;
    noise = next;
    if (settled) break;
  }
  if (options.loss == RobustLoss::kNone && result.best.usable) {
    // Report the plain RMS scale for least squares (the MAD is only for robust weighting).
    const Solver solver(data, has_offset, 1.0, RobustLoss::kNone, 1.0, 1);
    const auto r = solver.Residuals(result.best.x);
    double ssr = 0;
    for (double v : r) ssr += v * v;
    const int p = has_offset ? 3 : 2;
    result.noise_scaled = std::max(std::sqrt(ssr / (r.size() - p)), kMinScaledNoise);
  }

  // Covariance at the final point, with the final scale and loss.
  const Solver solver(data, has_offset, result.noise_scaled, options.loss, loss_scale,
                      options.max_iterations);
  result.u = solver.Residuals(result.best.x);
  if (!result.best.usable) return result;
  const Eigen::MatrixXd inv_jtj = solver.InverseGaussNewton(result.best.x);
  if (inv_jtj.size() == 0) {
    result.covariance_problem = "the Jacobian is rank deficient at the solution";
    return result;
  }
  const double factor = HuberCovarianceFactor(solver.loss(), result.u, solver.num_params());
  if (!std::isfinite(factor)) {
    result.covariance_problem = "the robust loss rejects most points (mean psi' <= 0)";
    return result;
  }
  result.cov_working = factor * inv_jtj;
  return result;
}

ParameterEstimate MakeEstimate(std::string name, std::string unit, ParameterEstimate::Kind kind,
                               double value, double std_error, double t_quantile) {
  ParameterEstimate e;
  e.name = std::move(name);
  e.unit = std::move(unit);
  e.kind = kind;
  e.value = value;
  e.std_error = std_error;
  e.ci95_low = value - t_quantile * std_error;
  e.ci95_high = value + t_quantile * std_error;
  return e;
}

}  // namespace

const char* DegradationLawName(DegradationLaw law) {
  switch (law) {
    case DegradationLaw::kSeedExponential:
      return "seed-exponential";
    case DegradationLaw::kGebraeel:
      return "gebraeel";
  }
  return "unknown";
}

const char* RobustLossName(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone:
      return "none";
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
    case RobustLoss::kSoftL1:
      return "soft-l1";
  }
  return "unknown";
}

void FitOptions::Validate() const {
  auto fail = [](const std::string& field, double value, const std::string& rule) {
    std::ostringstream os;
    os << "FitOptions::" << field << " = " << value << "; must be " << rule;
    throw ConfigError(os.str());
  };
  if (law != DegradationLaw::kSeedExponential && law != DegradationLaw::kGebraeel) {
    fail("law", static_cast<int>(law), "kSeedExponential or kGebraeel");
  }
  if (loss != RobustLoss::kNone && loss != RobustLoss::kHuber && loss != RobustLoss::kCauchy &&
      loss != RobustLoss::kSoftL1) {
    fail("loss", static_cast<int>(loss), "kNone, kHuber, kCauchy or kSoftL1");
  }
  if (zeta && !(*zeta > 0.0 && *zeta < 1.0)) fail("zeta", *zeta, "in (0, 1)");
  if (zeta && law != DegradationLaw::kSeedExponential) {
    fail("zeta", *zeta, "unset for the Gebraeel law (it has no zeta)");
  }
  if (loss_scale && !(std::isfinite(*loss_scale) && *loss_scale > 0.0)) {
    fail("loss_scale", *loss_scale, "finite and > 0");
  }
  if (!(max_rate_span > 0.0 && max_rate_span <= 300.0)) {
    fail("max_rate_span", max_rate_span, "in (0, 300]");
  }
  if (num_grid_starts < 0) fail("num_grid_starts", num_grid_starts, ">= 0");
  if (max_iterations < 1) fail("max_iterations", max_iterations, ">= 1");
  if (max_scale_passes < 1) fail("max_scale_passes", max_scale_passes, ">= 1");
  if (initial_guess) {
    const auto& g = *initial_guess;
    if (!(std::isfinite(g.amplitude) && g.amplitude > 0.0)) {
      fail("initial_guess.amplitude", g.amplitude, "finite and > 0");
    }
    if (!std::isfinite(g.rate_per_s)) fail("initial_guess.rate_per_s", g.rate_per_s, "finite");
    if (!std::isfinite(g.offset)) fail("initial_guess.offset", g.offset, "finite");
  }
  if (std::isnan(min_r_squared) || min_r_squared > 1.0) {
    fail("min_r_squared", min_r_squared, "<= 1 (or -infinity for no floor)");
  }
  if (value_unit.empty())
    throw ConfigError("FitOptions::value_unit = \"\"; must be non-empty (\"1\" if dimensionless)");
}

FitOptions GrowthLawOptions() {
  FitOptions o;
  o.require_positive_rate = true;
  o.min_r_squared = kMinDegradationRSquared;
  return o;
}

const ParameterEstimate* DegradationFit::FindParameter(std::string_view name) const {
  for (const auto& p : params) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

DegradationFit FitDegradation(const std::vector<double>& t_s, const std::vector<double>& y,
                              const FitOptions& options) {
  options.Validate();
  const bool gebraeel = options.law == DegradationLaw::kGebraeel;
  const bool has_offset = gebraeel || options.fit_offset;
  const int p = has_offset ? 3 : 2;
  ValidateData(t_s, y, p);
  const std::size_t n = y.size();

  // Working variables (internal/degradation_model.h).
  const double t0 = t_s.front();
  const double span = t_s.back() - t_s.front();
  double y_ref = 0.0;
  for (double v : y) y_ref = std::max(y_ref, std::abs(v));
  if (y_ref == 0.0) y_ref = 1.0;
  ScaledData data;
  data.tau.resize(n);
  data.y.resize(n);
  data.inv_w.assign(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    data.tau[i] = (t_s[i] - t0) / span;
    data.y[i] = y[i] / y_ref;
  }
  auto to_working = [&](const StartingPoint& s) {
    WorkingPoint w;
    w.k = s.rate_per_s * span;
    w.a = std::log(s.amplitude / y_ref) + w.k * t0 / span;
    w.phi = s.offset / y_ref;
    return w;
  };
  std::vector<WorkingPoint> user_starts;
  if (options.initial_guess) user_starts.push_back(to_working(*options.initial_guess));

  const double loss_scale = options.loss_scale.value_or(DefaultLossScale(options.loss));
  StageResult stage = RunStage(data, has_offset, options, loss_scale, user_starts);
  if (gebraeel && stage.best.usable) {
    // Second step of feasible weighted least squares: the noise is multiplicative, so the
    // standard deviation of h − E[h] is proportional to θ·exp(β·t). Weights normalised to a
    // geometric mean of 1 so that the scale keeps its meaning.
    double log_sum = 0;
    for (std::size_t i = 0; i < n; ++i) log_sum += stage.best.x.a + stage.best.x.k * data.tau[i];
    const double log_mean = log_sum / static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
      data.inv_w[i] = std::exp(log_mean - (stage.best.x.a + stage.best.x.k * data.tau[i]));
    }
    user_starts.push_back(stage.best.x);
    stage = RunStage(data, has_offset, options, loss_scale, user_starts);
  }

  DegradationFit fit;
  fit.law = options.law;
  fit.has_offset = has_offset;
  fit.num_fitted = p;
  fit.num_points = static_cast<int>(n);
  fit.degrees_of_freedom = static_cast<int>(n) - p;
  fit.loss = options.loss;
  fit.loss_scale = loss_scale;
  fit.termination = ToTermination(stage.best.termination);
  fit.message = stage.best.message;
  fit.num_iterations = stage.best.iterations;
  fit.final_cost = stage.best.cost;
  fit.noise_scale = stage.noise_scaled * y_ref;

  // Physical parameters: c1 = k/Δ, ln c0 = ln y_ref + a − k·t0/Δ, φ = y_ref·φ̃.
  const WorkingPoint& x = stage.best.x;
  fit.rate_per_s = x.k / span;
  fit.amplitude = y_ref * std::exp(x.a - x.k * t0 / span);
  fit.offset = has_offset ? y_ref * x.phi : 0.0;

  // Jacobian of (amplitude, rate, offset) with respect to (a, k, φ̃), then Cov = G·C·Gᵀ.
  Eigen::MatrixXd cov;
  if (stage.cov_working.size() > 0) {
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(p, p);
    g(0, 0) = fit.amplitude;
    g(0, 1) = -fit.amplitude * t0 / span;
    g(1, 1) = 1.0 / span;
    if (has_offset) g(2, 2) = y_ref;
    cov = g * stage.cov_working * g.transpose();
    if (!cov.allFinite()) cov.resize(0, 0);
  }
  const bool have_cov = cov.size() > 0;
  if (have_cov) {
    fit.covariance.assign(p, std::vector<double>(p));
    for (int i = 0; i < p; ++i) {
      for (int j = 0; j < p; ++j) fit.covariance[i][j] = cov(i, j);
    }
  }
  auto se = [&](int i) { return have_cov ? std::sqrt(std::max(cov(i, i), 0.0)) : kNaN; };
  const double tq = StudentT975(fit.degrees_of_freedom);
  const std::string& vu = options.value_unit;
  using Kind = ParameterEstimate::Kind;
  const char* amp_name = gebraeel ? "theta" : "c0";
  const char* rate_name = gebraeel ? "beta" : "c1";
  fit.params.push_back(MakeEstimate(amp_name, vu, Kind::kFitted, fit.amplitude, se(0), tq));
  fit.params.push_back(MakeEstimate(rate_name, "1/s", Kind::kFitted, fit.rate_per_s, se(1), tq));
  if (has_offset) {
    fit.params.push_back(MakeEstimate("phi", vu, Kind::kFitted, fit.offset, se(2), tq));
  }
  if (options.zeta) {
    // A(t) = ζ·A0·exp(B·ζ·t): A0 = c0/ζ, B = c1/ζ; ζ is exact, so the delta method is a scaling.
    const double z = *options.zeta;
    fit.params.push_back(MakeEstimate("zeta", "1", Kind::kFixed, z, 0.0, tq));
    fit.params.push_back(MakeEstimate("A0", vu, Kind::kDerived, fit.amplitude / z, se(0) / z, tq));
    fit.params.push_back(
        MakeEstimate("B", "1/s", Kind::kDerived, fit.rate_per_s / z, se(1) / z, tq));
  }

  // Goodness of fit, unweighted, in y units.
  double ssr = 0, mean = 0, sst = 0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - Evaluate(fit, t_s[i]);
    ssr += r * r;
    sst += (y[i] - mean) * (y[i] - mean);
  }
  fit.rmse = std::sqrt(ssr / static_cast<double>(n));
  fit.r_squared = sst > 0 ? 1.0 - ssr / sst : (ssr == 0 ? 1.0 : 0.0);
  if (options.loss != RobustLoss::kNone) {
    for (double u : stage.u) fit.num_downweighted += std::abs(u) > loss_scale ? 1 : 0;
  }

  bool noise_ok = true;
  if (gebraeel) {
    // σ² from log-space residuals e_i = ln((h_i − φ̂)/(θ̂·exp(β̂·t_i))) = ε_i − σ²/2 over the
    // points above φ̂: its sample variance estimates σ²; SE from var(s²) = 2σ⁴/(m − 1).
    std::vector<double> e;
    for (std::size_t i = 0; i < n; ++i) {
      const double excess = y[i] - fit.offset;
      const double curve = fit.amplitude * std::exp(fit.rate_per_s * t_s[i]);
      if (excess > 0 && curve > 0) e.push_back(std::log(excess / curve));
    }
    double sigma2 = kNaN, sigma2_se = kNaN;
    if (e.size() >= 3) {
      double em = 0;
      for (double v : e) em += v;
      em /= static_cast<double>(e.size());
      double ss = 0;
      for (double v : e) ss += (v - em) * (v - em);
      const double m = static_cast<double>(e.size());
      sigma2 = ss / (m - 1.0);
      sigma2_se = sigma2 * std::sqrt(2.0 / (m - 1.0));
    } else {
      noise_ok = false;
    }
    fit.params.push_back(MakeEstimate("sigma2", "1", Kind::kNoise, sigma2, sigma2_se, tq));
  }

  const bool finite =
      std::isfinite(fit.amplitude) && std::isfinite(fit.rate_per_s) && std::isfinite(fit.offset);
  fit.usable = stage.best.usable && finite && have_cov && noise_ok;
  if (fit.usable && options.require_positive_rate && !(fit.rate_per_s > 0.0)) {
    std::ostringstream os;
    os << "the rate " << fit.rate_per_s << " 1/s is not positive: the trend does not grow, so it "
       << "is no degradation law";
    fit.usable = false;
    fit.message = os.str();
  } else if (fit.usable && !(fit.r_squared >= options.min_r_squared)) {
    std::ostringstream os;
    os << "R^2 = " << fit.r_squared << " is below the floor " << options.min_r_squared
       << ": the law explains too little of the trend (docs/fit.md section 7)";
    fit.usable = false;
    fit.message = os.str();
  } else if (stage.best.usable && !fit.usable) {
    if (!finite) {
      fit.message = "parameters overflow when mapped back to t = 0 (shift t_s towards 0)";
    } else if (!have_cov) {
      fit.message = std::string("covariance not available: ") +
                    (stage.covariance_problem ? stage.covariance_problem : "non-finite");
    } else {
      fit.message = "fewer than 3 points above phi: sigma2 cannot be estimated";
    }
  }
  return fit;
}

double Evaluate(const DegradationFit& fit, double t_s) {
  return fit.offset + fit.amplitude * std::exp(fit.rate_per_s * t_s);
}

std::pair<double, double> ConfidenceBand(const DegradationFit& fit, double t_s) {
  const double value = Evaluate(fit, t_s);
  if (fit.covariance.empty()) return {kNaN, kNaN};
  // Gradient of φ + c0·exp(c1·t) with respect to (c0, c1, φ).
  const double e = std::exp(fit.rate_per_s * t_s);
  const double grad[3] = {e, fit.amplitude * t_s * e, 1.0};
  double var = 0.0;
  for (int i = 0; i < fit.num_fitted; ++i) {
    for (int j = 0; j < fit.num_fitted; ++j) var += grad[i] * fit.covariance[i][j] * grad[j];
  }
  const double half =
      StudentT975(std::max(fit.degrees_of_freedom, 1)) * std::sqrt(std::max(var, 0.0));
  return {value - half, value + half};
}

std::string BriefReport(const DegradationFit& fit) {
  std::ostringstream os;
  os << std::setprecision(6);
  const char* term = fit.termination == FitTermination::kConvergence     ? "CONVERGENCE"
                     : fit.termination == FitTermination::kNoConvergence ? "NO_CONVERGENCE"
                                                                         : "FAILURE";
  os << "FitDegradation: law " << DegradationLawName(fit.law) << ", loss "
     << RobustLossName(fit.loss) << ", " << fit.num_points << " points, " << term << " after "
     << fit.num_iterations << " iterations, " << (fit.usable ? "usable" : "NOT usable") << "\n";
  if (!fit.usable) os << "  reason: " << fit.message << "\n";
  for (const auto& p : fit.params) {
    os << "  " << p.name << " = " << p.value << " " << p.unit << "  (se " << p.std_error
       << ", 95% [" << p.ci95_low << ", " << p.ci95_high << "])";
    if (p.kind == ParameterEstimate::Kind::kFixed) os << " fixed";
    if (p.kind == ParameterEstimate::Kind::kDerived) os << " derived";
    os << "\n";
  }
  os << "  R^2 = " << fit.r_squared << ", RMSE = " << fit.rmse
     << ", noise scale = " << fit.noise_scale << ", down-weighted points = " << fit.num_downweighted
     << "\n";
  return os.str();
}

}  // namespace bt::fit
