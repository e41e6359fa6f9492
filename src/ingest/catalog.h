// The dataset catalog: bearing geometries, run-to-failure runs and one-off records of the public
// datasets, with where to find and download them (datasets/catalog.json, docs/data.md).
//
// The catalog text is, in this order: the file named by $BEARINGTWIN_CATALOG if set; the copy
// embedded at build time (src/ingest/catalog.cmake); else datasets/catalog.json of the source
// checkout this library was built from.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ingest/read_recording.h"
#include "ingest/recording.h"

namespace bt::ingest {

/// Geometry of a catalog bearing ("uer204", "6205", "6203-cwru-fe", "6203", "6203-mtk",
/// "femto", "za2115"). Throws ConfigError listing the ids.
const BearingGeometry& CatalogBearing(const std::string& id);
std::vector<std::string> CatalogBearingIds();

/// A run-to-failure run: ("xjtu", "2_5"), ("femto", "1_2"), ("ims", "2").
struct RunSpec {
  std::string dataset, run_id;  ///< run_id normalised: "2_5", never "Bearing2_5".
  Format format = Format::kXjtu;
  std::filesystem::path folder;  ///< Resolved under the data root (may not exist).
  BearingGeometry bearing;
  OperatingCondition condition;
  FaultType failed_element = FaultType::kUnknown;
  double sample_rate_hz = 0;
  long expected_snapshots = 0;     ///< From the catalog (0 = unknown).
  double snapshot_interval_s = 0;  ///< 60 XJTU, 10 FEMTO, 600 IMS.
  long snapshot_length = 0;        ///< 32768 XJTU, 2560 FEMTO, 20480 IMS.
  /// The dataset's own end-of-test rule, a vibration amplitude [g] (FEMTO: 20); 0 = none.
  double failure_threshold_g = 0;
  std::vector<std::filesystem::path> searched;  ///< Every folder looked at, best first.
};

/// Accepts "2_5" and "Bearing2_5". Unknown dataset or run → ConfigError listing the valid ones.
/// Does not require the data to exist: `folder` is the first candidate folder that exists, else
/// the first candidate. Use RequireRunData to check.
RunSpec ResolveRun(const std::string& dataset, const std::string& run_id,
                   const std::filesystem::path& data_root);
std::vector<std::string> CatalogRunIds(const std::string& dataset);

/// A one-off record: ("cwru", "130"), ("paderborn", "N15_M07_F10_KA01_1").
struct RecordSpec {
  std::string dataset, record_id;
  Format format = Format::kCwru;
  std::filesystem::path file;  ///< Resolved under the data root (may not exist).
  BearingGeometry bearing;
  OperatingCondition condition;  ///< Nominal speed (the file's own RPM may differ).
  FaultType fault = FaultType::kUnknown;
  double fault_size_m = 0;
  double sample_rate_hz = 0;
  std::string channel;  ///< The channel the record is about: "DE", "vibration_1".
  std::vector<std::filesystem::path> searched;  ///< Every file looked at, best first.
};

RecordSpec ResolveRecord(const std::string& dataset, const std::string& record_id,
                         const std::filesystem::path& data_root);
std::vector<std::string> CatalogRecordIds(const std::string& dataset);

/// Datasets in the catalog: "xjtu", "femto", "ims", "cwru", "paderborn".
std::vector<std::string> CatalogDatasets();

/// Text for a missing folder or file: what is missing, every path looked at, where to get it.
std::string MissingDataHelp(const std::string& dataset);

/// Throw DataError (with MissingDataHelp) when the run folder or record file does not exist.
void RequireRunData(const RunSpec& run);
void RequireRecordData(const RecordSpec& record);

}  // namespace bt::ingest
