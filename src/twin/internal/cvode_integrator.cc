#include "twin/internal/cvode_integrator.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

#include "common/error.h"

namespace bt::twin::internal {
namespace {

// ---- RAII for every SUNDIALS object (freed in reverse order of creation by ~Impl). ----

struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct CvodeMemDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using CvodeMemPtr = std::unique_ptr<void, CvodeMemDeleter>;

// CVodeGetReturnFlagName returns a malloc'd string the caller must free.
std::string FlagName(int flag) {
  std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
  return name ? std::string(name.get()) : std::string("flag");
}

}  // namespace

void CvodeSettings::Validate() const {
  auto fail = [](const char* field, double value, const char* rule) {
    std::ostringstream msg;
    msg << "CvodeSettings::" << field << " = " << value << "; " << rule;
    throw ConfigError(msg.str());
  };
  if (!(rtol > 0.0) || !std::isfinite(rtol)) fail("rtol", rtol, "must be finite and > 0");
  if (rtol < 1e-14) fail("rtol", rtol, "must be >= 1e-14 (below that CVODE works at round-off)");
  if (!(atol > 0.0) || !std::isfinite(atol)) fail("atol", atol, "must be finite and > 0");
  if (max_steps_per_output < 0) {
    fail("max_steps_per_output", static_cast<double>(max_steps_per_output), "must be >= 0");
  }
}

// Recoverable right-hand-side failures tolerated between two output samples.
constexpr long kMaxNonFiniteRhsPerOutput = 100;

struct CvodeSolver::Impl {
  const OdeSystem* system = nullptr;
  int n = 0;
  int num_roots = 0;
  double t = 0.0;
  long steps_before_restarts = 0;  // CVodeReInit zeroes CVODE's counters; we keep the sum.
  long rhs_evals = 0;              // Counted in the trampoline: every Derivatives() call.
  long restarts = 0;
  long non_finite_rhs = 0;            // Recoverable RHS failures since ResetFailureBudget().
  std::exception_ptr callback_error;  // Exception caught at the C boundary, rethrown later.
  std::string last_message;           // Last message from CVODE's error handler.

  // Destroyed in reverse order: CVODE memory first, the context last.
  ContextPtr ctx;
  VectorPtr y;
  VectorPtr dky;  // Scratch for CVodeGetDky, so dense output allocates nothing per sample.
  MatrixPtr jac;
  LinearSolverPtr linsol;
  CvodeMemPtr mem;

  [[noreturn]] void Fail(const char* function, int flag) {
    if (callback_error) std::rethrow_exception(std::exchange(callback_error, nullptr));
    std::ostringstream msg;
    msg << function << " failed with " << FlagName(flag) << " (" << flag << ") at t = " << t
        << " s";
    if (!last_message.empty()) msg << ": " << last_message;
    throw SolverError(msg.str());
  }
  void Check(const char* function, int flag) {
    if (flag < 0) Fail(function, flag);
  }
  long CvodeSteps() const {
    long nst = 0;
    const int flag = CVodeGetNumSteps(mem.get(), &nst);
    BT_DEMAND(flag == CV_SUCCESS);  // Only fails on a null cvode_mem, which we never have.
    return nst;
  }

  static int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      ++self->rhs_evals;
      double* out = N_VGetArrayPointer_Serial(ydot);
      self->system->Derivatives(t, N_VGetArrayPointer_Serial(y), out);
      for (int i = 0; i < self->n; ++i) {
        if (std::isfinite(out[i])) continue;
        // Recoverable: CVODE retries with a smaller step (a Newton iterate may have strayed).
        // Bounded, because a model that is non-finite beyond some time makes CVODE creep
        // towards that time with ever smaller successful steps, forever if max_steps = 0.
        if (++self->non_finite_rhs <= kMaxNonFiniteRhsPerOutput) return 1;
        std::ostringstream msg;
        msg << "CVode: OdeSystem::Derivatives returned a non-finite value (component " << i
            << ") at t = " << t << " s, " << kMaxNonFiniteRhsPerOutput
            << " times since the last output sample (CV_RHSFUNC_FAIL)";
        throw SolverError(msg.str());
      }
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1;
    }
  }
  static int RootFn(sunrealtype t, N_Vector y, sunrealtype* g, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      self->system->Roots(t, N_VGetArrayPointer_Serial(y), g);
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1;
    }
  }
  // Keeps CVODE from printing to stderr; the message goes into the SolverError instead.
  static void ErrorHandler(int /*code*/, const char* module, const char* function, char* msg,
                           void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    self->last_message = std::string(module) + "::" + function + ": " + msg;
  }

  Stop Advance(double tout, int task) {
    last_message.clear();
    const int flag = CVode(mem.get(), tout, y.get(), &t, task);
    if (callback_error) std::rethrow_exception(std::exchange(callback_error, nullptr));
    if (flag == CV_ROOT_RETURN) return Stop::kRoot;
    if (flag == CV_SUCCESS || flag == CV_TSTOP_RETURN || flag == CV_WARNING) {
      return Stop::kReachedTarget;
    }
    Fail("CVode", flag);
  }
};

CvodeSolver::CvodeSolver(const OdeSystem& system, double t0, const CvodeSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  settings.Validate();
  Impl& s = *impl_;
  s.system = &system;
  s.n = system.num_states();
  s.num_roots = system.num_roots();
  s.t = t0;
  if (s.n <= 0) {
    throw ConfigError("OdeSystem::num_states() = " + std::to_string(s.n) + "; must be > 0");
  }
  if (s.num_roots < 0) {
    throw ConfigError("OdeSystem::num_roots() = " + std::to_string(s.num_roots) + "; must be >= 0");
  }
  if (!std::isfinite(t0)) throw ConfigError("CvodeSolver: t0 must be finite");

  SUNContext raw_ctx = nullptr;
  if (const int flag = SUNContext_Create(nullptr, &raw_ctx); flag != 0) {
    throw SolverError("SUNContext_Create failed with flag " + std::to_string(flag));
  }
  s.ctx.reset(raw_ctx);

  s.y.reset(N_VNew_Serial(s.n, s.ctx.get()));
  s.dky.reset(N_VNew_Serial(s.n, s.ctx.get()));
  if (!s.y || !s.dky) throw SolverError("N_VNew_Serial returned NULL (out of memory?)");
  double* y0 = N_VGetArrayPointer_Serial(s.y.get());
  system.InitialState(y0);
  for (int i = 0; i < s.n; ++i) {
    if (!std::isfinite(y0[i])) {
      throw ConfigError("OdeSystem::InitialState: component " + std::to_string(i) +
                        " is not finite");
    }
  }

  s.mem.reset(CVodeCreate(CV_BDF, s.ctx.get()));
  if (!s.mem) throw SolverError("CVodeCreate(CV_BDF) returned NULL");
  void* mem = s.mem.get();
  s.Check("CVodeSetErrHandlerFn", CVodeSetErrHandlerFn(mem, &Impl::ErrorHandler, &s));
  s.Check("CVodeInit", CVodeInit(mem, &Impl::Rhs, t0, s.y.get()));
  s.Check("CVodeSetUserData", CVodeSetUserData(mem, &s));
  s.Check("CVodeSStolerances", CVodeSStolerances(mem, settings.rtol, settings.atol));
  // CVODE's own limit is per CVode() call; a negative value disables it. The per-output-
  // interval limit across root restarts is enforced by the integration loop.
  const long mxstep = settings.max_steps_per_output > 0 ? settings.max_steps_per_output : -1;
  s.Check("CVodeSetMaxNumSteps", CVodeSetMaxNumSteps(mem, mxstep));

  s.jac.reset(SUNDenseMatrix(s.n, s.n, s.ctx.get()));
  if (!s.jac) throw SolverError("SUNDenseMatrix returned NULL");
  s.linsol.reset(SUNLinSol_Dense(s.y.get(), s.jac.get(), s.ctx.get()));
  if (!s.linsol) throw SolverError("SUNLinSol_Dense returned NULL");
  s.Check("CVodeSetLinearSolver", CVodeSetLinearSolver(mem, s.linsol.get(), s.jac.get()));

  if (s.num_roots > 0) {
    s.Check("CVodeRootInit", CVodeRootInit(mem, s.num_roots, &Impl::RootFn));
    // After a restart at a root, that root function is (numerically) zero at the new initial
    // time; this is expected, so CVODE's warning about it is noise.
    s.Check("CVodeSetNoInactiveRootWarn", CVodeSetNoInactiveRootWarn(mem));
  }
}

CvodeSolver::~CvodeSolver() = default;

CvodeSolver::Stop CvodeSolver::AdvanceTo(double tout) { return impl_->Advance(tout, CV_NORMAL); }

CvodeSolver::Stop CvodeSolver::Step(double tout_hint) {
  return impl_->Advance(tout_hint, CV_ONE_STEP);
}

void CvodeSolver::InterpolateState(double t, double* x) const {
  Impl& s = *impl_;
  s.last_message.clear();
  s.Check("CVodeGetDky", CVodeGetDky(s.mem.get(), t, 0, s.dky.get()));
  const double* values = N_VGetArrayPointer_Serial(s.dky.get());
  std::copy(values, values + s.n, x);
}

void CvodeSolver::Restart() {
  Impl& s = *impl_;
  s.steps_before_restarts += s.CvodeSteps();
  s.last_message.clear();
  s.Check("CVodeReInit", CVodeReInit(s.mem.get(), s.t, s.y.get()));
  ++s.restarts;
}

void CvodeSolver::ResetFailureBudget() { impl_->non_finite_rhs = 0; }

int CvodeSolver::num_states() const { return impl_->n; }
double CvodeSolver::t() const { return impl_->t; }
const double* CvodeSolver::state() const { return N_VGetArrayPointer_Serial(impl_->y.get()); }
long CvodeSolver::steps() const { return impl_->steps_before_restarts + impl_->CvodeSteps(); }
long CvodeSolver::rhs_evals() const { return impl_->rhs_evals; }
long CvodeSolver::restarts() const { return impl_->restarts; }

}  // namespace bt::twin::internal
