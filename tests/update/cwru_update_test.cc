// update on real CWRU records (docs/update.md §5.2). Skipped, naming the file, when absent.
//
// The kinematic twin at the recorded RPM puts its fault lines a few tenths of a percent from
// the measured envelope lines. The update is fitted on one motor load of an assembly and
// judged on another load it did not see, against the seed paper's 0.222% twin-vs-measured
// error ([Fan2025] §5.2; keys in docs/references.md).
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

constexpr double kPaperErrorPct = 0.222;  // [Fan2025] §5.2, twin vs measured (outer race).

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
// installation dominates ([SmithRandall2015]): so the update is fitted on one load of an
// assembly and judged on another load of the same assembly, which it did not see.
TEST(CwruUpdateTest, HeldOutFaultFrequencyErrorBelowPaper) {
  const std::pair<const char*, const char*> pairs[] = {
      {"130", "131"}, {"105", "106"}, {"197", "198"}, {"234", "235"}, {"169", "170"}};
  double before = 0, after = 0;
  int n = 0, contact = 0;
  std::string table =
      "| fit | held out | added | held-out error before % | after % | paper % |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& [fit_id, hold_id] : pairs) {
    MeasuredInput fit, hold;
    std::string why;
    if (!Load("cwru", fit_id, &fit, &why) || !Load("cwru", hold_id, &hold, &why))
      GTEST_SKIP() << why;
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

}  // namespace
}  // namespace bt::update
