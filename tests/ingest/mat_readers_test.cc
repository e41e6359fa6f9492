// CWRU and Paderborn readers on .mat files written here with matio, in the documented layouts.
#include <cmath>

#include "ingest/fixtures.h"
#include "ingest/mat_fixtures.h"
#include "ingest/read_recording.h"

namespace bt::ingest {
namespace {

using testing::Samples;
using testing::TempDir;

// A record named after its file reads back exactly, with the catalog's rate, fault and bearing.
TEST(CwruReader, ReadsOwnVariablesAndCatalogFacts) {
  TempDir dir;
  const auto de = Samples(1000, 1), fe = Samples(1000, 2), ba = Samples(1000, 3);
  {
    auto mat = testing::CreateMat(dir / "105.mat");
    testing::WriteColumn(mat.get(), "X105_DE_time", de);
    testing::WriteColumn(mat.get(), "X105_FE_time", fe);
    testing::WriteColumn(mat.get(), "X105_BA_time", ba);
    testing::WriteColumn(mat.get(), "X105RPM", {1797});
  }
  const Recording r = ReadRecording(dir / "105.mat", Format::kCwru);
  ASSERT_EQ(r.channels.size(), 3u);
  EXPECT_EQ(r.channels[0].name, "DE");
  EXPECT_EQ(r.channels[0].samples, de);
  EXPECT_EQ(r.channels[1].samples, fe);
  EXPECT_EQ(r.channels[2].samples, ba);
  EXPECT_DOUBLE_EQ(r.condition.shaft_speed_hz, 1797.0 / 60.0);
  EXPECT_EQ(r.sample_rate_hz, 12000);  // 105 is in the 12 kHz drive-end set.
  EXPECT_EQ(r.fault, FaultType::kInnerRace);
  EXPECT_EQ(r.bearing.id, "6205");
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(GuessFormat(dir / "105.mat"), Format::kCwru);
  ReadOptions only_fe;
  only_fe.channel = "FE";
  const Recording f = ReadRecording(dir / "105.mat", Format::kCwru, only_fe);
  ASSERT_EQ(f.channels.size(), 1u);
  EXPECT_EQ(f.channels[0].samples, fe);
}

// Like 99.mat: other records' copies and a stray 'ans' are ignored; no RPM → nominal speed.
TEST(CwruReader, PrefersFileNumberAndFallsBackToNominalRpm) {
  TempDir dir;
  const auto own = Samples(500, 4), other = Samples(500, 5);
  {
    auto mat = testing::CreateMat(dir / "99.mat");
    testing::WriteColumn(mat.get(), "X098_DE_time", other);
    testing::WriteColumn(mat.get(), "X098_FE_time", other);
    testing::WriteColumn(mat.get(), "X099_DE_time", own);
    testing::WriteColumn(mat.get(), "X099_FE_time", own);
    testing::WriteColumn(mat.get(), "ans", {1.0});
  }
  const Recording r = ReadRecording(dir / "99.mat", Format::kCwru);
  ASSERT_EQ(r.channels.size(), 2u);
  EXPECT_EQ(r.channels[0].samples, own);
  EXPECT_DOUBLE_EQ(r.condition.shaft_speed_hz, 1750.0 / 60.0);  // 2 hp nominal.
  EXPECT_EQ(r.sample_rate_hz, 48000);                           // Normal baselines are 48 kHz.
  EXPECT_EQ(r.fault, FaultType::kNone);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("X099RPM"), std::string::npos);
}

// Like 174.mat: the only variable set is named after another number → used, with a warning.
TEST(CwruReader, FallsBackToSingleConsistentSet) {
  TempDir dir;
  const auto de = Samples(300, 6);
  {
    auto mat = testing::CreateMat(dir / "174.mat");
    testing::WriteColumn(mat.get(), "X173_DE_time", de);
    testing::WriteColumn(mat.get(), "X173_FE_time", de);
    testing::WriteColumn(mat.get(), "X173RPM", {1796});
  }
  const Recording r = ReadRecording(dir / "174.mat", Format::kCwru);
  EXPECT_EQ(r.channels[0].samples, de);
  EXPECT_EQ(r.sample_rate_hz, 48000);
  EXPECT_DOUBLE_EQ(r.condition.shaft_speed_hz, 1796.0 / 60.0);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("X173"), std::string::npos);
}

// Records outside the catalog take their rate from "12k"/"48k" in the name, or from options.
TEST(CwruReader, RateFromNameOrOptions) {
  TempDir dir;
  for (const char* name : {"48k_Drive_End_X_0_900.mat", "900.mat"}) {
    auto mat = testing::CreateMat(dir / name);
    testing::WriteColumn(mat.get(), "X900_DE_time", Samples(10, 7));
  }
  EXPECT_EQ(ReadRecording(dir / "48k_Drive_End_X_0_900.mat", Format::kCwru).sample_rate_hz, 48000);
  testing::ExpectDataError([&] { ReadRecording(dir / "900.mat", Format::kCwru); },
                           {"900.mat", "sample_rate_hz"});
  ReadOptions o;
  o.sample_rate_hz = 24000;
  EXPECT_EQ(ReadRecording(dir / "900.mat", Format::kCwru, o).sample_rate_hz, 24000);
}

// Paderborn: channels matched by Name, units from the file, mean speed and force as condition,
// bearing and fault from the code (KA01: MTK-made, outer ring).
TEST(PaderbornReader, ReadsStructLayout) {
  TempDir dir;
  const auto file = dir / "KA01/N15_M07_F10_KA01_1.mat";
  const auto channels = testing::PaderbornChannels(1600);
  testing::WritePaderborn(file, channels);
  const Recording r = ReadRecording(file, Format::kPaderborn);
  ASSERT_EQ(r.channels.size(), 3u);
  EXPECT_EQ(r.channels[0].name, "vibration_1");
  EXPECT_EQ(r.channels[0].samples, channels[6].data);
  EXPECT_EQ(r.channels[0].unit, "m/s^2");
  EXPECT_EQ(r.channels[1].name, "phase_current_1");
  EXPECT_EQ(r.channels[1].samples, channels[1].data);
  EXPECT_EQ(r.channels[2].samples, channels[2].data);
  EXPECT_EQ(r.channels[2].unit, "A");
  EXPECT_EQ(r.sample_rate_hz, 64000);
  EXPECT_DOUBLE_EQ(r.condition.shaft_speed_hz, 1497.0 / 60.0);
  EXPECT_DOUBLE_EQ(r.condition.radial_load_n, 1000.0);
  EXPECT_EQ(r.bearing.id, "6203-mtk");
  EXPECT_DOUBLE_EQ(r.bearing.pitch_diameter_m, 29.05e-3);
  EXPECT_EQ(r.fault, FaultType::kOuterRace);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(GuessFormat(file), Format::kPaderborn);
}

// 64 kHz channels of slightly different length are cut to the common part, with a warning.
TEST(PaderbornReader, CutsChannelsToCommonLength) {
  TempDir dir;
  const auto file = dir / "N09_M07_F10_KI21_3.mat";
  auto channels = testing::PaderbornChannels(800);
  channels[6].data.push_back(9.0);  // vibration_1 one sample longer.
  testing::WritePaderborn(file, channels);
  const Recording r = ReadRecording(file, Format::kPaderborn);
  EXPECT_EQ(r.num_samples(), 800u);
  for (const auto& c : r.channels) EXPECT_EQ(c.samples.size(), 800u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.bearing.id, "6203");  // KI21 is FAG-made: 28.55 mm pitch.
  EXPECT_EQ(r.fault, FaultType::kInnerRace);
}

}  // namespace
}  // namespace bt::ingest
