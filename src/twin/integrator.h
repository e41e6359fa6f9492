// Time integration of an OdeSystem, sampled at a caller-chosen output spacing.
#pragma once

#include <functional>

#include "twin/ode_system.h"

namespace bt::twin {

/// Called once per output sample k = 0..n-1 at t = t0 + k·dt_out with the state and its
/// derivative there. The pointers are valid only during the call.
using SampleCallback = std::function<void(long k, double t, const double* x, const double* xdot)>;

enum class IntegratorKind { kFast, kReference };

struct IntegratorOptions {
  IntegratorKind kind = IntegratorKind::kFast;
  /// Largest internal step of the fast integrator [s]. 0 = automatic: dt_out itself, i.e. the
  /// caller's output spacing (Simulate() asks for output at its oversampled internal rate).
  /// When positive, the step is dt_out / ceil(dt_out / fast_max_step_s).
  double fast_max_step_s = 0;
  double rtol = 1e-4;   ///< Reference only.
  double atol = 1e-10;  ///< Reference only.
  long max_steps = 0;   ///< 0 = unlimited; otherwise SolverError when exceeded.
  void Validate() const;
};

struct IntegratorStats {
  long steps = 0;
  long rhs_evals = 0;
  long root_restarts = 0;
};

/// Dispatches on options.kind. Calls `on_sample` n times, at t0 + k·dt_out.
IntegratorStats Integrate(const OdeSystem& system, double t0, double dt_out, long n,
                          const IntegratorOptions& options, const SampleCallback& on_sample);

/// Fixed-step classical RK4 (integrator.cc).
IntegratorStats IntegrateFast(const OdeSystem& system, double t0, double dt_out, long n,
                              const IntegratorOptions& options, const SampleCallback& on_sample);

/// Adaptive CVODE integration with root finding (reference_integrator.cc, reference engineer).
IntegratorStats IntegrateReference(const OdeSystem& system, double t0, double dt_out, long n,
                                   const IntegratorOptions& options,
                                   const SampleCallback& on_sample);

}  // namespace bt::twin
