#include "signal/features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "signal/feature_json.h"
#include "synthetic.h"

namespace bt::signal {
namespace {

ingest::Recording OuterRaceRecording(std::size_t n) {
  ingest::Recording rec;
  rec.sample_rate_hz = 12000;
  rec.source_file = "synthetic.mat";
  rec.time_s = 60.0;
  rec.bearing.id = "6205";
  rec.bearing.ball_diameter_m = 7.94e-3;
  rec.bearing.pitch_diameter_m = 39.04e-3;
  rec.bearing.num_balls = 9;
  rec.condition.shaft_speed_hz = 29.95;
  testing::ImpactTrain p;
  p.n = n;
  p.rate_hz = ComputeFaultFrequencies(rec.bearing, rec.condition.shaft_speed_hz).bpfo_hz;
  p.noise_sigma = 0.3;
  p.jitter = 0.01;
  rec.channels.push_back({"DE", "g", testing::MakeImpacts(p)});
  p.seed = 2;
  p.amplitude = 0.0;  // a second channel with noise only
  rec.channels.push_back({"FE", "g", testing::MakeImpacts(p)});
  return rec;
}

// One row per channel; the statistics are ComputeTimeStats of that channel; the BPFO line of the
// faulty channel sits at BPFO and the band is the one the kurtogram picked.
TEST(FeaturesTest, RowsPerChannelWithFaultLines) {
  const ingest::Recording rec = OuterRaceRecording(1 << 16);
  const std::vector<FeatureRow> rows = ExtractFeatures(rec, FeatureOptions{});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].channel, "DE");
  EXPECT_EQ(rows[1].channel, "FE");
  EXPECT_EQ(rows[0].source, "synthetic.mat");
  EXPECT_EQ(rows[0].time_s, 60.0);
  EXPECT_EQ(rows[0].stats.kurtosis, ComputeTimeStats(rec.channels[0].samples).kurtosis);
  const double bpfo = ComputeFaultFrequencies(rec.bearing, 29.95).bpfo_hz;
  EXPECT_NEAR(rows[0].bpfo.peak_hz, bpfo, 0.003 * bpfo);
  EXPECT_GT(rows[0].bpfo.snr, 10.0);
  EXPECT_LT(rows[1].bpfo.snr, 5.0);
  // The rule: band at least (3 + 1) × BPFI wide.
  const double bpfi = ComputeFaultFrequencies(rec.bearing, 29.95).bpfi_hz;
  EXPECT_GE(rows[0].band_high_hz - rows[0].band_low_hz, 4 * bpfi * (1 - 1e-9));
  EXPECT_LE(rows[0].band_low_hz, 3000.0);
  EXPECT_GE(rows[0].band_high_hz, 3000.0);
}

TEST(FeaturesTest, ChannelSelection) {
  const ingest::Recording rec = OuterRaceRecording(1 << 13);
  FeatureOptions o;
  o.channels = {"FE"};
  const std::vector<FeatureRow> rows = ExtractFeatures(rec, o);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].channel, "FE");
  o.channels = {"BA"};
  EXPECT_THROW(ExtractFeatures(rec, o), DataError);
}

// Unknown bearing or speed: statistics are there, fault lines and band are NaN.
TEST(FeaturesTest, UnknownKinematicsGiveNan) {
  ingest::Recording rec = OuterRaceRecording(1 << 13);
  rec.condition.shaft_speed_hz = 0;
  const FeatureRow row = ExtractFeatures(rec, FeatureOptions{}).front();
  EXPECT_TRUE(std::isfinite(row.stats.rms));
  EXPECT_TRUE(std::isnan(row.bpfo.peak_hz));
  EXPECT_TRUE(std::isnan(row.ftf.peak_amp));
  EXPECT_TRUE(std::isnan(row.band_low_hz));
}

// A 400-sample snapshot at 25.6 kHz (the XJTU excerpt) holds < 4 periods of every line → NaN.
// A record with ≥ 4 BPFI periods but < 4 FTF periods resolves BPFI but not FTF.
TEST(FeaturesTest, ShortRecordsCannotResolveLines) {
  ingest::Recording rec = OuterRaceRecording(400);
  rec.sample_rate_hz = 25600;
  FeatureRow row = ExtractFeatures(rec, FeatureOptions{}).front();
  EXPECT_TRUE(std::isfinite(row.stats.kurtosis));
  EXPECT_TRUE(std::isnan(row.bpfo.peak_hz));
  EXPECT_TRUE(std::isnan(row.bpfi.peak_hz));
  EXPECT_TRUE(std::isnan(row.band_low_hz));

  rec = OuterRaceRecording(2400);  // 0.2 s: 32 BPFI periods, 2.4 FTF periods
  row = ExtractFeatures(rec, FeatureOptions{}).front();
  EXPECT_TRUE(std::isfinite(row.bpfi.peak_hz));
  EXPECT_TRUE(std::isnan(row.ftf.peak_hz));
}

// JSON keys are the table columns; NaN becomes null; values round-trip.
TEST(FeatureJsonTest, KeysColumnsAndNulls) {
  ingest::Recording rec = OuterRaceRecording(400);
  rec.sample_rate_hz = 25600;
  const FeatureRow row = ExtractFeatures(rec, FeatureOptions{}).front();
  const nlohmann::json j = ToJson(row);
  const std::vector<std::string>& cols = FeatureColumns();
  const std::vector<std::string> values = FeatureValues(row);
  ASSERT_EQ(cols.size(), values.size());
  EXPECT_EQ(j.size(), cols.size());
  for (const std::string& c : cols) EXPECT_TRUE(j.contains(c)) << c;
  for (const char* key : {"rms", "kurtosis", "crest_factor", "bpfo_peak_hz", "bpfo_peak_amp",
                          "bpfi_snr", "bsf_peak_hz", "ftf_peak_amp", "band_low_hz"})
    EXPECT_NE(std::find(cols.begin(), cols.end(), key), cols.end()) << key;
  EXPECT_EQ(cols[0], "source");
  EXPECT_DOUBLE_EQ(j.at("rms").get<double>(), row.stats.rms);
  EXPECT_TRUE(j.at("bpfo_peak_hz").is_null());
  const auto at = [&](const std::string& key) {
    return values[std::find(cols.begin(), cols.end(), key) - cols.begin()];
  };
  EXPECT_EQ(at("bpfo_peak_hz"), "nan");
  EXPECT_NEAR(std::stod(at("kurtosis")), row.stats.kurtosis, 1e-9 * row.stats.kurtosis);
}

}  // namespace
}  // namespace bt::signal
