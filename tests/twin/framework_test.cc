// Diagram wiring: checks at Connect/Build, and the evaluation order of the right-hand side.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/error.h"
#include "twin/components/accelerometer.h"
#include "twin/components/bearing.h"
#include "twin/components/hybrid_noise.h"
#include "twin/components/hydraulic_load.h"
#include "twin/components/motor_shaft.h"
#include "twin/framework/diagram_builder.h"
#include "twin/twin_parameters.h"

namespace bt::twin {
namespace {

// u(t) = 2t, continuous, stateless.
class Ramp final : public Component {
 public:
  Ramp() : Component("ramp") { out_ = &DeclareOutputPort("u", 1, PortRate::kContinuous); }
  const OutputPort& out() const { return *out_; }
  void CalcContinuous(double t, const double*, const double* const*, double* const* o,
                      double*) const override {
    o[0][0] = 2 * t;
  }

 private:
  const OutputPort* out_;
};

// x' = u − x, output y = 3x.
class Lag final : public Component {
 public:
  Lag() : Component("lag") {
    in_ = &DeclareInputPort("u", 1, PortRate::kContinuous);
    y_ = &DeclareOutputPort("y", 1, PortRate::kContinuous);
  }
  const InputPort& in() const { return *in_; }
  const OutputPort& y() const { return *y_; }
  int num_continuous_states() const override { return 1; }
  void CalcInitialState(const double* const*, double* x0) const override { x0[0] = 0.5; }
  void CalcContinuous(double, const double* x, const double* const* in, double* const* o,
                      double* xd) const override {
    xd[0] = in[0][0] - x[0];
    o[0][0] = 3 * x[0];
  }

 private:
  const InputPort* in_;
  const OutputPort* y_;
};

TwinParameters Params() { return DefaultTwinParameters("6205"); }

// Derivatives follow the wiring: the lag sees the ramp's value at the same t.
TEST(Diagram, DerivativesFollowWiring) {
  DiagramBuilder b;
  auto& lag = b.Add<Lag>();  // Added first: evaluation must still run the ramp before it.
  auto& ramp = b.Add<Ramp>();
  b.Connect(ramp.out(), lag.in());
  auto d = b.Build();
  ASSERT_EQ(d->num_states(), 1);
  double x0 = 0;
  d->InitialState(&x0);
  EXPECT_EQ(x0, 0.5);
  double x = 0.25, xd = 0;
  d->Derivatives(1.5, &x, &xd);
  EXPECT_DOUBLE_EQ(xd, 2 * 1.5 - 0.25);
  double y = 0;
  d->EvalContinuousOutput(lag.y(), 1.5, &x, &xd, &y);
  EXPECT_DOUBLE_EQ(y, 0.75);
}

TEST(DiagramBuilder, RejectsUnconnectedInput) {
  DiagramBuilder b;
  b.Add<Lag>();
  try {
    b.Build();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lag.u is not connected"), std::string::npos) << e.what();
  }
}

TEST(DiagramBuilder, RejectsSizeMismatch) {
  DiagramBuilder b;
  auto p = Params();
  auto& bearing = b.Add<Bearing>(p, 1, 10.0);
  auto& sensor = b.Add<Accelerometer>(0.42, p.effects);
  // The 5-DoF acceleration vector cannot feed the one-DoF sensor input.
  try {
    b.Connect(bearing.acceleration_output(), sensor.acceleration_input());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("size 5 != 1"), std::string::npos) << e.what();
  }
}

TEST(DiagramBuilder, RejectsSampledIntoContinuousAndDoubleWiring) {
  DiagramBuilder b;
  auto p = Params();
  auto& noise = b.Add<HybridNoise>(p.noise, 1);
  auto& lag = b.Add<Lag>();
  auto& ramp = b.Add<Ramp>();
  EXPECT_THROW(b.Connect(noise.noise_output(), lag.in()), ConfigError);
  b.Connect(ramp.out(), lag.in());
  EXPECT_THROW(b.Connect(ramp.out(), lag.in()), ConfigError);
  DiagramBuilder other;
  auto& foreign = other.Add<Ramp>();
  EXPECT_THROW(b.Connect(foreign.out(), lag.in()), ConfigError);
}

// y = u, stateless: two of them wired in a ring form an algebraic loop.
class PassThrough final : public Component {
 public:
  explicit PassThrough(const std::string& name) : Component(name) {
    in_ = &DeclareInputPort("u", 1, PortRate::kContinuous);
    y_ = &DeclareOutputPort("y", 1, PortRate::kContinuous);
  }
  const InputPort& in() const { return *in_; }
  const OutputPort& y() const { return *y_; }
  void CalcContinuous(double, const double*, const double* const* in, double* const* o,
                      double*) const override {
    o[0][0] = in[0][0];
  }

 private:
  const InputPort* in_;
  const OutputPort* y_;
};

// The loop error names every component of the cycle, in wiring order, not just one of them.
TEST(DiagramBuilder, AlgebraicLoopErrorNamesTheWholeCycle) {
  DiagramBuilder b;
  auto& lag = b.Add<Lag>();
  auto& first = b.Add<PassThrough>("first");
  auto& second = b.Add<PassThrough>("second");
  auto& third = b.Add<PassThrough>("third");
  b.Connect(first.y(), second.in());
  b.Connect(second.y(), third.in());
  b.Connect(third.y(), first.in());
  b.Connect(third.y(), lag.in());  // Outside the cycle: must not appear in it.
  try {
    b.Build();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'first' -> 'second' -> 'third' -> 'first'"), std::string::npos) << what;
    EXPECT_EQ(what.find("lag"), std::string::npos) << what;
  }
}

// A builder hands its components to the first diagram; building again is an error, not an
// empty diagram.
TEST(DiagramBuilder, BuildingTwiceIsAnError) {
  DiagramBuilder b;
  auto& lag = b.Add<Lag>();
  auto& ramp = b.Add<Ramp>();
  b.Connect(ramp.out(), lag.in());
  auto d = b.Build();
  EXPECT_EQ(d->num_states(), 1);
  try {
    b.Build();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("called twice"), std::string::npos) << e.what();
  }
}

TEST(Component, UnknownPortNamesListTheKnownOnes) {
  auto p = Params();
  Bearing bearing(p, 1, 10.0);
  EXPECT_EQ(&bearing.GetInputPort("shaft_speed"), &bearing.shaft_speed_input());
  try {
    bearing.GetOutputPort("velocity");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("accel_resonator_y"), std::string::npos);
  }
}

// The state x and its derivative x' at the initial state of motor -> bearing <- load.
struct AtRest {
  std::vector<double> x, xd;
};
AtRest BearingAtRest(const TwinParameters& p) {
  DiagramBuilder b;
  auto& motor = b.Add<MotorShaft>(p.operating, p.effects);
  auto& load = b.Add<HydraulicLoad>(p.operating.radial_load_n, 0.0);
  auto& bearing = b.Add<Bearing>(p, 1, 10.0);
  b.Connect(motor.shaft_speed_output(), bearing.shaft_speed_input());
  b.Connect(load.radial_load_output(), bearing.radial_load_input());
  auto d = b.Build();
  AtRest r{std::vector<double>(d->num_states()), std::vector<double>(d->num_states())};
  d->InitialState(r.x.data());
  d->Derivatives(0, r.x.data(), r.xd.data());
  return r;
}

// The bearing starts in static equilibrium: at rest, every acceleration is ~0, and the
// springs to ground carry the whole weight plus load (vertical force balance). The seed's
// reading of the load (the default): a force on the shaft, shared by K_s and the bearing.
TEST(Bearing, StartsInStaticEquilibrium) {
  auto p = Params();
  const AtRest r = BearingAtRest(p);
  const std::vector<double>& x = r.x;
  const std::vector<double>& xd = r.xd;
  for (int i = 5; i < 10; ++i) EXPECT_LT(std::abs(xd[i]), 1e-6) << i;
  const auto& s = p.structure;
  const double g = s.gravity_m_per_s2;
  const double support = s.shaft_stiffness_n_per_m * x[1] + s.pedestal_stiffness_n_per_m * x[3];
  const double total =
      p.operating.radial_load_n + (s.shaft_mass_kg + s.pedestal_mass_kg + s.resonator_mass_kg) * g;
  EXPECT_NEAR(-support, total, 1e-6 * total);
  EXPECT_DOUBLE_EQ(xd[10], 2 * M_PI * p.operating.shaft_speed_hz);
}

// The bearing starts in static equilibrium: at rest, every acceleration is ~0, and the
// pedestal's spring to ground carries the bearing load plus the weight of pedestal and
// resonator (docs/model.md "Load path": the shaft supports carry only the shaft). Exactly for
// the ideal ball set; with slip, whose offsets move the balls off the set the supports'
// reference was solved for, within 1 % of the load.
TEST(Bearing, StartsInStaticEquilibriumWithTheBearingCarryingTheLoad) {
  for (double slip : {0.0, 0.01}) {
    SCOPED_TRACE("slip " + std::to_string(slip));
    auto p = Params();
    p.operating.bearing_carries_load = true;
    p.effects.slip_std_fraction = slip;
    const AtRest r = BearingAtRest(p);
    const std::vector<double>& x = r.x;
    const std::vector<double>& xd = r.xd;
    for (int i = 5; i < 10; ++i) EXPECT_LT(std::abs(xd[i]), 1e-6) << i;
    const auto& s = p.structure;
    const double g = s.gravity_m_per_s2;
    const double support = s.pedestal_stiffness_n_per_m * x[3];
    const double weights = (s.pedestal_mass_kg + s.resonator_mass_kg) * g;
    const double load_n = p.operating.radial_load_n;
    EXPECT_NEAR(-support, load_n + weights, (slip == 0 ? 1e-6 : 1e-2) * load_n);
    EXPECT_DOUBLE_EQ(xd[10], 2 * M_PI * p.operating.shaft_speed_hz);
  }
}

}  // namespace
}  // namespace bt::twin
