// Reading measured recordings: one Reader per dataset format (docs/data.md).
//
// Every reader shares one CSV adapter and one matio adapter (internal/), so the formats differ
// only in layout facts: column names, separators, sample rates, file naming and time stamps.
// Failures are DataErrors that name the file and the 1-based line and column (CSV) or the
// variable (.mat).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ingest/recording.h"

namespace bt::ingest {

enum class Format { kXjtu, kFemto, kCwru, kIms, kPaderborn };

/// "xjtu", "femto", "cwru", "ims", "paderborn".
const char* FormatName(Format format);
/// Inverse of FormatName; throws ConfigError listing the accepted names.
Format ParseFormat(const std::string& name);

struct ReadOptions {
  double sample_rate_hz = 0;          ///< 0 = the format's/catalog's rate; else override.
  std::string channel;                ///< "" = all channels; else only this one.
  std::size_t max_rows = 50'000'000;  ///< Refuse absurd inputs with a clear error.
  /// ForEachSnapshot refuses run folders with more snapshot files (largest real run: 4448).
  std::size_t max_snapshots = 100'000;
  void Validate() const;  ///< Throws ConfigError naming the bad field.
};

/// One snapshot file of a run-to-failure run.
struct SnapshotRef {
  std::filesystem::path path;
  long index = 0;     ///< The snapshot number in the file name (IMS: 1-based position).
  double time_s = 0;  ///< Start of the snapshot relative to the first snapshot of the run.
};

/// Channels: XJTU and FEMTO "horizontal", "vertical"; CWRU "DE", "FE", "BA" (those present);
/// IMS "ch1".."ch4" or "ch1".."ch8"; Paderborn "vibration_1", "phase_current_1",
/// "phase_current_2". Units: "g" for accelerations; Paderborn units are copied from the file.
///
/// Recording::time_s of a file read on its own: XJTU 60·(n−1) for n.csv (run-relative already);
/// FEMTO the time of day of its first row in seconds since midnight; IMS, CWRU, Paderborn 0.
/// ListRun and ForEachSnapshot give run-relative times (first snapshot at 0).
class Reader {
 public:
  virtual ~Reader() = default;
  virtual Format format() const = 0;
  /// Snapshot files of one run folder in time order. DataError naming the folder if none,
  /// or if two files carry the same snapshot number ("5.csv" and "05.csv").
  /// The default lists the folder's *.mat files in name order with time_s = 0.
  virtual std::vector<SnapshotRef> ListRun(const std::filesystem::path& dir) const;
  virtual Recording Read(const std::filesystem::path& file,
                         const ReadOptions& options = {}) const = 0;
};

std::unique_ptr<Reader> MakeReader(Format format);

Recording ReadRecording(const std::filesystem::path& file, Format format,
                        const ReadOptions& options = {});

/// Tells the format from the file name and, when that is ambiguous, its first line or its
/// variable names. DataError if it cannot tell.
Format GuessFormat(const std::filesystem::path& file);

/// Reads the snapshots of a run folder one at a time, in time order, so memory stays flat for
/// long runs. Each Recording's time_s is the run-relative SnapshotRef::time_s.
void ForEachSnapshot(const std::filesystem::path& folder, Format format, const ReadOptions& options,
                     const std::function<void(const SnapshotRef&, Recording&&)>& visit);

}  // namespace bt::ingest
