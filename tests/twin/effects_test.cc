// Each optional effect changes the signal as predicted (docs/model.md "effects").
#include <gtest/gtest.h>

#include <cmath>

#include "twin/simulate.h"
#include "twin/twin_test_util.h"

namespace bt::twin {
namespace {

using testing::Envelope;
using testing::LineConcentration;
using testing::Tail;

constexpr double kG = 9.80665;

SimOptions Options(double duration_s) {
  SimOptions o;
  o.duration_s = duration_s;
  o.fs_hz = 12000;
  o.discard_s = 0.1;
  o.seed = 5;
  return o;
}

TwinParameters Quiet() {
  TwinParameters p = DefaultTwinParameters("6205");
  p.noise.gaussian_std_g = 0;
  return p;
}

// Unbalance m·e·Ω² at 1×. Far below the first mode (240 Hz) the shaft and pedestal move
// together on K_s + K_p (contact much stiffer), so the horizontal pedestal acceleration is
// Ω²·m·e·Ω²/(K_s + K_p); misalignment likewise at 2×. Order-of-magnitude check (factor 1.5).
TEST(Effects, UnbalanceAndMisalignmentLines) {
  TwinParameters p = Quiet();
  p.effects.unbalance_kg_m = 1e-3;
  p.effects.misalignment_force_n = 20;
  const auto r = Simulate(p, Options(1.0));
  const auto s = signal::ComputeAmplitudeSpectrum(Tail(r, "horizontal", 0), 12000);
  const double fr = p.operating.shaft_speed_hz, w = 2 * M_PI * fr;
  const double k = p.structure.shaft_stiffness_n_per_m + p.structure.pedestal_stiffness_n_per_m;
  const double a1 = w * w * (p.effects.unbalance_kg_m * w * w) / k / kG;
  const double a2 = 4 * w * w * p.effects.misalignment_force_n / k / kG;
  const auto l1 = signal::FindPeak(s, fr, 0.5), l2 = signal::FindPeak(s, 2 * fr, 0.5);
  EXPECT_GT(l1.amplitude, a1 / 1.5);
  EXPECT_LT(l1.amplitude, a1 * 1.5);
  EXPECT_GT(l2.amplitude, a2 / 1.5);
  EXPECT_LT(l2.amplitude, a2 * 1.5);
  // Off by default: no 1× line without it.
  const auto r0 = Simulate(Quiet(), Options(1.0));
  const auto s0 = signal::ComputeAmplitudeSpectrum(Tail(r0, "horizontal", 0), 12000);
  EXPECT_LT(signal::FindPeak(s0, fr, 0.5).amplitude, 0.01 * a1);
}

// Line interference: a 50 Hz sinusoid and its 3rd harmonic of the set amplitudes, added at
// the sensor (amplitude spectrum reads the amplitude of a sinusoid).
TEST(Effects, LineInterference) {
  TwinParameters p = DefaultTwinParameters("6205");
  p.effects.line_harmonic_amplitudes_g = {0.05, 0, 0.01};
  const auto r = Simulate(p, Options(1.0));
  const auto s = signal::ComputeAmplitudeSpectrum(Tail(r, "vertical", 0), 12000);
  EXPECT_NEAR(signal::FindPeak(s, 50, 1).amplitude, 0.05, 0.005);
  EXPECT_NEAR(signal::FindPeak(s, 150, 1).amplitude, 0.01, 0.002);
  EXPECT_LT(signal::FindPeak(s, 100, 1).amplitude, 0.002);
}

double EnvelopeLineHz(TwinParameters p, DefectLocation loc, double expected_hz) {
  p.defect.location = loc;
  const auto r = Simulate(p, Options(2.0));
  const auto env = Envelope(Tail(r, "vertical", 0), 12000);
  return signal::FindPeak(env, expected_hz, 3.0).frequency_hz;
}

// A larger effective contact angle lowers r: BPFO rises and BPFI falls, by the kinematic
// amounts (within a quarter of the shift).
TEST(Effects, ContactAngleMovesBpfoAndBpfiApart) {
  TwinParameters base = Quiet();
  TwinParameters shifted = base;
  shifted.effects.contact_angle_shift_rad = 0.35;
  const double fr = base.operating.shaft_speed_hz;
  const FaultOrders o0 = TwinFaultOrders(base), o1 = TwinFaultOrders(shifted);
  const double d_bpfo = (o1.bpfo - o0.bpfo) * fr, d_bpfi = (o1.bpfi - o0.bpfi) * fr;
  ASSERT_GT(d_bpfo, 1.0);
  ASSERT_LT(d_bpfi, -1.0);
  const double bpfo0 = EnvelopeLineHz(base, DefectLocation::kOuterRace, o0.bpfo * fr);
  const double bpfo1 = EnvelopeLineHz(shifted, DefectLocation::kOuterRace, o1.bpfo * fr);
  const double bpfi0 = EnvelopeLineHz(base, DefectLocation::kInnerRace, o0.bpfi * fr);
  const double bpfi1 = EnvelopeLineHz(shifted, DefectLocation::kInnerRace, o1.bpfi * fr);
  EXPECT_NEAR(bpfo1 - bpfo0, d_bpfo, 0.25 * std::abs(d_bpfo));
  EXPECT_NEAR(bpfi1 - bpfi0, d_bpfi, 0.25 * std::abs(d_bpfi));
}

// Random slip and speed fluctuation both spread the fault line's harmonics; the power left in
// the line (its own ±1 bin, relative to ±10 % around it) follows from phase-noise theory:
//  * slip: impact times jitter by σ of the ball spacing, so harmonic h keeps exp(−(2π h σ)²);
//  * speed fluctuation a at f_m is FM of harmonic h (frequency H) with index β = H·a/f_m: the
//    carrier keeps J0(β)² and the sidebands fall f_m = 4 bins away.
TEST(Effects, SlipAndSpeedFluctuationSmearFaultLines) {
  TwinParameters p = Quiet();
  p.defect.location = DefectLocation::kOuterRace;
  const int h = 4;
  const double fh = h * TwinFaultOrders(p).bpfo * p.operating.shaft_speed_hz;
  auto concentration = [&](const TwinParameters& q) {
    const auto r = Simulate(q, Options(2.0));
    return LineConcentration(Envelope(Tail(r, "vertical", 0), 12000), fh, 1);
  };
  const double sharp = concentration(p);
  EXPECT_GT(sharp, 0.9);
  TwinParameters slip = p;
  slip.effects.slip_std_fraction = 0.02;
  const double kept_slip = std::exp(-std::pow(2 * M_PI * h * 0.02, 2));
  EXPECT_NEAR(concentration(slip) / sharp, kept_slip, 0.1);
  TwinParameters fluct = p;
  fluct.effects.speed_fluctuation_fraction = 0.01;
  fluct.effects.speed_fluctuation_hz = 2;
  const double beta = fh * 0.01 / 2;
  const double kept_fm = std::pow(std::cyl_bessel_j(0.0, beta), 2);
  EXPECT_NEAR(concentration(fluct) / sharp, kept_fm, 0.1);
}

// Load-zone modulation load·(1 + m·cos θ_s) puts f_r sidebands around BPFO.
TEST(Effects, LoadModulationAddsShaftSidebands) {
  TwinParameters p = Quiet();
  p.defect.location = DefectLocation::kOuterRace;
  const double fr = p.operating.shaft_speed_hz;
  const double bpfo = TwinFaultOrders(p).bpfo * fr;
  auto sideband = [&](const TwinParameters& q) {
    const auto r = Simulate(q, Options(2.0));
    const auto env = Envelope(Tail(r, "vertical", 0), 12000);
    return signal::FindPeak(env, bpfo + fr, 0.5).amplitude /
           signal::FindPeak(env, bpfo, 0.5).amplitude;
  };
  TwinParameters mod = p;
  mod.effects.load_modulation_index = 0.5;
  EXPECT_GT(sideband(mod), 5 * sideband(p));
}

}  // namespace
}  // namespace bt::twin
