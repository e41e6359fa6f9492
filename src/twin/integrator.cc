#include "twin/integrator.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "common/error.h"

namespace bt::twin {
namespace {

[[noreturn]] void Reject(const std::string& field, double value, const std::string& rule) {
  std::ostringstream os;
  os << "IntegratorOptions::" << field << " = " << value << "; must be " << rule;
  throw ConfigError(os.str());
}

void CheckCall(double dt_out, long n) {
  if (!(dt_out > 0) || !std::isfinite(dt_out)) {
    std::ostringstream os;
    os << "Integrate: dt_out = " << dt_out << "; must be finite and > 0";
    throw ConfigError(os.str());
  }
  if (n < 0) throw ConfigError("Integrate: n = " + std::to_string(n) + "; must be >= 0");
}

}  // namespace

void IntegratorOptions::Validate() const {
  if (kind != IntegratorKind::kFast && kind != IntegratorKind::kReference) {
    Reject("kind", static_cast<int>(kind), "kFast or kReference");
  }
  if (!(fast_max_step_s >= 0) || !std::isfinite(fast_max_step_s)) {
    Reject("fast_max_step_s", fast_max_step_s, "finite and >= 0 (0 = automatic)");
  }
  if (!(rtol > 0) || !(rtol < 1)) Reject("rtol", rtol, "in (0, 1)");
  if (!(atol > 0) || !std::isfinite(atol)) Reject("atol", atol, "finite and > 0");
  if (max_steps < 0) Reject("max_steps", static_cast<double>(max_steps), ">= 0 (0 = unlimited)");
}

IntegratorStats Integrate(const OdeSystem& system, double t0, double dt_out, long n,
                          const IntegratorOptions& options, const SampleCallback& on_sample) {
  options.Validate();
  if (options.kind == IntegratorKind::kReference) {
    return IntegrateReference(system, t0, dt_out, n, options, on_sample);
  }
  return IntegrateFast(system, t0, dt_out, n, options, on_sample);
}

IntegratorStats IntegrateFast(const OdeSystem& system, double t0, double dt_out, long n,
                              const IntegratorOptions& options, const SampleCallback& on_sample) {
  options.Validate();
  CheckCall(dt_out, n);
  const int m = system.num_states();
  BT_DEMAND(m > 0);
  // Substeps per output interval: the step is dt_out / substeps, never larger than the cap.
  long substeps = 1;
  if (options.fast_max_step_s > 0) {
    substeps = std::max(1L, static_cast<long>(std::ceil(dt_out / options.fast_max_step_s - 1e-9)));
  }
  const double h = dt_out / static_cast<double>(substeps);
  if (options.max_steps > 0 && (n > 0 ? (n - 1) * substeps : 0) > options.max_steps) {
    throw SolverError("IntegrateFast: " + std::to_string((n - 1) * substeps) +
                      " steps needed, more than max_steps = " + std::to_string(options.max_steps));
  }

  // One allocation per call; the loop below allocates nothing.
  std::vector<double> buf(6 * static_cast<std::size_t>(m));
  double* x = buf.data();
  double* k1 = x + m;
  double* k2 = k1 + m;
  double* k3 = k2 + m;
  double* k4 = k3 + m;
  double* xt = k4 + m;
  system.InitialState(x);

  IntegratorStats stats;
  for (long k = 0; k < n; ++k) {
    // Output times are computed from k (not accumulated) so that long runs do not drift.
    const double t_k = t0 + static_cast<double>(k) * dt_out;
    system.Derivatives(t_k, x, k1);
    ++stats.rhs_evals;
    // k1 is the derivative at the sample: the callback gets it for free.
    on_sample(k, t_k, x, k1);
    if (k + 1 == n) break;
    for (long s = 0; s < substeps; ++s) {
      const double t = t_k + static_cast<double>(s) * h;
      if (s > 0) {
        system.Derivatives(t, x, k1);
        ++stats.rhs_evals;
      }
      for (int i = 0; i < m; ++i) xt[i] = x[i] + 0.5 * h * k1[i];
      system.Derivatives(t + 0.5 * h, xt, k2);
      for (int i = 0; i < m; ++i) xt[i] = x[i] + 0.5 * h * k2[i];
      system.Derivatives(t + 0.5 * h, xt, k3);
      for (int i = 0; i < m; ++i) xt[i] = x[i] + h * k3[i];
      system.Derivatives(t + h, xt, k4);
      stats.rhs_evals += 3;
      for (int i = 0; i < m; ++i) x[i] += (h / 6.0) * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
      ++stats.steps;
    }
    for (int i = 0; i < m; ++i) {
      if (!std::isfinite(x[i])) {
        std::ostringstream os;
        os << "IntegrateFast: state " << i << " is not finite at t = " << t_k + dt_out
           << " s (step " << h << " s too large for the system's fastest mode?)";
        throw SolverError(os.str());
      }
    }
  }
  return stats;
}

}  // namespace bt::twin
