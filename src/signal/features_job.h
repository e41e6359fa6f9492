// The `features` command as a library call: resolve a catalog record or run, or read one file,
// and print one row of features per snapshot (or record) and channel.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "signal/features.h"

namespace bt::signal {

struct FeaturesJob {
  std::string dataset;    ///< "cwru", "xjtu", ...; with record_id.
  std::string record_id;  ///< A record ("130") or a run ("2_5").
  std::optional<std::filesystem::path> data_root;
  std::filesystem::path file;  ///< Or one file...
  std::string format;          ///< ...in this format ("" = guess from the file).
  std::string bearing;         ///< Catalog bearing for --file (fault lines need it).
  double rpm = 0;              ///< Shaft speed for --file when the file has none.
  bool json = false;
  std::size_t max_rows = 50'000'000;  ///< Input limits (docs/reliability.md).
  std::size_t max_snapshots = 100'000;
  FeatureOptions options;
};

/// Writes the table (tab-separated, header first) or a JSON array to `out`. Throws DataError
/// naming the missing file, with where to get it, when the data are absent.
void RunFeaturesJob(const FeaturesJob& job, std::ostream& out);

}  // namespace bt::signal
