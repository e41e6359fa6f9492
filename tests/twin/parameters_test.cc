// TwinParameters: defaults, Validate() rejections, strict JSON round trip; determinism.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "twin/simulate.h"
#include "twin/twin_parameters_json.h"

namespace bt::twin {
namespace {

using nlohmann::json;

TEST(TwinParameters, DefaultsValidForEveryCatalogBearing) {
  for (const char* id : {"6205", "6203", "uer204"}) {
    EXPECT_NO_THROW(DefaultTwinParameters(id).Validate()) << id;
  }
  EXPECT_THROW(DefaultTwinParameters("6206"), ConfigError);
  // The default resonator reproduces Ruan et al.'s K_r and R_r ([Ruan2021], [RuanBenchCode]).
  const auto s = DefaultTwinParameters("6205").structure;
  EXPECT_NEAR(s.resonator_stiffness_n_per_m(), 8.8826e9, 1e5);
  EXPECT_NEAR(s.resonator_damping_n_s_per_m(), 9424.8, 0.1);
}

void ExpectRejected(const TwinParameters& p, const std::string& text) {
  try {
    p.Validate();
    FAIL() << "expected ConfigError containing " << text;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(TwinParameters, ValidateNamesFieldValueAndRule) {
  const TwinParameters base = DefaultTwinParameters("6205");
  TwinParameters p = base;
  p.structure.shaft_mass_kg = -1;
  ExpectRejected(p, "StructureParameters::shaft_mass_kg = -1; must be");
  p = base;
  p.defect.ramp_fraction = 0.7;
  ExpectRejected(p, "DefectParameters::ramp_fraction = 0.7");
  p = base;
  p.defect.location = DefectLocation::kBall;
  p.defect.ball_index = 9;
  ExpectRejected(p, "ball_index = 9; must be < geometry.num_balls");
  p = base;
  p.operating.speed_profile = SpeedProfile::kTimeSeries;
  ExpectRejected(p, "speed_series_time_s.size()");
  p.operating.speed_series_time_s = {0, 1, 1};
  p.operating.speed_series_hz = {0, 10, 20};
  ExpectRejected(p, "strictly increasing");
  p = base;
  p.effects.slip_std_fraction = 0.5;
  ExpectRejected(p, "EffectParameters::slip_std_fraction = 0.5");
  p = base;
  p.contact.groove_conformity = 0.45;
  ExpectRejected(p, "ContactParameters::groove_conformity");
  p = base;
  p.sensor.max_omega_step = 3;
  ExpectRejected(p, "SensorParameters::max_omega_step");
  SimOptions o;
  o.fs_hz = 0;
  EXPECT_THROW(o.Validate(), ConfigError);
  o = {};
  o.duration_s = -1;
  EXPECT_THROW(Simulate(base, o), ConfigError);
}

TwinParameters NonDefault() {
  TwinParameters p = DefaultTwinParameters("6203");
  p.defect.location = DefectLocation::kInnerRace;
  p.defect.profile = DefectProfile::kRectangular;
  p.defect.width_m = 0.7e-3;
  p.operating.speed_profile = SpeedProfile::kTimeSeries;
  p.operating.speed_series_time_s = {0, 0.5, 2};
  p.operating.speed_series_hz = {0, 20, 25.1};
  p.effects.line_harmonic_amplitudes_g = {0.01, 0.002};
  p.effects.slip_std_fraction = 0.013;
  p.sensor.vertical_dof = SensorDof::kPedestalY;
  p.contact.radial_clearance_m = 1.0 / 3 * 1e-5;  // Not exactly representable in decimal.
  return p;
}

TEST(TwinParametersJson, RoundTripIsExact) {
  const TwinParameters p = NonDefault();
  const json j = p;
  const TwinParameters q = j.get<TwinParameters>();
  EXPECT_EQ(json(q), j);
  EXPECT_EQ(q.contact.radial_clearance_m, p.contact.radial_clearance_m);
  EXPECT_EQ(q.operating.speed_series_hz, p.operating.speed_series_hz);
  EXPECT_EQ(q.sensor.vertical_dof, SensorDof::kPedestalY);
  // Through text as well.
  const TwinParameters r = json::parse(j.dump()).get<TwinParameters>();
  EXPECT_EQ(json(r), j);
}

void ExpectJsonRejected(const json& j, const std::string& text) {
  try {
    (void)j.get<TwinParameters>();
    FAIL() << "expected ConfigError containing " << text;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(TwinParametersJson, IsStrict) {
  const json good = NonDefault();
  json j = good;
  j["defect"]["widht_m"] = 1e-3;
  ExpectJsonRejected(j, "unknown key $.defect.widht_m");
  j = good;
  j["noise"].erase("bandwidth_hz");
  ExpectJsonRejected(j, "missing key $.noise.bandwidth_hz");
  j = good;
  j["schema_version"] = 2;
  ExpectJsonRejected(j, "schema_version = 2");
  j = good;
  j["defect"]["location"] = "cage";
  ExpectJsonRejected(j, "$.defect.location = \"cage\"");
  j = good;
  j["structure"]["shaft_mass_kg"] = "heavy";
  ExpectJsonRejected(j, "TwinParameters JSON");
  j = good;
  j["structure"]["shaft_mass_kg"] = 0;  // Parses, then fails Validate().
  ExpectJsonRejected(j, "StructureParameters::shaft_mass_kg = 0");
}

// Same parameters and seed: bitwise identical output; another seed: different noise.
TEST(Simulate, DeterministicForASeed) {
  TwinParameters p = DefaultTwinParameters("6205");
  p.defect.location = DefectLocation::kOuterRace;
  p.effects.slip_std_fraction = 0.01;
  p.noise.bandlimited_psd_g2_per_hz = 1e-6;
  SimOptions o;
  o.duration_s = 0.2;
  o.seed = 42;
  const auto a = Simulate(p, o), b = Simulate(p, o);
  ASSERT_EQ(a.channels.size(), 2u);
  EXPECT_EQ(a.channels[0].samples, b.channels[0].samples);
  EXPECT_EQ(a.channels[1].samples, b.channels[1].samples);
  o.seed = 43;
  const auto c = Simulate(p, o);
  EXPECT_NE(a.channels[1].samples, c.channels[1].samples);
  EXPECT_EQ(a.channels[0].name, "horizontal");
  EXPECT_EQ(a.channels[1].name, "vertical");
  EXPECT_EQ(a.channels[1].unit, "g");
  EXPECT_EQ(a.num_samples(), 2400u);
  EXPECT_EQ(a.fault, ingest::FaultType::kOuterRace);
  EXPECT_EQ(a.bearing.id, "6205");
}

}  // namespace
}  // namespace bt::twin
