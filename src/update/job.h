// The `update` command as a library call, so that apps/update only parses flags
// (docs/update.md §4), and the run-then-write stage that `calibrate --close-loop` shares.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/progress.h"
#include "common/provenance.h"
#include "update/update.h"

namespace bt::update {

struct UpdateJob {
  // The fit record: either a catalog record...
  std::string dataset;    ///< e.g. "cwru"; "" with `file`.
  std::string record_id;  ///< e.g. "130".
  // ...or a file with its declared condition.
  std::string file;
  std::string format;             ///< "" = guessed from the file.
  std::string bearing;            ///< Catalog bearing id; "" = the file's own.
  double rpm = 0;                 ///< Declared speed of `file` [rpm]; 0 = the file's own.
  double load_n = 0;              ///< Declared radial load of `file`; 0 = the file's own.
  std::string fault = "unknown";  ///< outer|inner|ball|none; unknown = the record's label.
  std::string channel;            ///< "" = the catalog's channel or the file's first.
  // Held-out records: files (same format and bearing) and catalog records. Each held-out file
  // runs at its own speed and load (docs/update.md §4): the file's own (CWRU X###RPM), else the
  // catalog's when the file is a known record, else holdout_rpm (one per file, 0 = none).
  std::vector<std::string> holdout_files;
  std::vector<double> holdout_rpm;
  std::vector<std::pair<std::string, std::string>> holdout_records;  ///< (dataset, id).
  double resonator_hz = 0;  ///< Declared resonator frequency; 0 = the twin's.
  std::optional<std::filesystem::path> data_root;
  // Outputs.
  std::filesystem::path json_out;    ///< "" = no JSON.
  std::filesystem::path report_dir;  ///< "" = no report.
  bool quiet = false;
  bool print_table = true;   ///< The Markdown table on stdout (off in fleet runs).
  std::string command_line;  ///< Recorded in the provenance.
  UpdateOptions options;
  /// ConfigError when neither or both of dataset and file are given, when holdout_rpm is
  /// given but not one per held-out file, or for bad options.
  void Validate() const;
};

/// The update problem of a job: reads the records and resolves each one's condition; records
/// every input's checksum in *provenance. DataError/ConfigError naming the file whose speed
/// cannot be known.
UpdateProblem ResolveUpdateProblem(const UpdateJob& job, Provenance* provenance);

/// Resolves the inputs, runs the update, prints its Markdown table to stdout and writes the
/// JSON and report atomically (nothing is written when anything fails). Returns the JSON
/// document (update/report.h ToJson) that json_out receives, so that the Python module returns
/// exactly what the CLI writes.
nlohmann::json RunUpdateJob(const UpdateJob& job);

struct UpdateStage {
  UpdateResult result;
  /// Writes the JSON and the report (atomically each); nothing before it is called.
  std::function<void()> write;
};

/// Runs the update on a problem and prints `title` and its Markdown table to stdout. The
/// writer writes the JSON (with `provenance`; json_out "" = none) and the report folder
/// (report_dir "" = none), so that a caller writes only after every computation succeeded.
UpdateStage RunUpdateStage(const UpdateProblem& problem, const UpdateOptions& options,
                           const Provenance& provenance, const std::filesystem::path& json_out,
                           const std::filesystem::path& report_dir, const std::string& title,
                           const Progress& progress, bool print_table = true);

}  // namespace bt::update
