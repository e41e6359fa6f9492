// The `calibrate` and `generate` commands as library calls, so that the apps only parse flags.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "calibrate/calibrate.h"
#include "calibrate/generate.h"
#include "ingest/catalog.h"

namespace bt::calibrate {

struct CalibrateJob {
  // Either a catalog run...
  std::string dataset;  ///< "xjtu", "femto", "ims"; "" with `folder`.
  std::string run_id;   ///< "2_5", "1_2".
  std::optional<std::filesystem::path> data_root;
  // ...or a plain folder of snapshots.
  std::filesystem::path folder;
  std::string format;   ///< "xjtu" | "femto" | "ims".
  std::string bearing;  ///< Catalog bearing id.
  double rpm = 0;
  double load_n = 0;
  std::string fault = "outer";
  // Outputs.
  std::filesystem::path out;         ///< "" = results/<dataset>_<run>.json.
  std::filesystem::path report_dir;  ///< "" = no report.
  bool quiet = false;
  bool print_summary = true;  ///< The result lines on stdout (fleet runs: off).
  /// When the catalog run's data are absent: show the job on a twin-generated run (true), or
  /// stop with the missing-data error (false).
  bool synthetic_if_missing = true;
  long synthetic_snapshot_length = 0;  ///< 0 = the dataset's own length.
  std::uint64_t seed = 1;
  std::string command_line;
  CalibrateOptions options;
  /// Work on the finished calibration (`calibrate --close-loop` sets update::CloseLoopStage).
  /// It runs while the run's snapshots are still readable (a synthetic run's folder goes at
  /// the end) and before any file is written, so that a failure leaves no output; the writer
  /// it returns runs after the calibration's own files are written. `out` is the calibration
  /// JSON path.
  using AfterCalibration = std::function<std::function<void()>(const Calibration& calibration,
                                                               const std::filesystem::path& out)>;
  AfterCalibration after_calibration;
};

/// The source of a catalog run (its data need not exist; ingest::RequireRunData checks).
RunSource CatalogRunSource(const ingest::RunSpec& spec);

/// The source of a plain folder of snapshots (`--folder`): ConfigError for a missing flag,
/// DataError when the folder does not exist. `format` "" = "xjtu".
RunSource FolderRunSource(const std::filesystem::path& folder, const std::string& format,
                          const std::string& bearing, double rpm, double load_n,
                          const std::string& fault);

/// Resolves the run, calibrates, runs `after_calibration` if set, writes the JSON (atomically)
/// and the report, prints a summary to stdout. Returns the calibration.
Calibration RunCalibrateJob(const CalibrateJob& job);

struct GenerateJob {
  std::filesystem::path from;
  std::filesystem::path out_dir;
  std::uint64_t seed = 1;
  int threads = 2;
  bool quiet = false;
  std::string command_line;
};

/// Loads the calibration, writes the twin run and its report, prints the comparison.
TrendComparison RunGenerateJob(const GenerateJob& job);

}  // namespace bt::calibrate
