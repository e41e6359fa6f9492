// The readers on the real excerpts under the data root (skipped, naming the file, if absent).
// Expected values come from the SOURCES.md files and the sources of docs/references.md, not
// from running this code.
#include <cmath>
#include <map>

#include "common/data_root.h"
#include "ingest/catalog.h"
#include "ingest/fixtures.h"
#include "ingest/read_recording.h"

namespace bt::ingest {
namespace {

namespace fs = std::filesystem;
using testing::Rms;

fs::path Root() { return ResolveDataRoot().value_or(fs::path("/nonexistent-data-root")); }

#define REQUIRE_PATH(p)                                                 \
  do {                                                                  \
    if (!fs::exists(p)) GTEST_SKIP() << "real data not found: " << (p); \
  } while (0)

// Pearson kurtosis E[(x−μ)^4]/σ^4.
double Kurtosis(const std::vector<double>& x) {
  double mean = 0;
  for (double v : x) mean += v;
  mean /= x.size();
  double m2 = 0, m4 = 0;
  for (double v : x) {
    const double d = (v - mean) * (v - mean);
    m2 += d;
    m4 += d * d;
  }
  m2 /= x.size();
  m4 /= x.size();
  return m4 / (m2 * m2);
}

TEST(RealXjtu, Bearing2_5ExcerptLoadsAndDegrades) {
  const RunSpec run = ResolveRun("xjtu", "Bearing2_5", Root());
  REQUIRE_PATH(run.folder);
  const auto reader = MakeReader(Format::kXjtu);
  const auto refs = reader->ListRun(run.folder);
  // xjtu-sy-excerpt/SOURCES.md: these 32 snapshot numbers.
  const std::vector<long> expected = {1,   11,  22,  33,  44,  55,  66,  77,  88,  99,  110,
                                      120, 131, 142, 153, 164, 175, 186, 197, 208, 219, 229,
                                      240, 251, 262, 273, 284, 295, 306, 317, 328, 339};
  std::vector<long> got;
  for (const auto& r : refs) got.push_back(r.index);
  ASSERT_EQ(got, expected);
  std::vector<double> rms;
  for (const auto& ref : refs) {
    const Recording r = reader->Read(ref.path);
    EXPECT_GE(r.num_samples(), 392u) << ref.path;
    EXPECT_LE(r.num_samples(), 410u) << ref.path;
    EXPECT_EQ(r.warnings.size(), 1u) << ref.path;  // Short snapshot.
    EXPECT_EQ(r.condition.shaft_speed_hz, 37.5);
    rms.push_back(Rms(r.channels[0].samples));
  }
  EXPECT_EQ(refs.back().time_s, 338 * 60.0);
  // SOURCES.md: horizontal RMS rises from about 1 g to 8 g at the end.
  EXPECT_GT(rms.back(), 4 * rms.front());
}

TEST(RealFemto, Bearing1_2HasAll871SnapshotsTenSecondsApart) {
  const RunSpec run = ResolveRun("femto", "1_2", Root());
  REQUIRE_PATH(run.folder);
  const auto refs = MakeReader(Format::kFemto)->ListRun(run.folder);
  ASSERT_EQ(static_cast<long>(refs.size()), run.expected_snapshots);
  for (std::size_t i = 1; i < refs.size(); ++i)
    ASSERT_NEAR(refs[i].time_s - refs[i - 1].time_s, 10.0, 0.01) << refs[i].path;
  // femto/SOURCES.md: the run goes from 08:47:05 to 11:12:05 (the second column is constant
  // within a file), i.e. 8700 s = 870 intervals of 10 s.
  EXPECT_NEAR(refs.back().time_s, 8700, 0.01);
}

TEST(RealFemto, StreamedSnapshotsHave2560RowsAndPublishedRms) {
  const RunSpec run = ResolveRun("femto", "1_2", Root());
  REQUIRE_PATH(run.folder);
  std::map<long, std::pair<double, double>> rms;
  long count = 0;
  ForEachSnapshot(run.folder, Format::kFemto, {}, [&](const SnapshotRef& ref, Recording&& r) {
    ++count;
    ASSERT_EQ(r.num_samples(), 2560u) << ref.path;
    EXPECT_TRUE(r.warnings.empty());
    EXPECT_NEAR(r.time_s, 10.0 * (ref.index - 1), 0.01);
    if (ref.index == 1 || ref.index == 436 || ref.index == 842 || ref.index == 871)
      rms[ref.index] = {Rms(r.channels[0].samples), Rms(r.channels[1].samples)};
    if (ref.index == 1) {
      EXPECT_EQ(r.channels[0].samples.front(), 0.05);
      EXPECT_EQ(r.channels[1].samples.front(), -0.253);
    }
  });
  EXPECT_EQ(count, 871);
  // femto/SOURCES.md, rounded to 3 decimals there.
  EXPECT_NEAR(rms[1].first, 0.539, 0.0005);
  EXPECT_NEAR(rms[1].second, 0.421, 0.0005);
  EXPECT_NEAR(rms[436].second, 0.461, 0.0005);
  EXPECT_NEAR(rms[842].first, 1.217, 0.0005);
  EXPECT_NEAR(rms[871].first, 2.234, 0.0005);
  EXPECT_NEAR(rms[871].second, 4.068, 0.0005);
}

// cwru/SOURCES.md: in-file RPM and DE sample count of every record.
TEST(RealCwru, EveryRecordMatchesSources) {
  const std::map<int, std::pair<double, std::size_t>> table = {
      {97, {1796, 243938}},  {105, {1797, 121265}}, {106, {1772, 121991}}, {118, {1796, 122571}},
      {130, {1796, 121991}}, {131, {1773, 122426}}, {169, {1796, 121846}}, {170, {1774, 121846}},
      {174, {1796, 63788}},  {185, {1796, 121846}}, {186, {1772, 122136}}, {197, {1796, 121846}},
      {198, {1772, 122136}}, {209, {1797, 122136}}, {222, {1796, 121991}}, {234, {1796, 122426}},
      {235, {1771, 121991}}};
  int seen = 0;
  for (const auto& [no, facts] : table) {
    const RecordSpec spec = ResolveRecord("cwru", std::to_string(no), Root());
    if (!fs::exists(spec.file)) continue;
    ++seen;
    const Recording r = ReadRecording(spec.file, Format::kCwru);
    EXPECT_DOUBLE_EQ(r.condition.shaft_speed_hz * 60, facts.first) << no;
    EXPECT_EQ(r.num_samples(), facts.second) << no;
    EXPECT_EQ(r.sample_rate_hz, (no == 97 || no == 174) ? 48000 : 12000) << no;
    EXPECT_EQ(r.channels.size(), (no == 97 || no == 174) ? 2u : 3u) << no;  // No BA in 97, 174.
    EXPECT_EQ(r.warnings.size(), no == 174 ? 1u : 0u) << no;
  }
  if (seen == 0)
    GTEST_SKIP() << "real data not found: " << ResolveRecord("cwru", "105", Root()).file;
}

TEST(RealCwru, Record174ResolvesToX173) {
  const RecordSpec spec = ResolveRecord("cwru", "174", Root());
  REQUIRE_PATH(spec.file);
  const Recording r = ReadRecording(spec.file, Format::kCwru);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("X173"), std::string::npos);
  EXPECT_EQ(r.sample_rate_hz, 48000);
  EXPECT_EQ(r.fault, FaultType::kInnerRace);
}

// Pearson kurtosis of X<nnn>_DE_time computed with scipy (docs/signal.md §7).
TEST(RealCwru, DeKurtosisMatchesScipy) {
  const std::map<int, double> kurtosis = {
      {106, 5.542}, {170, 22.084}, {186, 8.837}, {198, 2.940}, {235, 21.971}};
  for (const auto& [no, k] : kurtosis) {
    const RecordSpec spec = ResolveRecord("cwru", std::to_string(no), Root());
    REQUIRE_PATH(spec.file);
    ReadOptions o;
    o.channel = "DE";
    EXPECT_NEAR(Kurtosis(ReadRecording(spec.file, Format::kCwru, o).channels[0].samples), k, 0.0005)
        << no;
  }
}

}  // namespace
}  // namespace bt::ingest
