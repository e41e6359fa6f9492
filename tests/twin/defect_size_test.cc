// Size response of the extended defect (docs/model.md "Extended defects"): RMS and the envelope
// fault-line amplitude do not fall as the spall widens, at a fixed depth limit, as long as the
// exit impact follows the entry within half a period of the shaft-on-balls contact mode.
// Beyond that the two events interfere in that mode and the response oscillates with the width
// (documented with the full 0.1–5 mm table; issue 11's 4 mm target is not met).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "twin/components/bearing.h"

#include "signal/envelope.h"
#include "signal/time_stats.h"
#include "twin/simulate.h"
#include "twin/twin_test_util.h"

namespace bt::twin {
namespace {

using testing::Envelope;
using testing::Rms;
using testing::Tail;

struct Stat {
  double mean = 0, sd = 0;
};

Stat MeanSd(const std::vector<double>& v) {
  Stat s;
  for (double x : v) s.mean += x / v.size();
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean) / (v.size() - 1);
  s.sd = std::sqrt(s.sd);
  return s;
}

// Period [s] of the shaft-against-pedestal mode on the linearised contact at the static load:
// the higher eigenfrequency of the shaft and pedestal on K_s, K_p and the vertical contact
// stiffness Σ dQ_j/dδ·sin²φ_j, dQ/dδ = 1.5·K_b^(2/3)·Q^(1/3).
double ContactModePeriod(const TwinParameters& p) {
  const Bearing b(p, 0, 1);
  const double f = p.operating.shaft_speed_hz, load = p.operating.radial_load_n;
  const double* in[2] = {&f, &load};
  double x[Bearing::kNumStates];
  b.CalcInitialState(in, x);
  std::vector<double> phi(p.geometry.num_balls), q(p.geometry.num_balls);
  b.BallLoads(x, phi.data(), q.data());
  double kc = 0;
  for (std::size_t j = 0; j < q.size(); ++j) {
    kc += 1.5 * std::cbrt(b.ball_stiffness() * b.ball_stiffness() * q[j]) * std::sin(phi[j]) *
          std::sin(phi[j]);
  }
  const auto& s = p.structure;
  Eigen::Matrix2d k, m;
  k << s.shaft_stiffness_n_per_m + kc, -kc, -kc, s.pedestal_stiffness_n_per_m + kc;
  m << s.shaft_mass_kg, 0, 0, s.pedestal_mass_kg;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> eig(k, m);
  return 2 * M_PI / std::sqrt(eig.eigenvalues().maxCoeff());
}

// Time from the entry to the exit impact: the strike point u_c = B − u_m (docs/model.md) over
// the speed of the ball's contact along the defective race.
double EntryToExitS(const TwinParameters& p, double width_m) {
  const auto& g = p.geometry;
  const double rho = 0.5 * g.ball_diameter_m;
  const double sagitta = rho - std::sqrt(rho * rho - 0.25 * width_m * width_m);
  const double zm = std::min(p.defect.depth_m, sagitta);
  const double uc = width_m - std::sqrt(zm * (2 * rho - zm));
  const FaultOrders o = TwinFaultOrders(p);
  const double w = 2 * M_PI * p.operating.shaft_speed_hz;
  const double v = p.defect.location == DefectLocation::kOuterRace
                       ? o.ftf * w * 0.5 * (g.pitch_diameter_m + g.ball_diameter_m)
                       : (1 - o.ftf) * w * 0.5 * (g.pitch_diameter_m - g.ball_diameter_m);
  return uc / v;
}

// Over a width grid, each feature's seed mean may fall from one width to the next by at most
// three standard errors of the difference, estimated from the seeds themselves (slip and
// noise are the only random parts); no tuned margin. Asserted where both widths have their
// exit within half a contact-mode period of the entry.
void ExpectNonDecreasing(DefectLocation loc, const char* name) {
  const std::vector<double> widths_mm = {0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 4.0};
  const std::vector<std::uint64_t> seeds = {1, 2, 3};
  std::vector<Stat> rms, line;
  std::vector<bool> in_range;
  // Issue 11's twin: the bearing carries the load, extended profile, resonator in band.
  TwinParameters base = DefaultTwinParameters("6205");
  base.operating.bearing_carries_load = true;
  base.defect.profile = DefectProfile::kExtended;
  base.structure.resonator_frequency_hz = 3000;
  base.defect.location = loc;
  base.defect.depth_m = 0.6e-3;
  const double half_period = 0.5 * ContactModePeriod(base);
  std::printf(
      "%s race, depth limit 0.6 mm, contact mode %.0f Hz: width_mm entry-to-exit_ms "
      "rms_g line_g kurtosis\n",
      name, 0.5 / half_period);
  for (double w : widths_mm) {
    std::vector<double> r, l, k;
    for (std::uint64_t seed : seeds) {
      TwinParameters p = base;
      p.defect.width_m = w * 1e-3;
      SimOptions o;
      o.duration_s = 0.6;
      o.discard_s = 0.1;
      o.fs_hz = 12000;
      o.seed = seed;
      const auto rec = Simulate(p, o);
      const auto v = Tail(rec, "vertical", 0);
      const FaultOrders ord = TwinFaultOrders(p);
      const double f =
          (loc == DefectLocation::kOuterRace ? ord.bpfo : ord.bpfi) * p.operating.shaft_speed_hz;
      r.push_back(Rms(v));
      l.push_back(signal::FindPeak(Envelope(v, o.fs_hz), f, 1.0).amplitude);
      k.push_back(signal::ComputeTimeStats(v).kurtosis);
    }
    rms.push_back(MeanSd(r));
    line.push_back(MeanSd(l));
    const double t_d = EntryToExitS(base, w * 1e-3);
    in_range.push_back(t_d <= half_period);
    std::printf("  %5.2f %6.3f %8.4f %8.4f %6.2f\n", w, t_d * 1e3, rms.back().mean,
                line.back().mean, MeanSd(k).mean);
  }
  const double n = seeds.size();
  int checked = 0;
  for (std::size_t i = 0; i + 1 < widths_mm.size(); ++i) {
    if (!in_range[i + 1]) continue;
    ++checked;
    for (const auto* f : {&rms, &line}) {
      const Stat a = (*f)[i], b = (*f)[i + 1];
      const double tol = 3 * std::sqrt((a.sd * a.sd + b.sd * b.sd) / n);
      EXPECT_GE(b.mean, a.mean - tol) << name << (f == &rms ? " RMS" : " fault line") << " from "
                                      << widths_mm[i] << " to " << widths_mm[i + 1] << " mm";
    }
  }
  EXPECT_GE(checked, 3) << name;  // The range holds several grid steps.
  // And it grows at all: the widest checked spall is well above the narrowest.
  EXPECT_GT(rms[checked].mean, 2 * rms.front().mean) << name;
}

TEST(DefectSize, OuterRaceResponseDoesNotFallWithWidth) {
  ExpectNonDecreasing(DefectLocation::kOuterRace, "outer");
}

TEST(DefectSize, InnerRaceResponseDoesNotFallWithWidth) {
  ExpectNonDecreasing(DefectLocation::kInnerRace, "inner");
}

}  // namespace
}  // namespace bt::twin
