// XJTU-SY, FEMTO and IMS readers on files written here in the documented layouts.
#include <cstdio>

#include "ingest/fixtures.h"
#include "ingest/read_recording.h"

namespace bt::ingest {
namespace {

using testing::Samples;
using testing::TempDir;
using testing::WriteText;

// %.17g text, parsed by from_chars, must give back the identical double.
std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string XjtuText(const std::vector<double>& h, const std::vector<double>& v, const char* eol) {
  std::string s = std::string("Horizontal_vibration_signals,Vertical_vibration_signals") + eol;
  for (std::size_t i = 0; i < h.size(); ++i) s += Num(h[i]) + "," + Num(v[i]) + eol;
  return s;
}

// A short CRLF snapshot reads back exactly, warns that it is short, and takes the condition
// from its folder name.
TEST(XjtuReader, ReadsShortCrlfSnapshotExactly) {
  TempDir dir;
  const auto h = Samples(400, 1), v = Samples(400, 2);
  const auto file = dir / "35Hz12kN/Bearing1_1/7.csv";
  WriteText(file, XjtuText(h, v, "\r\n"));
  const Recording r = ReadRecording(file, Format::kXjtu);
  ASSERT_EQ(r.channels.size(), 2u);
  EXPECT_EQ(r.channels[0].name, "horizontal");
  EXPECT_EQ(r.channels[1].name, "vertical");
  EXPECT_EQ(r.channels[0].samples, h);
  EXPECT_EQ(r.channels[1].samples, v);
  EXPECT_EQ(r.channels[0].unit, "g");
  EXPECT_EQ(r.sample_rate_hz, 25600);
  EXPECT_EQ(r.time_s, 6 * 60.0);  // Snapshot 7 starts 6 minutes after snapshot 1.
  EXPECT_EQ(r.condition.shaft_speed_hz, 35.0);
  EXPECT_EQ(r.condition.radial_load_n, 12000.0);
  EXPECT_EQ(r.bearing.id, "uer204");
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("short snapshot"), std::string::npos);
}

// A full 32768-row snapshot gives no warning.
TEST(XjtuReader, FullSnapshotHasNoWarning) {
  TempDir dir;
  const auto h = Samples(32768, 3), v = Samples(32768, 4);
  WriteText(dir / "1.csv", XjtuText(h, v, "\n"));
  const Recording r = ReadRecording(dir / "1.csv", Format::kXjtu);
  EXPECT_EQ(r.num_samples(), 32768u);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_DOUBLE_EQ(r.duration_s(), 1.28);
}

// ReadOptions select one channel and override the rate.
TEST(XjtuReader, OptionsSelectChannelAndRate) {
  TempDir dir;
  const auto h = Samples(50, 5), v = Samples(50, 6);
  WriteText(dir / "3.csv", XjtuText(h, v, "\n"));
  ReadOptions o;
  o.channel = "vertical";
  o.sample_rate_hz = 1000;
  const Recording r = ReadRecording(dir / "3.csv", Format::kXjtu, o);
  ASSERT_EQ(r.channels.size(), 1u);
  EXPECT_EQ(r.channels[0].samples, v);
  EXPECT_EQ(r.sample_rate_hz, 1000);
  o.channel = "axial";
  testing::ExpectDataError([&] { ReadRecording(dir / "3.csv", Format::kXjtu, o); },
                           {"3.csv", "axial"});
}

// Snapshots are ordered numerically (2 before 10), gaps stay gaps, other files are ignored.
TEST(XjtuReader, ListRunOrdersNumerically) {
  TempDir dir;
  for (int n : {10, 2, 1})
    WriteText(dir / (std::to_string(n) + ".csv"), XjtuText({1.0}, {2.0}, "\n"));
  WriteText(dir / "notes.txt", "x");
  const auto refs = MakeReader(Format::kXjtu)->ListRun(dir.path());
  ASSERT_EQ(refs.size(), 3u);
  EXPECT_EQ(refs[0].index, 1);
  EXPECT_EQ(refs[1].index, 2);
  EXPECT_EQ(refs[2].index, 10);
  EXPECT_EQ(refs[2].time_s, 9 * 60.0);
  EXPECT_EQ(refs[2].path.filename(), "10.csv");
}

// ForEachSnapshot visits every snapshot once, in order, with run-relative time.
TEST(ForEachSnapshot, VisitsInOrderWithRunTime) {
  TempDir dir;
  for (int n : {4, 1, 2})
    WriteText(dir / (std::to_string(n) + ".csv"), XjtuText({double(n)}, {-double(n)}, "\n"));
  std::vector<long> seen;
  ForEachSnapshot(dir.path(), Format::kXjtu, {}, [&](const SnapshotRef& ref, Recording&& r) {
    seen.push_back(ref.index);
    EXPECT_EQ(r.channels[0].samples.front(), double(ref.index));
    EXPECT_EQ(r.time_s, 60.0 * (ref.index - 1));
  });
  EXPECT_EQ(seen, (std::vector<long>{1, 2, 4}));
}

std::string FemtoRow(int h, int m, int s, const char* us, double a, double b, char sep) {
  return std::to_string(h) + sep + std::to_string(m) + sep + std::to_string(s) + sep + us + sep +
         Num(a) + sep + Num(b) + "\n";
}

// FEMTO: 6 columns, ',' or ';', optional BOM; the clock gives the time and a run across
// midnight keeps counting up.
TEST(FemtoReader, ReadsColumnsAndWrapsMidnight) {
  TempDir dir;
  const auto run = dir / "Bearing1_3";
  const auto h = Samples(20, 7), v = Samples(20, 8);
  struct Snap {
    int hour, minute, second;
    char sep;
    const char* prefix;
  };
  const Snap snaps[] = {
      {23, 59, 45, ',', ""}, {23, 59, 55, ';', ""}, {0, 0, 5, ',', "\xEF\xBB\xBF"}};
  for (int k = 0; k < 3; ++k) {
    std::string text = snaps[k].prefix;
    for (std::size_t i = 0; i < h.size(); ++i)
      text += FemtoRow(snaps[k].hour, snaps[k].minute, snaps[k].second, "1.9691e+05", h[i], v[i],
                       snaps[k].sep);
    char name[32];
    std::snprintf(name, sizeof name, "acc_%05d.csv", k + 1);
    WriteText(run / name, text);
  }
  const auto reader = MakeReader(Format::kFemto);
  const auto refs = reader->ListRun(run);
  ASSERT_EQ(refs.size(), 3u);
  EXPECT_NEAR(refs[0].time_s, 0.0, 1e-9);
  EXPECT_NEAR(refs[1].time_s, 10.0, 1e-9);
  EXPECT_NEAR(refs[2].time_s, 20.0, 1e-9);
  for (const auto& ref : refs) {
    const Recording r = reader->Read(ref.path);
    EXPECT_EQ(r.channels[0].samples, h);
    EXPECT_EQ(r.channels[1].samples, v);
  }
  const Recording first = reader->Read(refs[0].path);
  EXPECT_NEAR(first.time_s, 23 * 3600 + 59 * 60 + 45 + 0.19691, 1e-9);  // Seconds since midnight.
  EXPECT_EQ(first.condition.radial_load_n, 4000.0);                     // Condition 1.
  EXPECT_DOUBLE_EQ(first.condition.shaft_speed_hz, 1800.0 / 60.0);
  EXPECT_EQ(first.bearing.id, "femto");
}

std::string ImsText(std::size_t rows, std::size_t cols, unsigned seed,
                    std::vector<std::vector<double>>* out) {
  out->assign(cols, {});
  std::string s;
  for (std::size_t c = 0; c < cols; ++c) (*out)[c] = Samples(rows, seed + c, 0.1);
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t c = 0; c < cols; ++c) s += Num((*out)[c][i]) + (c + 1 == cols ? "\r\n" : "\t");
  return s;
}

// IMS: 4 or 8 tab-separated channels; times from the file names, across a leap day.
TEST(ImsReader, ReadsChannelsAndTimesFromNames) {
  TempDir dir;
  std::vector<std::vector<double>> a, b;
  WriteText(dir / "2004.02.28.23.55.00", ImsText(30, 4, 10, &a));
  WriteText(dir / "2004.02.29.00.05.00", ImsText(30, 4, 20, &b));
  WriteText(dir / "2004.03.01.00.05.00", ImsText(30, 8, 30, &b));
  const auto reader = MakeReader(Format::kIms);
  const auto refs = reader->ListRun(dir.path());
  ASSERT_EQ(refs.size(), 3u);
  EXPECT_EQ(refs[1].time_s, 600.0);
  EXPECT_EQ(refs[2].time_s, 600.0 + 24 * 3600.0);  // 2004 is a leap year: Feb 29 exists.
  const Recording r4 = reader->Read(refs[0].path);
  ASSERT_EQ(r4.channels.size(), 4u);
  for (std::size_t c = 0; c < 4; ++c) EXPECT_EQ(r4.channels[c].samples, a[c]);
  EXPECT_EQ(r4.channels[3].name, "ch4");
  EXPECT_EQ(r4.sample_rate_hz, 20000);
  const Recording r8 = reader->Read(refs[2].path);
  ASSERT_EQ(r8.channels.size(), 8u);
  EXPECT_EQ(r8.channels[7].samples, b[7]);
  EXPECT_EQ(r8.bearing.id, "za2115");
  EXPECT_FALSE(r8.warnings.empty());  // 30 rows, not 20480.
}

// The format is told from names and first lines.
TEST(GuessFormat, TellsTextFormats) {
  TempDir dir;
  WriteText(dir / "5.csv", XjtuText({1.0}, {2.0}, "\r\n"));
  WriteText(dir / "acc_00001.csv", FemtoRow(1, 2, 3, "4", 0.5, 0.25, ','));
  WriteText(dir / "other.csv", FemtoRow(1, 2, 3, "4", 0.5, 0.25, ';'));
  WriteText(dir / "2004.02.12.10.32.39", "0.1\t0.2\t0.3\t0.4\n");
  WriteText(dir / "mystery.txt", "a b c\n");
  EXPECT_EQ(GuessFormat(dir / "5.csv"), Format::kXjtu);
  EXPECT_EQ(GuessFormat(dir / "acc_00001.csv"), Format::kFemto);
  EXPECT_EQ(GuessFormat(dir / "other.csv"), Format::kFemto);
  EXPECT_EQ(GuessFormat(dir / "2004.02.12.10.32.39"), Format::kIms);
  testing::ExpectDataError([&] { GuessFormat(dir / "mystery.txt"); }, {"mystery.txt"});
}

TEST(Format, NamesRoundTripAndUnknownIsRejected) {
  for (Format f : {Format::kXjtu, Format::kFemto, Format::kCwru, Format::kIms, Format::kPaderborn})
    EXPECT_EQ(ParseFormat(FormatName(f)), f);
  try {
    ParseFormat("hdf5");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("paderborn"), std::string::npos);
  }
}

TEST(ReadOptions, DefaultsValidAndBadValuesRejected) {
  EXPECT_NO_THROW(ReadOptions{}.Validate());
  ReadOptions o;
  o.sample_rate_hz = -1;
  EXPECT_THROW(o.Validate(), ConfigError);
  o = {};
  o.max_rows = 0;
  EXPECT_THROW(o.Validate(), ConfigError);
}

}  // namespace
}  // namespace bt::ingest
