// Residual metrics on signals whose lines are known by construction (docs/update.md §1).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "common/error.h"
#include "update/effects.h"
#include "update/residual.h"

namespace bt::update {
namespace {

constexpr double kFs = 12000.0;
constexpr double kPi = std::numbers::pi;

// An amplitude-modulated 3 kHz carrier (squared envelope (1 + m·cos 2π f_m t)², i.e. an SES
// line of amplitude 2m at f_m), a shaft line at f_r and white noise.
std::vector<double> Synthetic(double f_mod, double f_shaft, double seconds, unsigned seed,
                              double gain = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  const std::size_t n = static_cast<std::size_t>(seconds * kFs);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = i / kFs;
    x[i] = gain * ((1 + 0.5 * std::cos(2 * kPi * f_mod * t)) * std::cos(2 * kPi * 3000 * t) +
                   0.2 * std::cos(2 * kPi * f_shaft * t) + noise(rng));
  }
  return x;
}

SignatureContext Context(double f_fault, double f_shaft) {
  SignatureContext c;
  c.shaft_speed_hz = f_shaft;
  c.family = Family::kBpfo;
  c.fault_fundamental_hz = f_fault;
  c.sideband_spacing_hz = f_shaft;
  c.band_low_hz = 2000;
  c.band_high_hz = 4000;
  c.line_candidates_hz = MakeLineCandidates(kFs, c, SignatureOptions{});
  return c;
}

// The sub-bin line estimates recover the constructed frequencies and the SES amplitude 2m.
TEST(SignatureTest, RecoversConstructedLines) {
  const SignatureOptions o;
  const Signature s =
      ComputeSignature(Synthetic(107.3, 29.93, 2.0, 1), kFs, Context(107.3, 29.93), o);
  ASSERT_FALSE(s.fault.empty());
  EXPECT_TRUE(s.fault[0].detected);
  EXPECT_NEAR(s.fault[0].frequency_hz, 107.3, 0.02);
  EXPECT_NEAR(s.fault[0].amplitude, 1.0, 0.1);  // 2·m with m = 0.5.
  ASSERT_FALSE(s.shaft.empty());
  EXPECT_TRUE(s.shaft[0].detected);
  EXPECT_NEAR(s.shaft[0].frequency_hz, 29.93, 0.02);
  EXPECT_NEAR(s.shaft[0].amplitude, 0.2, 0.02);
  EXPECT_FALSE(s.shaft[1].detected);  // No 2× line was put in.
}

// 60 Hz sits 0.14 Hz from 2×29.93 Hz: it must not be a line-frequency candidate, 50 Hz must.
TEST(SignatureTest, LineCandidatesAvoidShaftOrders) {
  const SignatureContext c = Context(107.3, 29.93);
  auto has = [&](double f) {
    for (double v : c.line_candidates_hz)
      if (std::abs(v - f) < 1e-9) return true;
    return false;
  };
  EXPECT_TRUE(has(50));
  EXPECT_TRUE(has(100));
  EXPECT_FALSE(has(60));
  EXPECT_FALSE(has(120));
}

// A signature against itself leaves every term zero.
TEST(ResidualTest, SelfResidualIsZero) {
  const Signature s =
      ComputeSignature(Synthetic(107.3, 29.93, 1.0, 2), kFs, Context(107.3, 29.93), {});
  const Residual r = ComputeResidual(s, s, ResidualOptions{});
  ASSERT_GT(r.terms.size(), 10u);
  EXPECT_EQ(r.rss(), 0.0);
  EXPECT_EQ(r.fault_frequency_error_pct, 0.0);
}

// Scale-free: the same signal at 10× the gain gives the same combined residual against a third
// signal (only the RMS error, reported apart, changes).
TEST(ResidualTest, CombinedResidualIsScaleFree) {
  const Signature m =
      ComputeSignature(Synthetic(107.3, 29.93, 1.0, 3), kFs, Context(107.3, 29.93), {});
  const Signature t1 =
      ComputeSignature(Synthetic(108.0, 29.93, 1.0, 4), kFs, Context(108.0, 29.93), {});
  const Signature t10 =
      ComputeSignature(Synthetic(108.0, 29.93, 1.0, 4, 10.0), kFs, Context(108.0, 29.93), {});
  const ResidualOptions o;
  const Residual r1 = ComputeResidual(m, t1, o), r10 = ComputeResidual(m, t10, o);
  EXPECT_NEAR(r1.combined(), r10.combined(), 1e-9);
  // rms_t10 = 10·rms_t1, so the signed RMS error follows from r1's.
  EXPECT_NEAR(r10.rms_error_pct, 100 * (10 * (1 + r1.rms_error_pct / 100) - 1), 1e-6);
}

// The headline: a twin line 0.3% above the measured one reads 0.3% (sub-bin, 1 s records).
TEST(ResidualTest, FaultFrequencyErrorIsRelativeSubBin) {
  const double f = 107.3, ft = f * 1.003;
  const Signature m = ComputeSignature(Synthetic(f, 29.93, 1.0, 5), kFs, Context(f, 29.93), {});
  const Signature t = ComputeSignature(Synthetic(ft, 29.93, 1.0, 6), kFs, Context(ft, 29.93), {});
  const Residual r = ComputeResidual(m, t, ResidualOptions{});
  EXPECT_NEAR(r.fault_frequency_error_pct, 0.3, 0.02);
  EXPECT_NEAR(r.twin_fault_hz, ft, 0.02);
}

TEST(OptionsTest, DefaultsAreValidAndBadValuesNamed) {
  EXPECT_NO_THROW(SignatureOptions{}.Validate());
  EXPECT_NO_THROW(ResidualOptions{}.Validate());
  SignatureOptions s;
  s.num_fault_harmonics = 0;
  try {
    s.Validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("SignatureOptions::num_fault_harmonics = 0"),
              std::string::npos);
  }
  ResidualOptions r;
  r.frequency_scale = -1;
  EXPECT_THROW(r.Validate(), ConfigError);
}

// Every effect's spec, apply and null value agree: applying the null values changes nothing.
TEST(EffectsTest, NullValuesLeaveTheTwinUnchanged) {
  twin::TwinParameters p = twin::DefaultTwinParameters("6205");
  p.effects.unbalance_kg_m = 1e-4;
  for (EffectKind k : AllEffects()) {
    const EffectSpec spec = GetEffectSpec(k, kFs);
    const std::vector<double> v = CurrentValues(k, p);
    ASSERT_EQ(v.size(), spec.params.size()) << EffectName(k);
    twin::TwinParameters q = p;
    ApplyEffect(k, v, &q);
    EXPECT_EQ(q.operating.shaft_speed_hz, p.operating.shaft_speed_hz) << EffectName(k);
    EXPECT_EQ(q.effects.unbalance_kg_m, p.effects.unbalance_kg_m) << EffectName(k);
    EXPECT_EQ(q.structure.resonator_frequency_hz, p.structure.resonator_frequency_hz);
    EXPECT_EQ(ParseEffect(EffectName(k)), k);
  }
  EXPECT_THROW(ParseEffect("gremlins"), ConfigError);
}

// The contact-angle estimate inverts BPFO = n(1 − d cos φ/D)/2 exactly.
TEST(EffectsTest, ContactAngleEstimateInvertsTheKinematics) {
  twin::TwinParameters p = twin::DefaultTwinParameters("6205");
  const double phi = 0.15;
  const auto& g = p.geometry;
  const double fr = p.operating.shaft_speed_hz;
  const double bpfo =
      g.num_balls * 0.5 * (1 - g.ball_diameter_m * std::cos(phi) / g.pitch_diameter_m) * fr;
  Signature m;
  m.fs_hz = kFs;
  m.context.family = Family::kBpfo;
  Line l;
  l.detected = true;
  l.frequency_hz = bpfo;
  m.fault = {l};
  const std::vector<double> v = InitialEstimate(EffectKind::kContactAngle, m, m, p);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR(v[0], phi - g.contact_angle_rad, 1e-9);
}

}  // namespace
}  // namespace bt::update
