// The CVODE reference integrator on small systems whose solutions are known in closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/error.h"
#include "twin/integrator.h"
#include "twin/internal/cvode_integrator.h"

namespace bt::twin {
namespace {

using internal::CvodeOutputMode;
using internal::CvodeSettings;
using internal::IntegrateCvode;

// x'' + 2ζω x' + ω² x = 0, x(0) = 1, x'(0) = 0. State (x, v).
class DampedOscillator : public OdeSystem {
 public:
  DampedOscillator(double omega, double zeta) : omega_(omega), zeta_(zeta) {}
  int num_states() const override { return 2; }
  void InitialState(double* x0) const override {
    x0[0] = 1.0;
    x0[1] = 0.0;
  }
  void Derivatives(double /*t*/, const double* x, double* xdot) const override {
    xdot[0] = x[1];
    xdot[1] = -2.0 * zeta_ * omega_ * x[1] - omega_ * omega_ * x[0];
  }
  // Closed form (underdamped).
  double ExactX(double t) const {
    const double wd = omega_ * std::sqrt(1.0 - zeta_ * zeta_);
    return std::exp(-zeta_ * omega_ * t) *
           (std::cos(wd * t) + zeta_ * omega_ / wd * std::sin(wd * t));
  }
  double ExactV(double t) const {
    const double wd = omega_ * std::sqrt(1.0 - zeta_ * zeta_);
    return -omega_ * omega_ / wd * std::exp(-zeta_ * omega_ * t) * std::sin(wd * t);
  }
  double omega() const { return omega_; }

 private:
  double omega_;
  double zeta_;
};

// x' = -a·x + u(t), u = U on [t_on, t_off), 0 elsewhere: a rectangular pulse whose two edges
// are exposed as roots g0 = t - t_on and g1 = t - t_off (the time analogue of a defect edge).
class PulsedDecay : public OdeSystem {
 public:
  static constexpr double kA = 50.0;       // 1/s
  static constexpr double kU = 10.0;       // 1/s
  static constexpr double kTOn = 0.01234;  // s, between two samples
  static constexpr double kTOff = 0.05;    // s, exactly on sample 50 of dt = 1 ms

  explicit PulsedDecay(bool expose_roots = true) : expose_roots_(expose_roots) {}
  int num_states() const override { return 1; }
  void InitialState(double* x0) const override { x0[0] = 1.0; }
  void Derivatives(double t, const double* x, double* xdot) const override {
    const double u = (t >= kTOn && t < kTOff) ? kU : 0.0;
    xdot[0] = -kA * x[0] + u;
  }
  int num_roots() const override { return expose_roots_ ? 2 : 0; }
  void Roots(double t, const double* /*x*/, double* g) const override {
    g[0] = t - kTOn;
    g[1] = t - kTOff;
  }
  static double Exact(double t) {
    const double x_on = std::exp(-kA * kTOn);
    const double x_off = kU / kA + (x_on - kU / kA) * std::exp(-kA * (kTOff - kTOn));
    if (t < kTOn) return std::exp(-kA * t);
    if (t < kTOff) return kU / kA + (x_on - kU / kA) * std::exp(-kA * (t - kTOn));
    return x_off * std::exp(-kA * (t - kTOff));
  }

 private:
  bool expose_roots_;
};

// A body coasting at v0 that meets a constant force once its position passes x_edge: the
// edge is a condition on the state, as for a ball entering a spall. x' = v, v' = F·[x > x_edge].
class StateEdge : public OdeSystem {
 public:
  static constexpr double kV0 = 1.0;        // m/s
  static constexpr double kXEdge = 0.0123;  // m, reached at t = 0.0123 s
  static constexpr double kF = 100.0;       // m/s²
  int num_states() const override { return 2; }
  void InitialState(double* x0) const override {
    x0[0] = 0.0;
    x0[1] = kV0;
  }
  void Derivatives(double /*t*/, const double* x, double* xdot) const override {
    xdot[0] = x[1];
    xdot[1] = x[0] > kXEdge ? kF : 0.0;
  }
  int num_roots() const override { return 1; }
  void Roots(double /*t*/, const double* x, double* g) const override { g[0] = x[0] - kXEdge; }
  static double ExactX(double t) {
    const double ts = kXEdge / kV0;
    return t < ts ? kV0 * t : kXEdge + kV0 * (t - ts) + 0.5 * kF * (t - ts) * (t - ts);
  }
};

struct Samples {
  std::vector<long> k;
  std::vector<double> t;
  std::vector<std::vector<double>> x;
  std::vector<std::vector<double>> xdot;
};

SampleCallback Collect(Samples* s, int num_states) {
  return [s, num_states](long k, double t, const double* x, const double* xdot) {
    s->k.push_back(k);
    s->t.push_back(t);
    s->x.emplace_back(x, x + num_states);
    s->xdot.emplace_back(xdot, xdot + num_states);
  };
}

CvodeSettings Settings(double rtol, double atol, long max_steps = 0) {
  CvodeSettings s;
  s.rtol = rtol;
  s.atol = atol;
  s.max_steps_per_output = max_steps;
  return s;
}

// BDF controls the local error per step; the global error over a few periods of an
// oscillation grows to a modest multiple of it. 50 × rtol (relative to the amplitude) is the
// bound we hold CVODE to; a wrong restart, a wrong interpolation time or a wrong tolerance
// mapping is orders of magnitude larger.
constexpr double kGlobalErrorFactor = 50.0;

class ReferenceIntegratorModes : public ::testing::TestWithParam<CvodeOutputMode> {};

INSTANTIATE_TEST_SUITE_P(BothOutputModes, ReferenceIntegratorModes,
                         ::testing::Values(CvodeOutputMode::kNormal, CvodeOutputMode::kOneStep),
                         [](const auto& info) {
                           return info.param == CvodeOutputMode::kNormal ? "Normal" : "OneStep";
                         });

double MaxOscillatorError(const DampedOscillator& sys, const Samples& s) {
  double err = 0.0;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    err = std::max(err, std::abs(s.x[i][0] - sys.ExactX(s.t[i])));
    err = std::max(err, std::abs(s.x[i][1] - sys.ExactV(s.t[i])) / sys.omega());
  }
  return err;
}

// The samples are at t0 + k·dt_out, k = 0..n-1, in order; sample 0 is the initial state; the
// xdot handed over is the model's f(t, x).
TEST_P(ReferenceIntegratorModes, SampleContract) {
  const DampedOscillator sys(2.0 * std::numbers::pi * 50.0, 0.05);
  const double t0 = 0.25;
  const double dt = 1.0 / 25600.0;
  const long n = 777;
  Samples s;
  const IntegratorStats stats =
      IntegrateCvode(sys, t0, dt, n, Settings(1e-6, 1e-12), GetParam(), Collect(&s, 2));
  ASSERT_EQ(s.k.size(), static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k) {
    EXPECT_EQ(s.k[k], k);
    EXPECT_EQ(s.t[k], t0 + static_cast<double>(k) * dt);
    std::vector<double> f(2);
    sys.Derivatives(s.t[k], s.x[k].data(), f.data());
    EXPECT_EQ(s.xdot[k], f);
  }
  EXPECT_EQ(s.x[0], (std::vector<double>{1.0, 0.0}));
  EXPECT_GT(stats.steps, 0);
  // Every sample costs one f evaluation on top of CVODE's own.
  EXPECT_GT(stats.rhs_evals, n + stats.steps);
  EXPECT_EQ(stats.root_restarts, 0);
}

// A lightly damped 50 Hz oscillator over five periods matches its closed form to within a
// small multiple of the tolerance, and tightening the tolerance shrinks the error.
TEST_P(ReferenceIntegratorModes, DampedOscillatorMatchesClosedForm) {
  const DampedOscillator sys(2.0 * std::numbers::pi * 50.0, 0.05);
  const double dt = 1e-4;
  const long n = 1001;  // 0.1 s = five periods.
  Samples loose, tight;
  IntegrateCvode(sys, 0.0, dt, n, Settings(1e-6, 1e-12), GetParam(), Collect(&loose, 2));
  IntegrateCvode(sys, 0.0, dt, n, Settings(1e-9, 1e-15), GetParam(), Collect(&tight, 2));
  const double err_loose = MaxOscillatorError(sys, loose);
  const double err_tight = MaxOscillatorError(sys, tight);
  EXPECT_LT(err_loose, kGlobalErrorFactor * 1e-6);
  // 1000× tighter tolerance: CVODE's error is roughly tolerance-proportional. (Not exactly:
  // the global error is a sum of local errors, and the number of steps grows as the
  // tolerance tightens, so the absolute bound above is stated at rtol 1e-6 only.)
  EXPECT_LT(err_tight, err_loose / 30.0);
}

// The two pulse edges are located as roots, the integrator restarts once at each, and the
// solution matches the piecewise closed form on both sides of both edges, including the edge
// that falls exactly on a sample time.
TEST_P(ReferenceIntegratorModes, RestartsAtTimeEdgesAndMatchesPiecewiseSolution) {
  const PulsedDecay sys;
  const double dt = 1e-3;
  const long n = 101;
  Samples s;
  const IntegratorStats stats =
      IntegrateCvode(sys, 0.0, dt, n, Settings(1e-7, 1e-12), GetParam(), Collect(&s, 1));
  ASSERT_EQ(s.t.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(stats.root_restarts, 2);
  double err = 0.0;
  for (long k = 0; k < n; ++k)
    err = std::max(err, std::abs(s.x[k][0] - PulsedDecay::Exact(s.t[k])));
  EXPECT_LT(err, kGlobalErrorFactor * 1e-7);  // |x| <= 1.
  // Sample 50 sits on the falling edge.
  EXPECT_EQ(s.t[50], PulsedDecay::kTOff);
}

// An edge defined on the state (x crosses x_edge) is located, restarted at, and the motion
// after it follows the exact parabola.
TEST_P(ReferenceIntegratorModes, RestartsAtStateEdge) {
  const StateEdge sys;
  const double dt = 1e-3;
  const long n = 41;
  Samples s;
  const IntegratorStats stats =
      IntegrateCvode(sys, 0.0, dt, n, Settings(1e-8, 1e-14), GetParam(), Collect(&s, 2));
  EXPECT_EQ(stats.root_restarts, 1);
  double err = 0.0;
  for (long k = 0; k < n; ++k) err = std::max(err, std::abs(s.x[k][0] - StateEdge::ExactX(s.t[k])));
  const double x_max = StateEdge::ExactX(s.t.back());
  EXPECT_LT(err, kGlobalErrorFactor * 1e-8 * x_max);
}

// Both output modes give the same trajectory (to within the tolerance): they differ only in
// how CVODE is asked for the samples.
TEST(ReferenceIntegrator, OutputModesAgree) {
  const PulsedDecay sys;
  Samples normal, one_step;
  IntegrateCvode(sys, 0.0, 1e-3, 101, Settings(1e-8, 1e-13), CvodeOutputMode::kNormal,
                 Collect(&normal, 1));
  IntegrateCvode(sys, 0.0, 1e-3, 101, Settings(1e-8, 1e-13), CvodeOutputMode::kOneStep,
                 Collect(&one_step, 1));
  ASSERT_EQ(normal.x.size(), one_step.x.size());
  for (std::size_t i = 0; i < normal.x.size(); ++i) {
    EXPECT_NEAR(normal.x[i][0], one_step.x[i][0], kGlobalErrorFactor * 1e-8) << "sample " << i;
  }
}

// The public entry point maps IntegratorOptions onto CVODE: same answer as the internal call.
TEST(ReferenceIntegrator, PublicEntryPointUsesOptions) {
  const PulsedDecay sys;
  IntegratorOptions options;
  options.kind = IntegratorKind::kReference;
  options.rtol = 1e-7;
  options.atol = 1e-12;
  Samples via_public, via_dispatch;
  const IntegratorStats stats =
      IntegrateReference(sys, 0.0, 1e-3, 101, options, Collect(&via_public, 1));
  Integrate(sys, 0.0, 1e-3, 101, options, Collect(&via_dispatch, 1));
  EXPECT_EQ(stats.root_restarts, 2);
  EXPECT_EQ(via_public.x, via_dispatch.x);
  double err = 0.0;
  for (std::size_t i = 0; i < via_public.t.size(); ++i) {
    err = std::max(err, std::abs(via_public.x[i][0] - PulsedDecay::Exact(via_public.t[i])));
  }
  EXPECT_LT(err, kGlobalErrorFactor * 1e-7);
}

// max_steps bounds the internal steps per output interval: a budget far below what an
// interval needs fails with CV_TOO_MUCH_WORK; a generous one succeeds.
TEST_P(ReferenceIntegratorModes, MaxStepsTooSmallThrowsSolverError) {
  const DampedOscillator sys(2.0 * std::numbers::pi * 50.0, 0.05);
  // One output interval spans ten periods; at rtol 1e-8 that needs hundreds of steps.
  const double dt = 0.2;
  auto ignore = [](long, double, const double*, const double*) {};
  try {
    IntegrateCvode(sys, 0.0, dt, 3, Settings(1e-8, 1e-14, 20), GetParam(), ignore);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("CV_TOO_MUCH_WORK"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(
      IntegrateCvode(sys, 0.0, dt, 3, Settings(1e-8, 1e-14, 1000000), GetParam(), ignore));
}

// max_steps through the public options, counted across root restarts.
TEST(ReferenceIntegrator, MaxStepsFromOptions) {
  const DampedOscillator sys(2.0 * std::numbers::pi * 50.0, 0.05);
  IntegratorOptions options;
  options.kind = IntegratorKind::kReference;
  options.rtol = 1e-8;
  options.max_steps = 20;
  auto ignore = [](long, double, const double*, const double*) {};
  EXPECT_THROW(IntegrateReference(sys, 0.0, 0.2, 3, options, ignore), SolverError);
}

struct ModelFailure : std::runtime_error {
  ModelFailure() : std::runtime_error("model failure") {}
};

// An exception thrown inside the right-hand side crosses CVODE's C frames safely and reaches
// the caller unchanged.
TEST_P(ReferenceIntegratorModes, ExceptionFromDerivativesPropagates) {
  class Throwing : public DampedOscillator {
   public:
    Throwing() : DampedOscillator(100.0, 0.1) {}
    void Derivatives(double t, const double* x, double* xdot) const override {
      if (t > 0.01) throw ModelFailure();
      DampedOscillator::Derivatives(t, x, xdot);
    }
  };
  auto ignore = [](long, double, const double*, const double*) {};
  EXPECT_THROW(IntegrateCvode(Throwing(), 0.0, 1e-3, 50, Settings(1e-6, 1e-12), GetParam(), ignore),
               ModelFailure);
}

// The same for an exception thrown by a root function.
TEST_P(ReferenceIntegratorModes, ExceptionFromRootsPropagates) {
  class Throwing : public PulsedDecay {
   public:
    void Roots(double t, const double* x, double* g) const override {
      if (t > 0.02) throw ModelFailure();
      PulsedDecay::Roots(t, x, g);
    }
  };
  auto ignore = [](long, double, const double*, const double*) {};
  EXPECT_THROW(IntegrateCvode(Throwing(), 0.0, 1e-3, 50, Settings(1e-6, 1e-12), GetParam(), ignore),
               ModelFailure);
}

// A model that turns non-finite from some time on cannot be integrated past it: SolverError
// naming CVode (not an endless creep towards that time), never NaN samples.
TEST_P(ReferenceIntegratorModes, NonFiniteDerivativeThrowsSolverError) {
  class Blowup : public DampedOscillator {
   public:
    Blowup() : DampedOscillator(100.0, 0.1) {}
    void Derivatives(double t, const double* x, double* xdot) const override {
      DampedOscillator::Derivatives(t, x, xdot);
      if (t > 0.01) xdot[1] = std::numeric_limits<double>::quiet_NaN();
    }
  };
  bool saw_nan = false;
  auto check = [&](long, double, const double* x, const double*) {
    saw_nan = saw_nan || !std::isfinite(x[0]) || !std::isfinite(x[1]);
  };
  try {
    IntegrateCvode(Blowup(), 0.0, 1e-3, 50, Settings(1e-6, 1e-12), GetParam(), check);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("CVode"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(saw_nan);
}

// Bad arguments are ConfigErrors; n = 0 is an empty, valid request.
TEST(ReferenceIntegrator, RejectsBadArguments) {
  const DampedOscillator sys(100.0, 0.1);
  auto ignore = [](long, double, const double*, const double*) {};
  IntegratorOptions options;
  options.kind = IntegratorKind::kReference;
  EXPECT_THROW(IntegrateReference(sys, 0.0, 0.0, 10, options, ignore), ConfigError);
  EXPECT_THROW(IntegrateReference(sys, 0.0, -1e-3, 10, options, ignore), ConfigError);
  EXPECT_THROW(IntegrateReference(sys, 0.0, 1e-3, -1, options, ignore), ConfigError);
  EXPECT_THROW(IntegrateReference(sys, std::nan(""), 1e-3, 10, options, ignore), ConfigError);
  IntegratorOptions bad = options;
  bad.rtol = 0.0;
  EXPECT_THROW(IntegrateReference(sys, 0.0, 1e-3, 10, bad, ignore), ConfigError);
  bad = options;
  bad.atol = -1.0;
  EXPECT_THROW(IntegrateReference(sys, 0.0, 1e-3, 10, bad, ignore), ConfigError);
  bad = options;
  bad.max_steps = -5;
  EXPECT_THROW(IntegrateReference(sys, 0.0, 1e-3, 10, bad, ignore), ConfigError);

  long calls = 0;
  const IntegratorStats stats = IntegrateReference(
      sys, 0.0, 1e-3, 0, options, [&](long, double, const double*, const double*) { ++calls; });
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(stats.steps, 0);
}

// The internal settings validate on their own, naming the field.
TEST(CvodeSettings, DefaultsAreValidAndBadFieldsAreNamed) {
  EXPECT_NO_THROW(CvodeSettings().Validate());
  CvodeSettings s;
  s.rtol = -1.0;
  try {
    s.Validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rtol"), std::string::npos);
  }
}

}  // namespace
}  // namespace bt::twin
