// `calibrate --manifest runs.csv --out-dir DIR`: one calibration per manifest row, each written
// into DIR/<id>/ as `calibrate ... --out DIR/<id>/calibration.json --report DIR/<id>/report`
// writes it (docs/fleet.md).
#pragma once

#include <filesystem>

#include "calibrate/jobs.h"
#include "fleet/fleet.h"

namespace bt::fleet {

struct CalibrateFleet {
  /// The options of every row (seed, law, channel, limits, data root, synthetic fallback);
  /// its run fields (dataset, folder, ...) and outputs are ignored.
  calibrate::CalibrateJob base;
  std::filesystem::path manifest;
  FleetOptions fleet;
};

/// Runs the manifest; returns the exit code (0 when every row is ok).
int RunCalibrateManifest(const CalibrateFleet& fleet);

}  // namespace bt::fleet
