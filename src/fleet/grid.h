// `generate --grid grid.json --out DIR`: twin training sets, one record per combination of the
// grid's axes, written as fleet rows (docs/fleet.md).
//
// grid.json is an object whose keys are axes, each a list of values (or one value):
//   bearing (catalog id), rpm, load_n, fault (none|outer|inner|ball), defect_width_mm,
//   effects (objects of twin EffectParameters fields), seed, duration_s, fs_hz;
// plus "format": "xjtu" (CSV, the default) or "cwru" (.mat, the vertical channel as DE).
// Combinations run with the first axis outermost; record k (1-based) has the id r<k>, padded.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "fleet/fleet.h"

namespace bt::fleet {

/// The grid axes in combination order.
const std::vector<std::string>& GridAxes();

struct Grid {
  std::string format = "xjtu";
  std::vector<Row> rows;  ///< One per combination; cells hold each axis value as JSON text.
};

/// Reads and checks the grid (DataError naming the file and the key for unknown keys, empty
/// axes, values of the wrong type, more than 1,000,000 combinations).
Grid ReadGrid(const std::filesystem::path& path);

struct GridCommand {
  std::filesystem::path grid;
  FleetOptions fleet;
};

/// Writes DIR/<id>/<id>.csv (or .mat) and <id>.params.json per combination, the summaries, and
/// DIR/index.csv: one line per record written, with its file, labels and parameter JSON.
/// Returns the exit code (0 when every record was written).
int RunGrid(const GridCommand& command);

}  // namespace bt::fleet
