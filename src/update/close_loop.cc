#include "update/close_loop.h"

#include <cstdio>

#include "common/error.h"
#include "ingest/read_recording.h"
#include "update/job.h"

namespace bt::update {
namespace {

// The calibration spells its family as FamilyName does; "ftf" (cage) has no envelope family.
Family FamilyFor(const std::string& fault_family) {
  for (Family f : {Family::kBpfo, Family::kBpfi, Family::kBsf2x})
    if (fault_family == FamilyName(f)) return f;
  return Family::kNone;
}

}  // namespace

UpdateProblem CloseLoopProblem(const calibrate::Calibration& c) {
  if (c.trend.snapshots.empty() || c.defect.empty())
    throw DataError("close-loop: the calibration holds no snapshot");
  const calibrate::SnapshotFeatures& last = c.trend.snapshots.back();
  const std::filesystem::path file = c.run.folder / last.file;
  ingest::ReadOptions ro;
  ro.sample_rate_hz = c.run.sample_rate_hz;
  const ingest::Recording rec = ingest::ReadRecording(file, c.run.format, ro);
  const std::vector<double>& x = rec.channels.at(rec.ChannelIndex(c.indicator_channel)).samples;
  if (x.size() < 2048)
    throw DataError("close-loop: snapshot " + file.string() + " has " + std::to_string(x.size()) +
                    " samples on '" + c.indicator_channel +
                    "'; at least 2048 are needed to fit one half and hold out the other");

  twin::TwinParameters declared = c.map.base;
  const calibrate::DefectPoint& d = c.defect.back();
  if (d.width_m > 0) {
    declared.defect.location = calibrate::DefectLocationFor(c.trend.fault_family);
    declared.defect.width_m = d.width_m;
    declared.defect.depth_m = c.map.growth_depth_m;
  } else {
    declared.defect.location = twin::DefectLocation::kNone;
  }
  declared.Validate();

  Case fit;
  fit.fs_hz = rec.sample_rate_hz;
  fit.declared = declared;
  fit.family = d.width_m > 0 ? FamilyFor(c.trend.fault_family) : Family::kNone;
  Case hold = fit;
  const std::string label = c.run.dataset + "/" + c.run.run_id + "/" + last.file;
  const std::size_t half = x.size() / 2;
  fit.label = label + " (first half)";
  fit.samples.assign(x.begin(), x.begin() + static_cast<long>(half));
  hold.label = label + " (second half)";
  hold.samples.assign(x.begin() + static_cast<long>(half), x.end());
  UpdateProblem p;
  p.fit.push_back(std::move(fit));
  p.holdout.push_back(std::move(hold));
  p.holdout_description = "the second half of the last snapshot (" + label + ")";
  return p;
}

void CloseLoopOptions::Validate() const { update.Validate(); }

calibrate::CalibrateJob::AfterCalibration CloseLoopStage(const CloseLoopOptions& options) {
  options.Validate();
  return [options](const calibrate::Calibration& c,
                   const std::filesystem::path& out) -> std::function<void()> {
    const Progress progress(options.quiet);
    UpdateOptions uo = options.update;
    uo.twin_channel = c.map.twin_channel;  // The twin axis the calibration compared.
    const UpdateProblem problem = CloseLoopProblem(c);
    progress.Report("close-loop: update on " + problem.holdout_description);
    Provenance prov = c.provenance;
    prov.seed = uo.seed;
    std::filesystem::path json = options.json_out;
    if (json.empty()) json = out.parent_path() / (out.stem().string() + ".update.json");
    const UpdateStage stage =
        RunUpdateStage(problem, uo, prov, json, options.report_dir,
                       "close-loop (update on the calibrated twin):\n", progress);
    return [json, write = stage.write, dir = options.report_dir]() {
      write();
      std::printf("  wrote %s%s\n", json.string().c_str(),
                  dir.empty() ? "" : (" and " + (dir / "report.md").string()).c_str());
    };
  };
}

}  // namespace bt::update
