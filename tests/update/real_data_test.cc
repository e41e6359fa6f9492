// update on late-life snapshots of the run-to-failure data (docs/update.md §5.3). Skipped,
// naming the file, when absent. The CWRU table is in cwru_update_test.cc.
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
              in.recording.duration_s(),
              in.recording.duration_s() * 3.083 * run.condition.shaft_speed_hz);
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
  EXPECT_FALSE(r.verdict.message.empty());
  EXPECT_LE(r.final_fit.combined, r.initial_fit.combined + 1e-12);
}

}  // namespace
}  // namespace bt::update
