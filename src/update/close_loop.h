// calibrate --close-loop: the update loop on a calibrated run (docs/update.md §4.1).
//
// The measured side is the run's last snapshot (the largest defect), on the calibration's
// indicator channel: its first half is fitted and its second half held out. The declared
// twin is the calibrated one: the twin map's base (run condition, calibrated noise) with the
// defect the calibration inverted for that snapshot. What the update then finds is what the
// calibrated twin still lacks.
#pragma once

#include <filesystem>
#include <functional>

#include "calibrate/calibrate.h"
#include "calibrate/jobs.h"
#include "common/progress.h"
#include "update/update.h"

namespace bt::update {

/// The update problem of a calibration. DataError when the last snapshot cannot be read or is
/// too short to hold out half of it (2048 samples).
UpdateProblem CloseLoopProblem(const calibrate::Calibration& calibration);

struct CloseLoopOptions {
  UpdateOptions update;
  /// The update JSON; "" = beside the calibration JSON, <stem>.update.json.
  std::filesystem::path json_out;
  std::filesystem::path report_dir;  ///< "" = no update report.
  bool quiet = false;
  void Validate() const;
};

/// The stage `calibrate --close-loop` hangs on CalibrateJob::after_calibration: runs the update
/// on the calibration, prints its table, and returns the writer of its JSON (with the
/// calibration's provenance, the update seed and the snapshot's checksum) and report.
calibrate::CalibrateJob::AfterCalibration CloseLoopStage(const CloseLoopOptions& options);

}  // namespace bt::update
