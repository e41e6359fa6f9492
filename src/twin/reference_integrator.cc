// The reference integrator: CVODE BDF with root finding on the system's event functions and
// a fresh start (CVodeReInit) at every located discontinuity. See internal/cvode_integrator.h
// for the method and bench/twin/RESULTS.md for its cost.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "common/error.h"
#include "twin/integrator.h"
#include "twin/internal/cvode_integrator.h"

namespace bt::twin {
namespace internal {
namespace {

void ValidateSpan(double t0, double dt_out, long n) {
  if (!std::isfinite(t0)) throw ConfigError("IntegrateReference: t0 must be finite");
  if (!(dt_out > 0.0) || !std::isfinite(dt_out)) {
    std::ostringstream msg;
    msg << "IntegrateReference: dt_out = " << dt_out << "; must be finite and > 0";
    throw ConfigError(msg.str());
  }
  if (n < 0) {
    throw ConfigError("IntegrateReference: n = " + std::to_string(n) + "; must be >= 0");
  }
}

// Two times closer than this are the same time to CVODE (it refuses to integrate over a span
// below ~2 ulp, CV_TOO_CLOSE). Happens only when a root lands on a sample time.
bool SameTime(double a, double b) {
  return std::abs(a - b) <=
         8.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(a), std::abs(b));
}

[[noreturn]] void ThrowTooMuchWork(long max_steps, long k, double t_prev, double t_next) {
  std::ostringstream msg;
  msg << "IntegrateReference: CV_TOO_MUCH_WORK: more than max_steps = " << max_steps
      << " internal steps between samples " << (k - 1) << " (t = " << t_prev << " s) and " << k
      << " (t = " << t_next << " s)";
  throw SolverError(msg.str());
}

}  // namespace

// CV_NORMAL: on the twin (6205, outer race, output at the internal rate 4 × 25.6 kHz) CVODE
// takes ~1.4 internal steps per sample, so few samples share a step and CV_ONE_STEP + GetDky
// saves nothing: both modes cost the same within the benchmark's noise (±3%,
// bench/twin/RESULTS.md). CV_NORMAL is the simpler loop and lets CVODE enforce max_steps
// itself.
CvodeOutputMode DefaultCvodeOutputMode() { return CvodeOutputMode::kNormal; }

IntegratorStats IntegrateCvode(const OdeSystem& system, double t0, double dt_out, long n,
                               const CvodeSettings& settings, CvodeOutputMode mode,
                               const SampleCallback& on_sample) {
  settings.Validate();
  ValidateSpan(t0, dt_out, n);
  IntegratorStats stats;
  if (n == 0) return stats;

  CvodeSolver solver(system, t0, settings);
  const int num_states = solver.num_states();
  std::vector<double> x(num_states);
  std::vector<double> xdot(num_states);
  long sample_rhs_evals = 0;
  // The sample derivative is the model's own f(t, x), not the derivative of CVODE's
  // interpolant: the twin's sensor signal is an acceleration, i.e. part of xdot.
  auto emit = [&](long k, double t, const double* state) {
    system.Derivatives(t, state, xdot.data());
    ++sample_rhs_evals;
    solver.ResetFailureBudget();
    on_sample(k, t, state, xdot.data());
  };
  // Computed the same way as IntegrateFast's sample times: t0 + k·dt_out, no accumulation.
  auto sample_time = [&](long k) { return t0 + static_cast<double>(k) * dt_out; };
  const long max_steps = settings.max_steps_per_output;

  emit(0, t0, solver.state());
  long steps_at_last_sample = solver.steps();

  if (mode == CvodeOutputMode::kNormal) {
    for (long k = 1; k < n; ++k) {
      const double tk = sample_time(k);
      while (!SameTime(solver.t(), tk)) {
        if (solver.AdvanceTo(tk) == CvodeSolver::Stop::kReachedTarget) break;
        solver.Restart();  // A defect edge: no BDF history across it.
        if (max_steps > 0 && solver.steps() - steps_at_last_sample > max_steps) {
          ThrowTooMuchWork(max_steps, k, sample_time(k - 1), tk);
        }
      }
      if (max_steps > 0 && solver.steps() - steps_at_last_sample > max_steps) {
        ThrowTooMuchWork(max_steps, k, sample_time(k - 1), tk);
      }
      emit(k, tk, solver.state());
      steps_at_last_sample = solver.steps();
    }
  } else {
    const double t_end = sample_time(n - 1);
    long k = 1;
    while (k < n) {
      // Right after a restart at a root that sits on a sample time, CVODE cannot step to it
      // (CV_TOO_CLOSE) and has no interpolant yet; the state at the root is the sample.
      while (k < n && SameTime(solver.t(), sample_time(k))) {
        emit(k, sample_time(k), solver.state());
        steps_at_last_sample = solver.steps();
        ++k;
      }
      if (k >= n) break;
      const CvodeSolver::Stop stop = solver.Step(t_end);
      // Every sample inside the step just taken is read off CVODE's interpolant.
      while (k < n && sample_time(k) <= solver.t()) {
        solver.InterpolateState(sample_time(k), x.data());
        emit(k, sample_time(k), x.data());
        steps_at_last_sample = solver.steps();
        ++k;
      }
      if (max_steps > 0 && k < n && solver.steps() - steps_at_last_sample > max_steps) {
        ThrowTooMuchWork(max_steps, k, sample_time(k - 1), sample_time(k));
      }
      if (stop == CvodeSolver::Stop::kRoot && k < n) solver.Restart();
    }
  }

  stats.steps = solver.steps();
  stats.rhs_evals = solver.rhs_evals() + sample_rhs_evals;
  stats.root_restarts = solver.restarts();
  return stats;
}

}  // namespace internal

IntegratorStats IntegrateReference(const OdeSystem& system, double t0, double dt_out, long n,
                                   const IntegratorOptions& options,
                                   const SampleCallback& on_sample) {
  options.Validate();
  internal::CvodeSettings settings;
  settings.rtol = options.rtol;
  settings.atol = options.atol;
  settings.max_steps_per_output = options.max_steps;
  return internal::IntegrateCvode(system, t0, dt_out, n, settings,
                                  internal::DefaultCvodeOutputMode(), on_sample);
}

}  // namespace bt::twin
