// Fleet runs: one job per row (a manifest line, a grid combination), spread over a thread pool
// or over MPI ranks, each row's files written into DIR/<id>/, with a summary of every row and
// resumption of rows already done (docs/fleet.md).
//
// The runner knows nothing of calibration or simulation: a RowJob says how one row is done.
// Results never depend on the process layout: a row's outputs depend only on the row and the
// options, and the summary lists rows in their input order.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/error.h"

namespace bt::fleet {

/// One unit of work.
struct Row {
  std::string id;                            ///< The output folder name DIR/<id>/.
  std::string where;                         ///< "runs.csv:4": named in every message.
  std::map<std::string, std::string> cells;  ///< Column → text; absent and "" are the same.
  std::string error;                         ///< Non-empty: the row is invalid and not run.
  /// The cell's text, "" when absent.
  std::string Cell(const std::string& column) const;
};

/// The files a row reads, for the resume check: paths are recorded relative to `base` so that
/// ranks with the data in different places agree.
struct RowInputs {
  std::filesystem::path base;
  std::vector<std::filesystem::path> files;
};

/// How one row is done. `run` may be called concurrently from several threads and processes.
struct RowJob {
  std::string tool;  ///< "calibrate": the progress and summary prefix.
  /// Every option that shapes a row's outputs, as canonical text; a stamp with other options
  /// is out of date.
  std::string options_key;
  /// The row's input files (empty when it reads none); checksummed into the stamp.
  std::function<RowInputs(const Row&)> inputs;
  /// Writes the row's outputs into `dir` (an empty private folder) exactly as the single-run
  /// command writes them into DIR/<id>/, and returns the headline figures (a flat JSON object
  /// with the keys of `headline_columns`). Throws bt::Error when the row fails.
  std::function<nlohmann::json(const Row& row, const std::filesystem::path& dir)> run;
  std::vector<std::string> headline_columns;  ///< Columns of summary.csv after the status.
};

struct FleetOptions {
  std::filesystem::path out_dir;
  /// Rows run at once in this process; 0 = every core, or under mpirun 1 on a lone rank and
  /// none on rank 0 of several (it hands out and writes; ranks > 0 run one row at a time).
  int jobs = 0;
  bool force = false;  ///< Redo rows that are up to date.
  bool quiet = false;  ///< No progress on stderr.
  std::string command_line;
  std::filesystem::path source;  ///< The manifest or grid file, checksummed into the summary.
  void Validate() const;
};

enum class RowStatus { kOk, kSkipped, kFailed, kInvalid };
const char* RowStatusName(RowStatus status);

struct FleetSummary {
  bool coordinator = true;             ///< False on MPI ranks other than 0: they write nothing.
  std::vector<RowStatus> status;       ///< One per row, in row order.
  ExitCode exit_code = ExitCode::kOk;  ///< The first failed or invalid row's, else kOk.
};

/// Makes the rows; called on the coordinating process only (MPI rank 0, or the only process).
using RowSource = std::function<std::vector<Row>()>;

/// Runs every row that is not up to date, writes DIR/<id>/ per row (files atomically, the stamp
/// last), then DIR/summary.csv and DIR/summary.json. Under `mpirun` (OMPI_COMM_WORLD_SIZE set)
/// rank 0 hands rows out and writes everything; other ranks run rows and send their files back.
/// A failing row is recorded and the others go on. Throws for errors that stop the whole run
/// (bad options, unreadable source, unwritable DIR).
FleetSummary RunFleet(const RowSource& rows, const RowJob& job, const FleetOptions& options);

/// The stamp file written last into each finished row's folder.
inline constexpr const char* kStampFile = ".fleet-stamp.json";

/// Whether this process was started by mpirun (it then must use MPI to take part).
bool LaunchedByMpirun();

}  // namespace bt::fleet
