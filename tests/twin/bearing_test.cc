// Geometry-derived bearing quantities against the values tabulated in docs/model.md ("Defects",
// "Ball–race stiffness") and docs/signal.md §2.1; sources in docs/references.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/error.h"
#include "twin/components/bearing.h"
#include "twin/twin_parameters.h"

namespace bt::twin {
namespace {

ingest::BearingGeometry Geometry(double d_mm, double dp_mm, int n) {
  ingest::BearingGeometry g;
  g.id = "test";
  g.ball_diameter_m = d_mm * 1e-3;
  g.pitch_diameter_m = dp_mm * 1e-3;
  g.num_balls = n;
  return g;
}

// The K_b table of docs/model.md, "Ball–race stiffness" ([HarrisKotzalas] formulas; three
// significant digits, so 1 %).
TEST(HertzBallStiffness, MatchesHarrisTable) {
  EXPECT_NEAR(HertzBallStiffness(Geometry(7.94, 39.04, 9), 0.52), 9.28e9, 0.01 * 9.28e9);
  EXPECT_NEAR(HertzBallStiffness(Geometry(7.94, 39.04, 9), 0.515), 1.03e10, 0.01 * 1.03e10);
  EXPECT_NEAR(HertzBallStiffness(Geometry(6.75, 28.55, 8), 0.53), 7.45e9, 0.01 * 7.45e9);
  EXPECT_NEAR(HertzBallStiffness(Geometry(7.92, 34.55, 8), 0.52), 9.26e9, 0.01 * 9.26e9);
}

// docs/model.md, "Defects": B = 1 mm, d = 7.94 mm, D = 39.32 mm gives 2.42° on the outer race
// and 3.65° on the inner race; the depth is capped at the ball's drop, 31.6 µm.
TEST(Bearing, DefectSpanUsesEachRaceRadius) {
  TwinParameters p = DefaultTwinParameters("6205");
  p.geometry = Geometry(7.94, 39.32, 9);
  p.defect.width_m = 1e-3;
  p.defect.depth_m = 0.6e-3;
  p.defect.location = DefectLocation::kOuterRace;
  Bearing outer(p, 0, 1);
  EXPECT_NEAR(outer.defect_span_rad() * 180 / M_PI, 2.42, 0.005);
  EXPECT_NEAR(outer.defect_depth_m(), 31.6e-6, 0.05e-6);
  p.defect.location = DefectLocation::kInnerRace;
  Bearing inner(p, 0, 1);
  EXPECT_NEAR(inner.defect_span_rad() * 180 / M_PI, 3.65, 0.005);
  p.defect.depth_m = 10e-6;  // Shallower than the ball drop: the true depth rules.
  Bearing shallow(p, 0, 1);
  EXPECT_DOUBLE_EQ(shallow.defect_depth_m(), 10e-6);
}

// Kinematic ratios: cage (1 − r)/2 and spin (D/2d)(1 − r²), docs/signal.md §2.1 for the 6203.
TEST(Bearing, KinematicRatios) {
  TwinParameters p = DefaultTwinParameters("6205");
  p.geometry = Geometry(6.75, 28.55, 8);
  Bearing b(p, 0, 1);
  EXPECT_NEAR(b.cage_ratio() * 25, 9.54466, 1e-5);
  EXPECT_NEAR(b.spin_ratio() * 25, 49.91503, 1e-5);
  const FaultOrders o = TwinFaultOrders(p);
  EXPECT_NEAR(o.bpfo * 25, 76.35727, 1e-5);
  EXPECT_NEAR(o.bpfi * 25, 123.64273, 1e-5);
}

// A rectangular profile exposes 2 roots per ball, sign-changing exactly at the window edges.
TEST(Bearing, RectangularProfileRootsMarkEdges) {
  TwinParameters p = DefaultTwinParameters("6205");
  p.defect.location = DefectLocation::kOuterRace;
  p.defect.profile = DefectProfile::kRectangular;
  Bearing b(p, 0, 1);
  ASSERT_EQ(b.num_roots(), 2 * p.geometry.num_balls);
  // Put ball 0 exactly on the leading edge: θ_s = (φ_d − span/2) / cage_ratio.
  double x[Bearing::kNumStates] = {};
  const double lead = p.defect.angle_rad - 0.5 * b.defect_span_rad();
  double f = 1, load = 0;
  const double* in[2] = {&f, &load};
  std::vector<double> g(b.num_roots());
  x[10] = lead / b.cage_ratio();
  b.CalcRoots(0, x, in, g.data());
  EXPECT_NEAR(g[0], 0, 1e-12);
  x[10] = (lead + b.defect_span_rad()) / b.cage_ratio();
  b.CalcRoots(0, x, in, g.data());
  EXPECT_NEAR(g[1], 0, 1e-12);
  EXPECT_GT(std::abs(g[0]), 1e-3);
  p.defect.profile = DefectProfile::kSmooth;
  EXPECT_EQ(Bearing(p, 0, 1).num_roots(), 0);
}

// Harris's radial integral J_r(ε) = (1/2π)∫ [1 − (1 − cos ψ)/(2ε)]^1.5 cos ψ dψ over the load
// zone, by Simpson's rule; ε = 0.5 (zero clearance) gives Stribeck's 1/J_r ≈ 4.37.
double HarrisJr(double eps) {
  const double half = std::acos(std::max(-1.0, 1 - 2 * eps));
  const int n = 2000;
  auto f = [&](double psi) {
    const double base = std::max(0.0, 1 - (1 - std::cos(psi)) / (2 * eps));
    return std::pow(base, 1.5) * std::cos(psi);
  };
  double sum = f(-half) + f(half);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(-half + 2 * half * i / n);
  return sum * (2 * half / n) / 3 / (2 * M_PI);
}

// docs/model.md "Load path": at static equilibrium the balls carry the declared radial load,
// centred at 6 o'clock, with Harris's zero-clearance distribution; zero load leaves them idle.
TEST(Bearing, StaticBallLoadsCarryTheDeclaredLoad) {
  const double jr = HarrisJr(0.5);
  EXPECT_NEAR(1 / jr, 4.37, 0.01);
  for (const char* id : {"6205", "6203"}) {
    for (double load : {0.0, 200.0, 900.0, 5000.0, 11000.0}) {
      SCOPED_TRACE(std::string(id) + " at " + std::to_string(load) + " N");
      TwinParameters p = DefaultTwinParameters(id);
      p.operating.radial_load_n = load;
      p.operating.bearing_carries_load = true;
      p.effects.slip_std_fraction = 0;  // The ideal ball set of the closed form.
      const Bearing b(p, 0, 1);
      const double f = p.operating.shaft_speed_hz;
      const double* in[2] = {&f, &load};
      double x[Bearing::kNumStates];
      b.CalcInitialState(in, x);
      const int n = p.geometry.num_balls;
      std::vector<double> phi(n), q(n);
      b.BallLoads(x, phi.data(), q.data());
      double fx = 0, fy = 0, qmax = 0, wsum = 0, wphi = 0;
      for (int j = 0; j < n; ++j) {
        fx += q[j] * std::cos(phi[j]);
        fy += q[j] * std::sin(phi[j]);
        qmax = std::max(qmax, q[j]);
        const double a = phi[j] < 0 ? phi[j] + 2 * M_PI : phi[j];
        wsum += q[j];
        wphi += q[j] * a;
      }
      if (load == 0) {
        EXPECT_EQ(qmax, 0);
        continue;
      }
      EXPECT_NEAR(-fy, load, 0.01 * load);
      EXPECT_NEAR(fx, 0, 0.01 * load);
      // Load zone: centred on 6 o'clock within half a ball spacing, lower half only.
      EXPECT_NEAR(wphi / wsum, 1.5 * M_PI, M_PI / n);
      const double q_harris = load / (n * jr * std::cos(p.geometry.contact_angle_rad));
      EXPECT_NEAR(qmax, q_harris, 0.1 * q_harris);
      for (int j = 0; j < n; ++j) {
        const double psi = phi[j] - 1.5 * M_PI;
        const double base = std::max(0.0, 1 - (1 - std::cos(psi)) / (2 * 0.5));
        EXPECT_NEAR(q[j], q_harris * std::pow(base, 1.5), 0.1 * q_harris) << "ball " << j;
        if (q[j] > 1e-3 * qmax) {
          EXPECT_LT(std::sin(phi[j]), 0.05) << "ball " << j;
        }
      }
    }
  }
}

}  // namespace
}  // namespace bt::twin
