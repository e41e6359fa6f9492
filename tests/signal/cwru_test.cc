// Checks on the real CWRU records ([CWRU], [SmithRandall2015]; docs/references.md). Skipped,
// naming the file, when absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "common/data_root.h"
#include "ingest/catalog.h"
#include "ingest/read_recording.h"
#include "signal/fault_bands.h"
#include "signal/features.h"
#include "signal/time_stats.h"

namespace bt::signal {
namespace {

struct Loaded {
  ingest::Recording rec;
  ingest::RecordSpec spec;
};

// Reads the record's own channel (DE); skips the test if the file is not there.
#define LOAD_OR_SKIP(var, id)                                                  \
  Loaded var;                                                                  \
  do {                                                                         \
    const auto root = ResolveDataRoot();                                       \
    if (!root) GTEST_SKIP() << "no data root: " << DataRootHelp();             \
    var.spec = ingest::ResolveRecord("cwru", id, *root);                       \
    if (!std::filesystem::exists(var.spec.file))                               \
      GTEST_SKIP() << "missing " << var.spec.file.string();                    \
    ingest::ReadOptions ro;                                                    \
    ro.channel = var.spec.channel;                                             \
    var.rec = ingest::ReadRecording(var.spec.file, ingest::Format::kCwru, ro); \
  } while (0)

// Pearson kurtosis of the DE channel against Smith & Randall's tabulated values
// ([SmithRandall2015] Table B2; independently recomputed with scipy, docs/signal.md §7), within
// 0.5%.
TEST(CwruTest, DriveEndKurtosisMatchesSmithRandall) {
  const std::pair<const char*, double> expected[] = {
      {"106", 5.54}, {"170", 22.1}, {"186", 8.84}, {"198", 2.94}, {"235", 22.0}};
  for (const auto& [id, kurtosis] : expected) {
    LOAD_OR_SKIP(l, id);
    ASSERT_EQ(l.rec.channels.size(), 1u);
    EXPECT_NEAR(ComputeTimeStats(l.rec.channels[0].samples).kurtosis, kurtosis, 0.005 * kurtosis)
        << "record " << id;
  }
}

struct EnvelopeCase {
  const char* id;
  const char* dominant;   // DiagnoseFaultFamily result
  const char* strongest;  // family whose fundamental is the strongest SES line, or "none"
};

// The SES of the one band rule (ComputeFaultEnvelope: fast kurtogram, band >= 4×BPFI), at the
// recorded RPM. "Strongest line": the largest SES bin in [0.8·FTF, 1.2·BPFI]; it must lie
// within 2% of the named family's fundamental. For the healthy 97, "neither" means: the
// strongest line is within 2% of neither BPFO nor BPFI, neither fundamental reaches
// DiagnosisOptions::min_snr, and the diagnosis is "none".
TEST(CwruTest, EnvelopeDiagnosis) {
  const EnvelopeCase cases[] = {
      {"130", "bpfo", "bpfo"}, {"105", "bpfi", "bpfi"}, {"97", "none", "none"}};
  for (const EnvelopeCase& c : cases) {
    LOAD_OR_SKIP(l, c.id);
    const std::vector<double>& x = l.rec.channels[0].samples;
    ASSERT_GT(l.rec.condition.shaft_speed_hz, 0.0);
    const FaultFrequencies f =
        ComputeFaultFrequencies(l.spec.bearing, l.rec.condition.shaft_speed_hz);
    const FeatureOptions fo;
    const EnvelopeSpectrum s = ComputeFaultEnvelope(x, l.rec.sample_rate_hz, f.bpfi_hz, fo);
    EXPECT_TRUE(s.band_from_kurtogram);

    std::size_t k = 0;
    for (std::size_t j = 1; j < s.size(); ++j) {
      const double fj = s.frequency_hz[j];
      if (fj < 0.8 * f.ftf_hz || fj > 1.2 * f.bpfi_hz) continue;
      if (k == 0 || s.amplitude[j] > s.amplitude[k]) k = j;
    }
    ASSERT_GT(k, 0u);
    const double strongest_hz = s.frequency_hz[k];
    const bool at_bpfo = std::fabs(strongest_hz - f.bpfo_hz) <= 0.02 * f.bpfo_hz;
    const bool at_bpfi = std::fabs(strongest_hz - f.bpfi_hz) <= 0.02 * f.bpfi_hz;
    EXPECT_EQ(at_bpfo, std::string(c.strongest) == "bpfo") << c.id << " strongest " << strongest_hz;
    EXPECT_EQ(at_bpfi, std::string(c.strongest) == "bpfi") << c.id << " strongest " << strongest_hz;

    const DiagnosisOptions dopt;
    const Diagnosis d = DiagnoseFaultFamily(s, f, dopt);
    EXPECT_EQ(d.DominantName(), c.dominant) << "record " << c.id;
    if (std::string(c.dominant) == "none") {
      for (const FamilyScore& fs : d.families) {
        if (fs.family != FaultFamily::kBpfo && fs.family != FaultFamily::kBpfi) continue;
        EXPECT_LT(fs.metrics.harmonics.front().line.snr, dopt.min_snr)
            << FaultFamilyName(fs.family);
      }
    }
  }
}

// ExtractFeatures on a real record: the BPFO line of 130 within 2% of BPFO at the file's RPM.
TEST(CwruTest, FeaturesOfOuterRaceRecord) {
  LOAD_OR_SKIP(l, "130");
  l.rec.bearing = l.spec.bearing;  // the catalog geometry, whatever the reader filled in
  const std::vector<FeatureRow> rows = ExtractFeatures(l.rec, FeatureOptions{});
  ASSERT_EQ(rows.size(), 1u);
  const double bpfo =
      ComputeFaultFrequencies(l.spec.bearing, l.rec.condition.shaft_speed_hz).bpfo_hz;
  EXPECT_NEAR(rows[0].bpfo.peak_hz, bpfo, 0.02 * bpfo);
  EXPECT_GT(rows[0].bpfo.snr, 10.0);
}

}  // namespace
}  // namespace bt::signal
