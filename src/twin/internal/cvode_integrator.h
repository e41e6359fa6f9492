// Internal: the one place where bearingtwin talks to CVODE (style guide §2.12).
//
// CvodeSolver owns every SUNDIALS object of one solve (context, state vector, dense matrix,
// dense linear solver, CVODE memory) in unique_ptrs with custom deleters, and turns every
// return flag into a bt::SolverError that names the SUNDIALS function and the flag. No
// SUNDIALS header is included here, so this header is safe to include from tests and
// benchmarks; only cvode_integrator.cc sees SUNDIALS.
//
// Method: variable-order (1..5) BDF with a modified Newton iteration on a dense,
// difference-quotient Jacobian. BDF + Newton because the twin is stiff in the sense that
// matters: Hertzian ball contacts (K_b ~ 1e10 N/m^1.5) and the 15 kHz resonator put
// eigenvalues far above what the output accuracy needs, and a fixed-point iteration would
// force steps below 1/|lambda_max| to converge. The Jacobian is dense and finite-difference
// because OdeSystem exposes no Jacobian and has ~10 states, so one Jacobian costs ~10
// right-hand-side calls and is reused over many steps.
#pragma once

#include <memory>

#include "twin/integrator.h"
#include "twin/ode_system.h"

namespace bt::twin::internal {

/// How sample values are obtained from CVODE.
///  * kNormal: one CVode(..., CV_NORMAL) call per sample time; CVODE steps past it and
///    interpolates. Roots are checked by CVODE on each call's interval.
///  * kOneStep: CVode(..., CV_ONE_STEP) returns after each internal step; every sample time
///    that step covered is read off CVODE's interpolating polynomial (CVodeGetDky). Fewer
///    calls into CVODE when several samples fall inside one step.
enum class CvodeOutputMode { kNormal, kOneStep };

struct CvodeSettings {
  double rtol = 1e-4;   ///< Relative tolerance (scalar).
  double atol = 1e-10;  ///< Absolute tolerance (scalar, state units).
  /// Largest number of internal steps between two consecutive output samples; 0 = no limit.
  long max_steps_per_output = 0;
  void Validate() const;  ///< Throws ConfigError naming the field.
};

/// One CVODE solve of `system`, started at (t0, system.InitialState()). Root functions of the
/// system (OdeSystem::Roots) are registered with CVODE when num_roots() > 0.
///
/// Exceptions thrown by system.Derivatives() or system.Roots() are caught at the C boundary
/// (they must not unwind through CVODE), make the callback return an unrecoverable error, and
/// are rethrown unchanged from the call that triggered them. A non-finite derivative makes
/// the right-hand side return a recoverable error, so CVODE retries with a smaller step; if
/// that keeps failing (more than 100 times between two output samples, see
/// ResetFailureBudget), the call throws SolverError.
class CvodeSolver {
 public:
  enum class Stop { kReachedTarget, kRoot };

  CvodeSolver(const OdeSystem& system, double t0, const CvodeSettings& settings);
  ~CvodeSolver();
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;

  /// CV_NORMAL: integrates to `tout` (> t()). Returns kRoot if a root of the system's event
  /// functions was located first; t() and state() are then at the root.
  Stop AdvanceTo(double tout);
  /// CV_ONE_STEP: takes one internal step towards `tout_hint`. t() is the end of the step, or
  /// the located root (kRoot).
  Stop Step(double tout_hint);
  /// Dense output: the state at `t`, which must lie within the last internal step.
  void InterpolateState(double t, double* x) const;
  /// Restarts the BDF history at (t(), state()): CVodeReInit. Call after each located root so
  /// that no BDF polynomial spans the discontinuity.
  void Restart();
  /// Called by the output loop at each sample: restarts the count of non-finite derivatives.
  void ResetFailureBudget();

  int num_states() const;
  double t() const;             ///< Time of state().
  const double* state() const;  ///< The state returned by the last call (length num_states()).

  long steps() const;      ///< Internal steps, summed over restarts.
  long rhs_evals() const;  ///< Calls of system.Derivatives() made by CVODE (incl. Jacobian).
  long restarts() const;   ///< Number of Restart() calls.

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The reference integration loop with a chosen output mode. IntegrateReference() calls this
/// with the default mode; tests and benchmarks call it to compare the modes.
/// Defined in reference_integrator.cc.
IntegratorStats IntegrateCvode(const OdeSystem& system, double t0, double dt_out, long n,
                               const CvodeSettings& settings, CvodeOutputMode mode,
                               const SampleCallback& on_sample);

/// The output mode IntegrateReference() uses: kNormal, the faster one on the twin
/// (bench/twin/RESULTS.md).
CvodeOutputMode DefaultCvodeOutputMode();

}  // namespace bt::twin::internal
