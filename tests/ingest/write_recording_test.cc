// Round trips: WriteRecording then the reader gives back the same samples and metadata.
#include <fstream>

#include "ingest/fixtures.h"
#include "ingest/read_recording.h"
#include "ingest/write_recording.h"

namespace bt::ingest {
namespace {

using testing::Samples;
using testing::TempDir;

Recording TwoChannels(const std::string& a, const std::string& b, std::size_t n) {
  Recording r;
  r.sample_rate_hz = 25600;
  r.channels = {{a, "g", Samples(n, 11, 3.0)}, {b, "g", Samples(n, 12, 3.0)}};
  // Values that stress the shortest-round-trip text: tiny, huge, negative zero, subnormal.
  r.channels[0].samples[0] = 1e-300;
  r.channels[0].samples[1] = -0.0;
  r.channels[1].samples[0] = 4.9406564584124654e-324;
  r.channels[1].samples[1] = 0.1 + 0.2;
  return r;
}

TEST(WriteRecording, XjtuRoundTripIsExact) {
  TempDir dir;
  const Recording r = TwoChannels("horizontal", "vertical", 2000);
  WriteRecording(dir / "12.csv", r, Format::kXjtu);
  const Recording back = ReadRecording(dir / "12.csv", Format::kXjtu);
  EXPECT_EQ(back.channels[0].samples, r.channels[0].samples);
  EXPECT_EQ(back.channels[1].samples, r.channels[1].samples);
  EXPECT_TRUE(std::signbit(back.channels[0].samples[1]));
  EXPECT_EQ(GuessFormat(dir / "12.csv"), Format::kXjtu);
}

TEST(WriteRecording, FemtoRoundTripKeepsSamplesAndClock) {
  TempDir dir;
  Recording r = TwoChannels("horizontal", "vertical", 2560);
  r.time_s = 8 * 3600 + 47 * 60 + 5 + 0.19691;  // 08:47:05.19691, as acc_00001 of Bearing1_2.
  WriteRecording(dir / "acc_00001.csv", r, Format::kFemto);
  const Recording back = ReadRecording(dir / "acc_00001.csv", Format::kFemto);
  EXPECT_EQ(back.channels[0].samples, r.channels[0].samples);
  EXPECT_EQ(back.channels[1].samples, r.channels[1].samples);
  EXPECT_NEAR(back.time_s, r.time_s, 1e-6);
  // The clock of the last row is time_s + 2559 / 25600 s.
  std::ifstream in(dir / "acc_00001.csv");
  std::string line, last;
  while (std::getline(in, line)) last = line;
  EXPECT_EQ(last.substr(0, 8), "8,47,5,2");  // 0.19691 + 0.09996 s = 0.29687 s → µs 296871.
}

TEST(WriteRecording, ImsRoundTripIsExact) {
  TempDir dir;
  Recording r;
  r.sample_rate_hz = 20000;
  for (int c = 0; c < 4; ++c)
    r.channels.push_back({"ch" + std::to_string(c + 1), "g", Samples(300, 20 + c)});
  WriteRecording(dir / "2004.02.12.10.32.39", r, Format::kIms);
  const Recording back = ReadRecording(dir / "2004.02.12.10.32.39", Format::kIms);
  ASSERT_EQ(back.channels.size(), 4u);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(back.channels[c].samples, r.channels[c].samples);
}

TEST(WriteRecording, CwruRoundTripIsExact) {
  TempDir dir;
  Recording r = TwoChannels("DE", "FE", 5000);
  r.sample_rate_hz = 12000;
  r.condition.shaft_speed_hz = 1772.0 / 60.0;
  WriteRecording(dir / "106.mat", r, Format::kCwru);
  const Recording back = ReadRecording(dir / "106.mat", Format::kCwru);
  EXPECT_EQ(back.channels[0].samples, r.channels[0].samples);
  EXPECT_EQ(back.channels[1].samples, r.channels[1].samples);
  EXPECT_DOUBLE_EQ(back.condition.shaft_speed_hz, r.condition.shaft_speed_hz);
  EXPECT_EQ(back.sample_rate_hz, 12000);
  EXPECT_EQ(GuessFormat(dir / "106.mat"), Format::kCwru);
  // A stem without a number gives X000 variables; the reader finds the single set.
  WriteRecording(dir / "twin.mat", r, Format::kCwru);
  ReadOptions o;
  o.sample_rate_hz = 12000;
  EXPECT_EQ(ReadRecording(dir / "twin.mat", Format::kCwru, o).channels[1].samples,
            r.channels[1].samples);
}

TEST(WriteRecording, RejectsRecordingsThatDoNotFit) {
  TempDir dir;
  const Recording r = TwoChannels("x", "y", 10);
  testing::ExpectDataError([&] { WriteRecording(dir / "1.csv", r, Format::kXjtu); },
                           {"horizontal"});
  testing::ExpectDataError([&] { WriteRecording(dir / "1.mat", r, Format::kCwru); },
                           {"'x'", "DE, FE, BA"});
  testing::ExpectDataError([&] { WriteRecording(dir / "f", r, Format::kIms); }, {"4 or 8"});
  Recording ragged = TwoChannels("horizontal", "vertical", 10);
  ragged.channels[1].samples.pop_back();
  testing::ExpectDataError([&] { WriteRecording(dir / "2.csv", ragged, Format::kXjtu); },
                           {"vertical"});
  EXPECT_THROW(WriteRecording(dir / "p.mat", r, Format::kPaderborn), ConfigError);
  EXPECT_FALSE(std::filesystem::exists(dir / "1.csv"));  // Nothing half-written.
  EXPECT_FALSE(std::filesystem::exists(dir / "1.mat"));
}

}  // namespace
}  // namespace bt::ingest
