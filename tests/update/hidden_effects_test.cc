// Undeclared effects in twin data (docs/update.md §5.1): the "measured" signal is the twin with
// effects switched on that the update is not told about, simulated with another noise seed
// (101) than the update's own twin (7). The update must name the effect, estimate it, and cut
// the residual by at least half; with nothing hidden it must add nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "twin/simulate.h"
#include "update/halves.h"
#include "update/update.h"

namespace bt::update {
namespace {

constexpr std::uint64_t kMeasuredSeed = 101;
constexpr std::uint64_t kTwinSeed = 7;
constexpr double kMinResidualCut = 0.5;  // The brief: residual cut by at least 50%.

// The declared twin: a 6205 with an outer-race spall at 1797 rpm, its resonator at 3 kHz (in
// band at 12 kHz) and a small declared unbalance that makes the 1× line visible.
twin::TwinParameters Declared(bool fault = true, double unbalance = 2e-4) {
  twin::TwinParameters p = twin::DefaultTwinParameters("6205");
  p.defect.location = fault ? twin::DefectLocation::kOuterRace : twin::DefectLocation::kNone;
  p.operating.shaft_speed_hz = 1797.0 / 60.0;
  p.structure.resonator_frequency_hz = 3000.0;
  p.effects.unbalance_kg_m = unbalance;
  return p;
}

// 2 s of "measured" data; the first second is fitted, the second held out.
UpdateResult RunHidden(const twin::TwinParameters& declared,
                       const std::function<void(twin::TwinParameters*)>& hide) {
  twin::TwinParameters truth = declared;
  hide(&truth);
  twin::SimOptions so;
  so.duration_s = 2.0;
  so.fs_hz = 12000;
  so.seed = kMeasuredSeed;
  so.discard_s = 0.2;
  const ingest::Recording rec = twin::Simulate(truth, so);
  const std::vector<double>& x = rec.channels[rec.ChannelIndex("vertical")].samples;
  const Family family =
      declared.defect.location == twin::DefectLocation::kOuterRace ? Family::kBpfo : Family::kNone;
  const UpdateProblem problem = testing::FitFirstHalfHoldOutSecond(x, so.fs_hz, declared, family);
  UpdateOptions o;
  o.seed = kTwinSeed;
  return RunUpdate(problem, o, Progress(true));
}

const ParamEstimate& Param(const UpdateResult& r, EffectKind e, std::size_t i = 0) {
  for (const Step& s : r.steps) {
    if (s.effect == e && s.accepted) return s.params.at(i);
  }
  ADD_FAILURE() << "effect " << EffectName(e) << " not added; verdict " << r.verdict;
  static ParamEstimate none;
  return none;
}

bool Added(const UpdateResult& r, EffectKind e) {
  return std::find(r.added.begin(), r.added.end(), e) != r.added.end();
}

// The brief's rule: within 10% of the truth, or a 95% interval that holds it.
void ExpectEstimate(const ParamEstimate& p, double truth, double reference) {
  const bool close = std::abs(p.value - truth) <= 0.1 * std::abs(reference);
  const bool covered = p.lower95 <= truth && truth <= p.upper95;
  EXPECT_TRUE(close || covered) << p.name << " = " << p.value << " [" << p.lower95 << ", "
                                << p.upper95 << "], truth " << truth;
}

void ExpectResidualCut(const UpdateResult& r) {
  EXPECT_LE(r.final_fit.combined, kMinResidualCut * r.initial_fit.combined);
  EXPECT_LE(r.final_holdout.combined, kMinResidualCut * r.initial_holdout.combined);
}

// Nothing hidden: only the noise realisations differ, so no effect may be added.
TEST(HiddenEffectsTest, NothingHiddenAddsNothing) {
  const UpdateResult r = RunHidden(Declared(), [](twin::TwinParameters*) {});
  EXPECT_TRUE(r.added.empty()) << r.verdict;
  EXPECT_EQ(r.verdict.kind, VerdictKind::kNoImprovement) << r.verdict;
}

// Speed 0.5% above nominal: every shaft-locked line scales; the 1× line pins the ratio.
TEST(HiddenEffectsTest, SpeedHalfPercentAboveNominal) {
  const UpdateResult r =
      RunHidden(Declared(), [](twin::TwinParameters* p) { p->operating.shaft_speed_hz *= 1.005; });
  ASSERT_FALSE(r.added.empty()) << r.verdict;
  EXPECT_EQ(r.added.front(), EffectKind::kSpeedError);
  ExpectEstimate(Param(r, EffectKind::kSpeedError), 1.005, 0.005);
  ExpectResidualCut(r);
  // The headline metric: the 0.5% fault-line error is closed.
  EXPECT_NEAR(r.initial_fit.fault_frequency_error_pct, 0.5, 0.05);
  EXPECT_LT(r.final_fit.fault_frequency_error_pct, 0.05);
}

// 1.5% ball slip: the fault harmonics smear. Named, and the held-out residual halves.
TEST(HiddenEffectsTest, SlipIsNamed) {
  const UpdateResult r =
      RunHidden(Declared(), [](twin::TwinParameters* p) { p->effects.slip_std_fraction = 0.015; });
  ASSERT_FALSE(r.added.empty()) << r.verdict;
  EXPECT_EQ(r.added.front(), EffectKind::kSlip);
  EXPECT_LE(r.final_holdout.combined, kMinResidualCut * r.initial_holdout.combined);
}

// The brief's criteria for slip: estimate within 10% or a 95% interval holding the truth, and
// the fit residual halved. A single-seed twin missed both (0.0119 [0.0072, 0.0141], cut 43%);
// the twin replicates and the bootstrap interval are what make them hold (docs/update.md §5.1).
TEST(HiddenEffectsTest, SlipEstimateWithinTenPercentAndFitResidualHalves) {
  const UpdateResult r =
      RunHidden(Declared(), [](twin::TwinParameters* p) { p->effects.slip_std_fraction = 0.015; });
  ExpectEstimate(Param(r, EffectKind::kSlip), 0.015, 0.015);
  ExpectResidualCut(r);
}

// Unbalance on a healthy bearing (with an outer-race spall, a 1× vertical force is also what
// load-zone modulation adds, and one vertical channel cannot tell them apart).
TEST(HiddenEffectsTest, UnbalanceIsNamedOnAHealthyBearing) {
  const UpdateResult r = RunHidden(
      Declared(false, 0.0), [](twin::TwinParameters* p) { p->effects.unbalance_kg_m = 1e-3; });
  ASSERT_FALSE(r.added.empty()) << r.verdict;
  EXPECT_EQ(r.added.front(), EffectKind::kUnbalance);
  EXPECT_LE(r.final_fit.combined, kMinResidualCut * r.initial_fit.combined);
}

// At this level the 1× line is only 2–12 times its noise floor, so the measured record's own
// noise moves the estimate (0.0018 here); the bootstrap interval must hold the truth.
TEST(HiddenEffectsTest, UnbalanceEstimateWithinTenPercent) {
  const UpdateResult r = RunHidden(
      Declared(false, 0.0), [](twin::TwinParameters* p) { p->effects.unbalance_kg_m = 1e-3; });
  ExpectEstimate(Param(r, EffectKind::kUnbalance), 1e-3, 1e-3);
}

// Load-zone modulation m = 0.3: ±f_r sidebands around the BPFO harmonics.
TEST(HiddenEffectsTest, LoadZoneSidebands) {
  const UpdateResult r = RunHidden(
      Declared(), [](twin::TwinParameters* p) { p->effects.load_modulation_index = 0.3; });
  ASSERT_FALSE(r.added.empty()) << r.verdict;
  EXPECT_EQ(r.added.front(), EffectKind::kLoadModulation);
  ExpectEstimate(Param(r, EffectKind::kLoadModulation), 0.3, 0.3);
  ExpectResidualCut(r);
}

// The structural resonance at 4 kHz instead of the declared 3 kHz.
TEST(HiddenEffectsTest, ShiftedResonance) {
  const UpdateResult r = RunHidden(
      Declared(), [](twin::TwinParameters* p) { p->structure.resonator_frequency_hz = 4000; });
  ASSERT_FALSE(r.added.empty()) << r.verdict;
  EXPECT_EQ(r.added.front(), EffectKind::kResonance);
  ExpectEstimate(Param(r, EffectKind::kResonance), 4000, 4000);
  ExpectResidualCut(r);
}

// 50 Hz interference, 0.05 g at 50 Hz and 0.02 g at 100 Hz.
TEST(HiddenEffectsTest, FiftyHertzInterference) {
  const UpdateResult r = RunHidden(Declared(), [](twin::TwinParameters* p) {
    p->effects.line_frequency_hz = 50;
    p->effects.line_harmonic_amplitudes_g = {0.05, 0.02};
  });
  ASSERT_FALSE(r.added.empty()) << r.verdict;
  EXPECT_EQ(r.added.front(), EffectKind::kLineFrequency);
  ExpectEstimate(Param(r, EffectKind::kLineFrequency, 0), 50, 50);
  ExpectEstimate(Param(r, EffectKind::kLineFrequency, 1), 0.05, 0.05);
  ExpectEstimate(Param(r, EffectKind::kLineFrequency, 2), 0.02, 0.02);
  ExpectResidualCut(r);
}

// Two together: the resonance shift and 50 Hz interference are both named and estimated.
TEST(HiddenEffectsTest, ResonanceAndLineTogether) {
  const UpdateResult r = RunHidden(Declared(), [](twin::TwinParameters* p) {
    p->structure.resonator_frequency_hz = 4000;
    p->effects.line_harmonic_amplitudes_g = {0.05};
  });
  EXPECT_TRUE(Added(r, EffectKind::kResonance)) << r.verdict;
  EXPECT_TRUE(Added(r, EffectKind::kLineFrequency)) << r.verdict;
  ExpectEstimate(Param(r, EffectKind::kResonance), 4000, 4000);
  ExpectEstimate(Param(r, EffectKind::kLineFrequency, 1), 0.05, 0.05);
  ExpectResidualCut(r);
}

}  // namespace
}  // namespace bt::update
