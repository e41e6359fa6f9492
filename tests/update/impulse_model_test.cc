// The independent test-signal generator itself (tests/update/impulse_model.h): its lines sit
// where the kinematics put them, speed moves every shaft-locked line by the same ratio, slip
// smears only the fault lines, and the line frequency stays fixed. Peaks are located with a
// direct DFT here, not with the signal library the update uses.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "update/impulse_model.h"

namespace bt::testing {
namespace {

double DftAmplitude(const std::vector<double>& x, double fs, double f) {
  std::complex<double> s = 0;
  const double w = 2 * std::numbers::pi * f / fs;
  for (std::size_t i = 0; i < x.size(); ++i)
    s += x[i] * std::polar(1.0, -w * static_cast<double>(i));
  return 2 * std::abs(s) / static_cast<double>(x.size());
}

// The frequency of the largest DFT amplitude in [f0·(1 − span), f0·(1 + span)].
double PeakNear(const std::vector<double>& x, double fs, double f0, double span) {
  double best_f = f0, best_a = -1;
  for (int k = -200; k <= 200; ++k) {
    const double f = f0 * (1 + span * k / 200.0);
    const double a = DftAmplitude(x, fs, f);
    if (a > best_a) {
      best_a = a;
      best_f = f;
    }
  }
  return best_f;
}

std::vector<double> SquaredEnvelopeProxy(const std::vector<double>& x) {
  std::vector<double> e(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) e[i] = x[i] * x[i];
  return e;
}

ImpulseModel Short() {
  ImpulseModel g;
  g.duration_s = 2.0;
  g.fs_hz = 12000;
  g.noise_g = 0.01;
  g.line_harmonics_g = {0.1};
  return g;
}

TEST(ImpulseModelTest, SpeedMovesShaftAndFaultLinesTogetherAndTheLineStays) {
  ImpulseModel g = Short();
  const double bpfo_formula = 4.5 * g.shaft_hz * (1 - 7.94 / 39.04);
  EXPECT_NEAR(g.Bpfo(), bpfo_formula, 1e-9);
  const std::vector<double> a = g.Generate();
  g.shaft_hz *= 1.01;
  const std::vector<double> b = g.Generate();
  const double f1a = PeakNear(a, g.fs_hz, 1797.0 / 60, 0.03);
  const double f1b = PeakNear(b, g.fs_hz, 1797.0 / 60, 0.03);
  const double fa = PeakNear(SquaredEnvelopeProxy(a), g.fs_hz, bpfo_formula, 0.03);
  const double fb = PeakNear(SquaredEnvelopeProxy(b), g.fs_hz, bpfo_formula, 0.03);
  // A 2 s record resolves 0.5 Hz; the scan steps 0.015% of f0.
  EXPECT_NEAR(f1b / f1a, 1.01, 0.004);
  EXPECT_NEAR(fb / fa, 1.01, 0.004);
  EXPECT_NEAR(fa, bpfo_formula, 0.5);
  EXPECT_NEAR(PeakNear(b, g.fs_hz, 50.0, 0.03), 50.0, 0.3);
}

TEST(ImpulseModelTest, SlipSmearsTheFaultLinesOnly) {
  ImpulseModel g = Short();
  const std::vector<double> a = g.Generate();
  g.slip_fraction = 0.02;
  const std::vector<double> b = g.Generate();
  const double f3 = 3 * g.Bpfo();
  // The 3rd envelope harmonic loses most of its level to the smear (a random walk of phase).
  const std::vector<double> ea = SquaredEnvelopeProxy(a), eb = SquaredEnvelopeProxy(b);
  EXPECT_LT(DftAmplitude(eb, g.fs_hz, PeakNear(eb, g.fs_hz, f3, 0.01)),
            0.7 * DftAmplitude(ea, g.fs_hz, f3));
  // The 1× line keeps its frequency and level.
  const double fr = g.shaft_hz;
  EXPECT_NEAR(PeakNear(b, g.fs_hz, fr, 0.03), fr, 0.3);
  EXPECT_NEAR(DftAmplitude(b, g.fs_hz, fr), DftAmplitude(a, g.fs_hz, fr), 0.01);
}

}  // namespace
}  // namespace bt::testing
