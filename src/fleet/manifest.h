// Manifests: a CSV file with a header and one run per row, either a catalog entry
// `id,dataset,run` or a plain folder `id,folder,format,bearing,rpm,load_n,fault` (a manifest
// may mix both; empty cells where a column does not apply). docs/fleet.md.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fleet/fleet.h"

namespace bt::fleet {

struct ManifestOptions {
  /// Datasets a `dataset` row may name (the command's own: calibrate takes run-to-failure runs).
  std::vector<std::string> datasets;
  /// Resolves catalog rows; nullopt = ResolveDataRoot()'s default.
  std::optional<std::filesystem::path> data_root;
  /// A `folder` row must name a folder (true) or may name a single file (false).
  bool folder_is_directory = true;
};

/// Reads and checks `path`. The whole file is refused (DataError naming the file and line) when
/// it is unreadable, has no header, lacks the `id` column or both column sets, or has rows with
/// more cells than the header. A bad row (empty or duplicate id, an id unfit for a folder name,
/// unknown dataset or run, missing cells, unreadable folder, a number that is not one) is
/// returned with Row::error = "FILE:LINE: what is wrong" and is never run. Relative folders are
/// taken from the manifest's folder.
std::vector<Row> ReadManifest(const std::filesystem::path& path, const ManifestOptions& options);

/// The files a manifest row reads: a catalog run's folder or record file under the data root
/// (nothing when the data are absent), or the row's folder (every file in it, recursively) or
/// file.
RowInputs ManifestRowInputs(const Row& row, const std::optional<std::filesystem::path>& data_root);

/// A single-run command driven by a manifest: what `calibrate --manifest` is, and what
/// `update --manifest` and `size --manifest` are once their job objects exist (docs/fleet.md).
struct ManifestCommand {
  std::filesystem::path manifest;
  ManifestOptions manifest_options;
  FleetOptions fleet;
  /// The row job; `inputs` may be left empty for ManifestRowInputs.
  RowJob job;
};

/// Reads the manifest (on the coordinating process only), runs the fleet and returns the exit
/// code: 0 when every row is ok, else the first failed or invalid row's (docs/errors.md).
int RunManifestCommand(ManifestCommand command);

}  // namespace bt::fleet
