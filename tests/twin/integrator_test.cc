// The fast integrator against closed-form solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/error.h"
#include "twin/integrator.h"

namespace bt::twin {
namespace {

// Undamped oscillator x'' = −ω² x, x(0) = 1: x(t) = cos ωt.
class Oscillator final : public OdeSystem {
 public:
  explicit Oscillator(double omega) : omega_(omega) {}
  int num_states() const override { return 2; }
  void InitialState(double* x0) const override {
    x0[0] = 1;
    x0[1] = 0;
  }
  void Derivatives(double, const double* x, double* xd) const override {
    xd[0] = x[1];
    xd[1] = -omega_ * omega_ * x[0];
  }

 private:
  double omega_;
};

double MaxError(double dt_out, double max_step) {
  const double omega = 2 * M_PI * 10;
  Oscillator osc(omega);
  IntegratorOptions opt;
  opt.fast_max_step_s = max_step;
  double err = 0;
  IntegrateFast(osc, 0, dt_out, 101, opt, [&](long, double t, const double* x, const double*) {
    err = std::max(err, std::abs(x[0] - std::cos(omega * t)));
  });
  return err;
}

// RK4 is fourth order: halving the step divides the error by about 16.
TEST(IntegrateFast, FourthOrderConvergence) {
  const double e1 = MaxError(1e-3, 0), e2 = MaxError(1e-3, 0.5e-3);
  EXPECT_LT(e1, 1e-4);
  EXPECT_NEAR(e1 / e2, 16.0, 2.0);
}

// The callback sees exactly n samples at t0 + k·dt_out, with x' = f(t, x) there.
TEST(IntegrateFast, CallbackAtOutputSpacing) {
  Oscillator osc(3.0);
  std::vector<double> times;
  IntegratorOptions opt;
  auto stats = IntegrateFast(osc, 2.0, 0.01, 50, opt,
                             [&](long k, double t, const double* x, const double* xd) {
                               EXPECT_EQ(k, static_cast<long>(times.size()));
                               EXPECT_DOUBLE_EQ(xd[0], x[1]);
                               EXPECT_DOUBLE_EQ(xd[1], -9.0 * x[0]);
                               times.push_back(t);
                             });
  ASSERT_EQ(times.size(), 50u);
  EXPECT_DOUBLE_EQ(times[49], 2.0 + 49 * 0.01);
  EXPECT_EQ(stats.steps, 49);
  EXPECT_EQ(stats.rhs_evals, 49 * 4 + 1);
}

TEST(IntegrateFast, MaxStepsAndDivergence) {
  Oscillator osc(1e5);
  IntegratorOptions opt;
  opt.max_steps = 10;
  EXPECT_THROW(
      IntegrateFast(osc, 0, 1e-4, 100, opt, [](long, double, const double*, const double*) {}),
      SolverError);
  opt.max_steps = 0;  // ω·h = 10 is far beyond RK4's stability limit: must fail loudly.
  EXPECT_THROW(
      IntegrateFast(osc, 0, 1e-4, 2000, opt, [](long, double, const double*, const double*) {}),
      SolverError);
}

TEST(IntegratorOptions, DefaultsValidAndRejections) {
  IntegratorOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.fast_max_step_s = -1;
  EXPECT_THROW(o.Validate(), ConfigError);
  o = {};
  o.rtol = 0;
  EXPECT_THROW(o.Validate(), ConfigError);
  o = {};
  o.max_steps = -5;
  EXPECT_THROW(o.Validate(), ConfigError);
}

}  // namespace
}  // namespace bt::twin
