// `size --manifest records.csv --out-dir DIR` and `update --manifest records.csv --out-dir DIR`:
// one run per manifest row (`id,dataset,run` with run = the record, or
// `id,folder,format,bearing,rpm,load_n,fault` with folder = the record file), each written into
// DIR/<id>/ exactly as the single-run command writes it (docs/fleet.md).
#pragma once

#include <filesystem>

#include "calibrate/size.h"
#include "fleet/fleet.h"
#include "update/job.h"

namespace bt::fleet {

struct SizeFleet {
  /// The options of every row (seed, channel, data root); its record fields and outputs are
  /// ignored.
  calibrate::SizeJob base;
  std::filesystem::path manifest;
  FleetOptions fleet;
};

/// Each row writes DIR/<id>/size.json. Returns the exit code (0 when every row is ok).
int RunSizeManifest(const SizeFleet& fleet);

struct UpdateFleet {
  /// The options of every row (seed, twin seconds, steps, replicates, bootstrap, resonator,
  /// channel, data root); its record fields, held-out records and outputs are ignored: a row is
  /// one record, updated without a held-out record.
  update::UpdateJob base;
  std::filesystem::path manifest;
  FleetOptions fleet;
};

/// Each row writes DIR/<id>/update.json and DIR/<id>/report/. Returns the exit code.
int RunUpdateManifest(const UpdateFleet& fleet);

}  // namespace bt::fleet
