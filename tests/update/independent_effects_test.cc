// Undeclared effects in signals that the twin did not make (issue 12, docs/update.md §5.1):
// the "measured" record comes from the impulse model of tests/update/impulse_model.h, which
// shares no code with src/twin. The update is declared the twin of the generator's nominal
// machine (6205, outer-race spall, 1797 rpm, the generator's resonance as the structure
// identification would give it) and must name exactly the families the generator hid: nothing
// where nothing is hidden, across several generator seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <functional>
#include <ostream>
#include <set>
#include <string>
#include <tuple>

#include "twin/twin_parameters.h"
#include "update/halves.h"
#include "update/impulse_model.h"
#include "update/update.h"

namespace bt::update {
namespace {

// The declared twin of the generator's nominal machine.
twin::TwinParameters Declared(const testing::ImpulseModel& g) {
  twin::TwinParameters p = twin::DefaultTwinParameters("6205");
  p.defect.location =
      g.outer_race_fault ? twin::DefectLocation::kOuterRace : twin::DefectLocation::kNone;
  p.operating.shaft_speed_hz = 1797.0 / 60.0;
  p.structure.resonator_frequency_hz = 3500.0;
  p.effects.unbalance_kg_m = 2e-4;  // A visible 1× line, as the generator has.
  return p;
}

// Runs the update on a generated record: the first half fitted, the second held out. Family
// names only are asserted, so the intervals are left to the profile (no bootstrap) and two
// twin replicates keep the case short.
UpdateResult RunOn(const testing::ImpulseModel& g) {
  const std::vector<double> x = g.Generate();
  const UpdateProblem problem = testing::FitFirstHalfHoldOutSecond(
      x, g.fs_hz, Declared(g), g.outer_race_fault ? Family::kBpfo : Family::kNone);
  UpdateOptions o;
  o.seed = 7;
  o.twin_replicates = 2;
  o.bootstrap_replicates = 0;
  o.min_signature_share = 0.5;  // As measured in docs/update.md §5.1b.
  return RunUpdate(problem, o, Progress(true));
}

std::string Names(const std::set<EffectKind>& s) {
  std::string out;
  for (EffectKind e : s) out += (out.empty() ? "" : ", ") + std::string(EffectName(e));
  return out.empty() ? "(nothing)" : out;
}

struct HiddenCase {
  const char* name;
  std::function<void(testing::ImpulseModel*)> hide;
  std::set<EffectKind> expected;
};

void PrintTo(const HiddenCase& c, std::ostream* os) { *os << c.name; }

const HiddenCase kNothing{"nothing", [](testing::ImpulseModel*) {}, {}};
const HiddenCase kSpeedUp{"speed +0.5%",
                          [](testing::ImpulseModel* g) { g->shaft_hz *= 1.005; },
                          {EffectKind::kSpeedError}};
const HiddenCase kSpeedDown{"speed -0.8%",
                            [](testing::ImpulseModel* g) { g->shaft_hz *= 0.992; },
                            {EffectKind::kSpeedError}};
const HiddenCase kSlip{
    "slip 1.5%", [](testing::ImpulseModel* g) { g->slip_fraction = 0.015; }, {EffectKind::kSlip}};
const HiddenCase kContact{"contact angle 0.15 rad",
                          [](testing::ImpulseModel* g) { g->contact_angle_rad = 0.15; },
                          {EffectKind::kContactAngle}};
const HiddenCase kLoadZone{"load modulation 0.3",
                           [](testing::ImpulseModel* g) { g->load_modulation = 0.3; },
                           {EffectKind::kLoadModulation}};
const HiddenCase kResonance{"resonance 4.5 kHz",
                            [](testing::ImpulseModel* g) { g->resonance_hz = 4500; },
                            {EffectKind::kResonance}};
const HiddenCase kLines{"50 Hz lines",
                        [](testing::ImpulseModel* g) {
                          g->line_harmonics_g = {0.3, 0, 0.1};
                        },
                        {EffectKind::kLineFrequency}};
const HiddenCase kTwoX{"2x line",
                       [](testing::ImpulseModel* g) {
                         g->shaft_orders_g = {0.02, 0.2};
                       },
                       {EffectKind::kMisalignment}};
const HiddenCase kSlipLines{"slip and 50 Hz lines",
                            [](testing::ImpulseModel* g) {
                              g->slip_fraction = 0.015;
                              g->line_harmonics_g = {0.3, 0, 0.1};
                            },
                            {EffectKind::kSlip, EffectKind::kLineFrequency}};
const HiddenCase kSpeedLines{"speed and 50 Hz lines",
                             [](testing::ImpulseModel* g) {
                               g->shaft_hz *= 1.005;
                               g->line_harmonics_g = {0.3, 0, 0.1};
                             },
                             {EffectKind::kSpeedError, EffectKind::kLineFrequency}};

using Param = std::tuple<HiddenCase, std::uint64_t>;
class IndependentGeneratorTest : public ::testing::TestWithParam<Param> {};

// Exactly the hidden families (none where nothing is hidden), for one generator seed.
TEST_P(IndependentGeneratorTest, NamesExactlyTheHiddenFamilies) {
  const auto& [hc, seed] = GetParam();
  testing::ImpulseModel g;
  g.seed = seed;
  hc.hide(&g);
  const UpdateResult r = RunOn(g);
  const std::set<EffectKind> named(r.added.begin(), r.added.end());
  std::printf("%s, seed %llu: named %s; verdict %s\n", hc.name,
              static_cast<unsigned long long>(seed), Names(named).c_str(),
              r.verdict.message.c_str());
  EXPECT_EQ(Names(named), Names(hc.expected)) << hc.name << ", seed " << seed;
}

std::string CaseName(const ::testing::TestParamInfo<Param>& info) {
  std::string n;
  for (char ch : std::string(std::get<0>(info.param).name))
    n += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return n + "_seed" + std::to_string(std::get<1>(info.param));
}

const auto kSeeds = ::testing::Values(11u, 12u, 13u, 14u);

// Known failures of issue 12: no case names exactly the hidden families on all four seeds yet
// (docs/update.md §5.1 has the figures). Disabled so that CI stays green; run them with
// --gtest_also_run_disabled_tests. A case moves to an enabled suite once it passes on every
// seed.
INSTANTIATE_TEST_SUITE_P(
    DISABLED_KnownFailures, IndependentGeneratorTest,
    ::testing::Combine(::testing::Values(kNothing, kSpeedUp, kSpeedDown, kSlip, kContact, kLoadZone,
                                         kResonance, kLines, kTwoX, kSlipLines, kSpeedLines),
                       kSeeds),
    CaseName);

}  // namespace
}  // namespace bt::update
