// Reproduction of the seed paper's twin runs ([Fan2025] §4–§5; its numbers are discussed in
// docs/model.md, "The seed paper's numbers and their inconsistencies").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "signal/time_stats.h"
#include "twin/simulate.h"
#include "twin/twin_test_util.h"

namespace bt::twin {
namespace {

using testing::Envelope;
using testing::Rms;
using testing::Tail;

// 1. Healthy 6205 at 1750 rpm, 900 N, 12 kHz, 1 s: stationary, Gaussian-like (kurtosis 3 within
// 4σ of its sampling spread sqrt(24/N)), no envelope line at BPFO or BPFI.
TEST(PaperReproduction, HealthyIsStationaryAndFeatureless) {
  TwinParameters p = DefaultTwinParameters("6205");
  SimOptions o;
  o.duration_s = 1;
  o.fs_hz = 12000;
  o.seed = 7;
  const auto r = Simulate(p, o);
  const auto& v = r.channels[r.ChannelIndex("vertical")].samples;
  const std::size_t half = v.size() / 2;
  const double rms1 = Rms(std::span(v).first(half)), rms2 = Rms(std::span(v).subspan(half));
  EXPECT_NEAR(rms1 / rms2, 1.0, 0.05);
  const double kurt = signal::ComputeTimeStats(v).kurtosis;
  EXPECT_NEAR(kurt, 3.0, 4 * std::sqrt(24.0 / v.size()));
  const auto env = Envelope(v, o.fs_hz);
  const FaultOrders ord = TwinFaultOrders(p);
  for (double f : {ord.bpfo, ord.bpfi}) {
    const auto peak = signal::FindPeak(env, f * p.operating.shaft_speed_hz, 2.0);
    EXPECT_LT(peak.snr, 6.0) << "line at " << f * p.operating.shaft_speed_hz << " Hz";
  }
}

// 2. Outer race, 5 s with motor and load ramps (1 s each): the vibration settles after the
// ramps, then shows impulses every 1/BPFO.
TEST(PaperReproduction, OuterRaceSettlesThenImpactsAtBpfo) {
  TwinParameters p = DefaultTwinParameters("6205");
  p.defect.location = DefectLocation::kOuterRace;
  p.operating.speed_profile = SpeedProfile::kRamp;
  p.operating.speed_ramp_s = 1.0;
  p.operating.load_ramp_s = 1.0;
  SimOptions o;
  o.duration_s = 5;
  o.fs_hz = 12000;
  o.seed = 3;
  const auto r = Simulate(p, o);
  const auto& v = r.channels[r.ChannelIndex("vertical")].samples;
  // RMS in 0.1 s windows; settled = from the first window after which every window stays
  // within ±15 % of the mean RMS of the last 2 s.
  const int win = 1200;
  std::vector<double> rms;
  for (std::size_t i = 0; i + win <= v.size(); i += win)
    rms.push_back(Rms(std::span(v).subspan(i, win)));
  double ref = 0;
  for (std::size_t i = rms.size() - 20; i < rms.size(); ++i) ref += rms[i] / 20;
  std::size_t settled = rms.size();
  for (std::size_t i = rms.size(); i-- > 0;) {
    if (std::abs(rms[i] / ref - 1) > 0.15) break;
    settled = i;
  }
  const double t_settle = settled * 0.1;
  std::printf("outer race: settled after %.1f s (paper: about 1.2 s); steady RMS %.3f g\n",
              t_settle, ref);
  EXPECT_GE(t_settle, 0.5);  // Not before the ramps have built up speed and load.
  EXPECT_LE(t_settle, 2.0);
  const double bpfo = TwinFaultOrders(p).bpfo * p.operating.shaft_speed_hz;
  const auto env = Envelope(Tail(r, "vertical", 2.0), o.fs_hz);
  const auto peak = signal::FindPeak(env, bpfo, 1.0);
  EXPECT_GT(peak.snr, 20.0);
  EXPECT_NEAR(peak.frequency_hz, bpfo, env.resolution_hz);
  // Impacts are impulsive: the steady part is far from Gaussian.
  EXPECT_GT(signal::ComputeTimeStats(Tail(r, "vertical", 2.0)).kurtosis, 3.5);
}

// Relative offset of the twin's envelope fault line (3 s at 12 kHz, sub-bin peak, SNR > 10)
// from the kinematic BPFO or BPFI of `p`, with Randall & Antoni's random slip (1 % of the ball
// spacing: successive impacts jitter by 1.4 %).
double LineOffsetFromKinematics(TwinParameters p) {
  p.effects.slip_std_fraction = 0.01;
  SimOptions o;
  o.duration_s = 3;
  o.discard_s = 0.2;
  o.fs_hz = 12000;
  o.seed = 11;
  const auto r = Simulate(p, o);
  const FaultOrders ord = TwinFaultOrders(p);
  const double theory = (p.defect.location == DefectLocation::kOuterRace ? ord.bpfo : ord.bpfi) *
                        p.operating.shaft_speed_hz;
  const auto env = Envelope(Tail(r, "vertical", 0), o.fs_hz);
  const auto peak = signal::FindPeak(env, theory, 1.0);
  EXPECT_GT(peak.snr, 10.0);
  return (peak.frequency_hz - theory) / theory;
}

// 3. The paper's §5.2 table for the 6203 at 1500 rpm, our twin beside it.
TEST(PaperReproduction, FaultFrequencyTable) {
  // Arithmetic check of the paper's own error rates ([Fan2025] §5.2; docs/model.md).
  const double outer_err = std::abs(76.67 - 76.35) / 76.35;
  const double inner_err_theory = std::abs(123.3 - 123.64) / 123.64;
  const double inner_err_twin = std::abs(123.3 - 123.64) / 123.3;
  EXPECT_NEAR(outer_err * 100, 0.419, 0.0005);
  EXPECT_NEAR(inner_err_theory * 100, 0.275, 0.0005);  // Not the paper's 0.276 %...
  EXPECT_NEAR(inner_err_twin * 100, 0.276, 0.0005);    // ...which divides by the twin value.

  std::printf("%-6s %10s %10s %10s %9s | %10s %10s %9s\n", "fault", "theory", "twin", "paper",
              "paper%", "our theory", "our twin", "our err%");
  for (DefectLocation loc : {DefectLocation::kOuterRace, DefectLocation::kInnerRace}) {
    TwinParameters p = DefaultTwinParameters("6203");
    p.operating.shaft_speed_hz = 25.0;
    p.defect.location = loc;
    const bool outer = loc == DefectLocation::kOuterRace;
    const double err = LineOffsetFromKinematics(p);
    const FaultOrders ord = TwinFaultOrders(p);
    const double theory = (outer ? ord.bpfo : ord.bpfi) * 25.0;
    std::printf("%-6s %10.2f %10.2f %10.2f %9.3f | %10.4f %10.4f %9.4f\n",
                outer ? "outer" : "inner", outer ? 76.35 : 123.64, outer ? 76.67 : 123.3,
                outer ? 76.5 : 123.3, outer ? 0.419 : 0.276, theory, theory * (1 + err), err * 100);
    EXPECT_LT(std::abs(err), 0.0005);  // Spec: within 0.05 % of theory with sub-bin estimation.
  }
  // The 6205 (CWRU) at its default 1750 rpm, for docs/model.md "Slip as default physics".
  for (DefectLocation loc : {DefectLocation::kOuterRace, DefectLocation::kInnerRace}) {
    TwinParameters p = DefaultTwinParameters("6205");
    p.defect.location = loc;
    const FaultOrders ord = TwinFaultOrders(p);
    const double theory =
        (loc == DefectLocation::kOuterRace ? ord.bpfo : ord.bpfi) * p.operating.shaft_speed_hz;
    const double err = LineOffsetFromKinematics(p);
    std::printf("6205 %-6s theory %.4f Hz, twin %.4f Hz, err %.4f %%\n",
                loc == DefectLocation::kOuterRace ? "outer" : "inner", theory, theory * (1 + err),
                err * 100);
    EXPECT_LT(std::abs(err), 0.0005);
  }
}

// 4. Halving the fast integrator's step changes the signal RMS by less than 1 %.
TEST(PaperReproduction, FastIntegratorConverged) {
  TwinParameters p = DefaultTwinParameters("6205");
  p.defect.location = DefectLocation::kOuterRace;
  p.noise.gaussian_std_g = 0;  // Compare the dynamics, not the (identical) noise.
  SimOptions o;
  o.duration_s = 0.5;
  o.fs_hz = 12000;
  const auto a = SimulateWithStats(p, o);
  o.integrator.fast_max_step_s = 0.5 / a.internal_rate_hz;
  const auto b = SimulateWithStats(p, o);
  EXPECT_EQ(b.stats.steps, 2 * a.stats.steps);
  for (const char* ch : {"horizontal", "vertical"}) {
    const double ra = Rms(Tail(a.recording, ch, 0)), rb = Rms(Tail(b.recording, ch, 0));
    EXPECT_NEAR(ra / rb, 1.0, 0.01) << ch;
  }
}

}  // namespace
}  // namespace bt::twin
