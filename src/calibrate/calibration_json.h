// The calibration file (results/<dataset>_<run>.json): a strict, versioned JSON export of a
// Calibration. Schema: docs/calibration.schema.json, described in docs/calibration.md.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "calibrate/calibrate.h"

namespace bt::calibrate {

/// The schema_version this build writes. It also reads "bearingtwin.calibration/1" (files from
/// before structure identification: no "structure" object).
inline constexpr const char* kCalibrationSchemaVersion = "bearingtwin.calibration/2";
inline constexpr const char* kCalibrationSchemaVersion1 = "bearingtwin.calibration/1";

nlohmann::json ToJson(const Calibration& c);

/// Reads what `generate` and round-trip checks need (run, trend, fits, map, provenance).
/// Throws DataError naming `source` and the field when the document is not a valid calibration,
/// including a schema_version other than kCalibrationSchemaVersion(1).
Calibration CalibrationFromJson(const nlohmann::json& j, const std::string& source);

/// Reads and parses a calibration file (DataError naming the file on any problem).
Calibration LoadCalibration(const std::filesystem::path& path);

/// Violations of `j` against the published schema (empty = valid). The schema text is compiled
/// into the library from docs/calibration.schema.json.
std::vector<std::string> ValidateCalibrationSchema(const nlohmann::json& j);

/// Writes the calibration atomically.
void SaveCalibration(const Calibration& c, const std::filesystem::path& path);

}  // namespace bt::calibrate
