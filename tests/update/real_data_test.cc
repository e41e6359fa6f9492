// update on real data (docs/update.md §5.2–5.3). Skipped, naming the file, when absent.
//
// CWRU: the kinematic twin at the recorded RPM puts its fault lines a few tenths of a percent
// from the measured envelope lines. The update is fitted on one outer-race (130) and one
// inner-race (105) record and judged on the other drive-end records it did not see, against
// the seed paper's 0.222% twin-vs-measured error (physics.md §8.2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common/data_root.h"
#include "common/error.h"
#include "ingest/catalog.h"
#include "ingest/read_recording.h"
#include "update/report.h"
#include "update/update.h"

namespace bt::update {
namespace {

constexpr double kPaperErrorPct = 0.222;  // physics.md §8.2, twin vs measured (outer race).

// Reads a catalog record's own channel; returns false (and the reason) when the file is absent.
bool Load(const std::string& dataset, const std::string& id, MeasuredInput* in, std::string* why) {
  const auto root = ResolveDataRoot();
  if (!root) {
    *why = "no data root: " + DataRootHelp();
    return false;
  }
  const ingest::RecordSpec spec = ingest::ResolveRecord(dataset, id, *root);
  if (!std::filesystem::exists(spec.file)) {
    *why = "missing " + spec.file.string();
    return false;
  }
  ingest::ReadOptions ro;
  ro.channel = spec.channel;
  in->recording = ingest::ReadRecording(spec.file, spec.format, ro);
  if (in->recording.bearing.num_balls <= 0) in->recording.bearing = spec.bearing;
  if (!(in->recording.condition.shaft_speed_hz > 0)) in->recording.condition = spec.condition;
  in->channel = spec.channel;
  in->fault = spec.fault;
  in->label = dataset + "/" + id;
  return true;
}

// Each CWRU fault (type, size) is one bearing assembly recorded at several motor loads, and
// installation dominates (physics.md §3.1): so the update is fitted on one load of an assembly
// and judged on another load of the same assembly, which it did not see.
TEST(CwruUpdateTest, HeldOutFaultFrequencyErrorBelowPaper) {
  const std::pair<const char*, const char*> pairs[] = {
      {"130", "131"}, {"105", "106"}, {"197", "198"}, {"234", "235"}, {"169", "170"}};
  double before = 0, after = 0;
  int n = 0, contact = 0;
  std::string table = "| fit | held out | added | held-out error before % | after % | paper % |\n"
                      "|---|---|---|---|---|---|\n";
  for (const auto& [fit_id, hold_id] : pairs) {
    MeasuredInput fit, hold;
    std::string why;
    if (!Load("cwru", fit_id, &fit, &why) || !Load("cwru", hold_id, &hold, &why)) GTEST_SKIP() << why;
    const UpdateResult r = RunUpdate(MakeProblem({fit}, {hold}), UpdateOptions{}, Progress(true));
    std::printf("%s\n", MarkdownTable(r).c_str());
    std::string added;
    for (EffectKind e : r.added) added += (added.empty() ? "" : ", ") + std::string(EffectName(e));
    if (!r.added.empty() && r.added.front() == EffectKind::kContactAngle) ++contact;
    for (const CaseError& c : r.cases) {
      if (!c.held_out) continue;
      char row[256];
      std::snprintf(row, sizeof row, "| %s | %s | %s | %.3f | %.3f | %.3f |\n", fit_id, hold_id,
                    added.empty() ? "—" : added.c_str(), c.error_before_pct, c.error_after_pct,
                    kPaperErrorPct);
      table += row;
      if (!std::isfinite(c.error_before_pct) || !std::isfinite(c.error_after_pct)) continue;
      before += c.error_before_pct;
      after += c.error_after_pct;
      ++n;
    }
  }
  ASSERT_GE(n, 3) << table;
  before /= n;
  after /= n;
  char last[160];
  std::snprintf(last, sizeof last, "| mean of %d | | | %.3f | %.3f | %.3f |\n", n, before, after,
                kPaperErrorPct);
  std::printf("%s%s", table.c_str(), last);
  // Which effect is found is the update's finding, not asserted here (printed and documented).
  std::printf("contact_angle found first on %d of %zu assemblies\n", contact, std::size(pairs));
  EXPECT_LT(after, kPaperErrorPct);
  EXPECT_LT(after, before);
}

// XJTU-SY 2_5 excerpt snapshots hold ~400 samples (< 3 BPFO periods at 25.6 kHz): the fault
// line cannot be resolved, so the update must not claim a fault-line effect.
TEST(LateLifeUpdateTest, XjtuExcerptCannotResolveFaultLines) {
  const auto root = ResolveDataRoot();
  if (!root) GTEST_SKIP() << DataRootHelp();
  const ingest::RunSpec run = ingest::ResolveRun("xjtu", "2_5", *root);
  if (!std::filesystem::exists(run.folder)) GTEST_SKIP() << "missing " << run.folder.string();
  const auto snaps = ingest::MakeReader(run.format)->ListRun(run.folder);
  ASSERT_FALSE(snaps.empty());
  MeasuredInput in;
  in.recording = ingest::ReadRecording(snaps.back().path, run.format);
  in.recording.bearing = run.bearing;
  in.recording.condition = run.condition;
  in.channel = "horizontal";
  in.fault = run.failed_element;
  in.label = "xjtu/2_5/" + snaps.back().path.filename().string();
  const std::size_t n = in.recording.num_samples();
  std::printf("XJTU 2_5 last snapshot: %zu samples = %.4f s, %.2f BPFO periods\n", n,
              in.recording.duration_s(), in.recording.duration_s() * 3.083 * run.condition.shaft_speed_hz);
  if (n < 2048) {
    // Too short to hold out half of it: a clear DataError, not a made-up answer.
    EXPECT_THROW(MakeProblem({in}, {}), bt::DataError);
    return;
  }
  const UpdateResult r = RunUpdate(MakeProblem({in}, {}), UpdateOptions{}, Progress(true));
  std::printf("%s\n", MarkdownTable(r).c_str());
  for (EffectKind e : r.added) {
    EXPECT_NE(e, EffectKind::kContactAngle);
    EXPECT_NE(e, EffectKind::kSlip);
  }
}

// FEMTO Bearing1_2, a late-life snapshot: report what the update finds (printed; the assertion
// is only that the loop ends with a verdict and does not make the fit worse).
TEST(LateLifeUpdateTest, FemtoBearing1_2LateSnapshot) {
  const auto root = ResolveDataRoot();
  if (!root) GTEST_SKIP() << DataRootHelp();
  const ingest::RunSpec run = ingest::ResolveRun("femto", "1_2", *root);
  if (!std::filesystem::exists(run.folder)) GTEST_SKIP() << "missing " << run.folder.string();
  const auto snaps = ingest::MakeReader(run.format)->ListRun(run.folder);
  ASSERT_FALSE(snaps.empty());
  MeasuredInput in;
  in.recording = ingest::ReadRecording(snaps.back().path, run.format);
  in.recording.bearing = run.bearing;
  in.recording.condition = run.condition;
  in.channel = "horizontal";
  in.fault = ingest::FaultType::kUnknown;  // FEMTO labels no failed element for 1_2.
  in.label = "femto/1_2/" + snaps.back().path.filename().string();
  UpdateOptions o;
  o.twin_duration_s = 0.5;
  const UpdateResult r = RunUpdate(MakeProblem({in}, {}), o, Progress(true));
  std::printf("%s\n", MarkdownTable(r).c_str());
  EXPECT_FALSE(r.verdict.empty());
  EXPECT_LE(r.final_fit.combined, r.initial_fit.combined + 1e-12);
}

}  // namespace
}  // namespace bt::update
