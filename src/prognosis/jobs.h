// The `predict` command as a library call, so that the app only parses flags.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/feature_trend.h"
#include "common/provenance.h"
#include "prognosis/prognosis.h"

namespace bt::prognosis {

struct PredictJob {
  // Either a catalog run...
  std::string dataset;  ///< "xjtu", "femto", "ims"; "" with `folder`.
  std::string run_id;
  std::optional<std::filesystem::path> data_root;
  // ...or a plain folder of snapshots.
  std::filesystem::path folder;
  std::string format;   ///< "xjtu" | "femto" | "ims".
  std::string bearing;  ///< Catalog bearing id.
  double rpm = 0;
  double load_n = 0;
  /// Failure amplitude [g]; 0 = the catalog's rule (FEMTO: 20 g). Required otherwise.
  double threshold_g = 0;
  std::vector<std::filesystem::path> priors;  ///< calibrate JSON files of other runs.
  std::filesystem::path json_out;             ///< "" = no JSON.
  std::filesystem::path report_dir;           ///< "" = no report.
  bool quiet = false;
  std::string command_line;
  PredictOptions options;  ///< threshold_g is set from the job.
};

/// The fleet from calibrate JSON files (DataError naming the file).
std::vector<FleetRun> LoadFleet(const std::vector<std::filesystem::path>& files);

/// The run's source as the job names it (catalog or folder); DataError/ConfigError naming it.
calibrate::RunSource ResolvePredictRun(const PredictJob& job, double* catalog_threshold_g);

/// The prediction document (docs/prognosis.md §5).
nlohmann::json PredictionToJson(const Prediction& p, const calibrate::RunSource& run,
                                const Provenance& provenance);

/// report.md and prediction.svg, written atomically into `dir`.
void WritePredictionReport(const Prediction& p, const calibrate::RunSource& run,
                           const std::filesystem::path& dir);

/// Resolves the run, reads it, predicts, then writes the JSON and the report (nothing is
/// written when any step fails) and prints a summary to stdout.
Prediction RunPredictJob(const PredictJob& job);

}  // namespace bt::prognosis
