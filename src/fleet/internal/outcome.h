// What running one row gives back to the process that writes the outputs, and its wire form
// (CBOR) for MPI.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/provenance.h"
#include "fleet/fleet.h"

namespace bt::fleet::internal {

struct RowOutcome {
  std::size_t index = 0;  ///< Position in the row list.
  bool ok = false;
  std::string error;  ///< When !ok.
  int exit_code = 0;  ///< When !ok (docs/errors.md).
  nlohmann::json headline = nlohmann::json::object();
  std::vector<InputChecksum> inputs;                       ///< Paths relative to RowInputs::base.
  std::vector<std::pair<std::string, std::string>> files;  ///< Relative path, bytes.
  double seconds = 0;  ///< Wall time of the run (progress only).
};

std::string Serialize(const RowOutcome& outcome);
RowOutcome Deserialize(const std::string& bytes);

/// Checksums the inputs, runs the row in a private temporary folder and reads back what it
/// wrote. Never throws for a failing row: the error is in the outcome.
RowOutcome ExecuteRow(const Row& row, std::size_t index, const RowJob& job);

/// The inputs' checksums, relative to their base.
std::vector<InputChecksum> ChecksumInputs(const RowInputs& inputs);

/// A CSV cell: quoted (with "" for a quote) when it holds a comma, quote or line break.
std::string CsvCell(const std::string& s);

/// Runs `execute(i)` for the indices handed out by `next` on `threads` threads; outcomes are
/// collected for the owning thread, which takes them with Pop.
class LocalPool {
 public:
  LocalPool(int threads, std::function<std::optional<std::size_t>()> next,
            std::function<RowOutcome(std::size_t)> execute);
  ~LocalPool();
  LocalPool(const LocalPool&) = delete;
  LocalPool& operator=(const LocalPool&) = delete;
  /// A finished outcome, waiting up to `wait_ms`; nullopt when none came.
  std::optional<RowOutcome> Pop(int wait_ms);
  /// Stops handing out new rows (after an error); running rows finish.
  void Cancel();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// The coordinator's view of the remaining work: rows to hand out, in order.
class Dispenser {
 public:
  explicit Dispenser(std::vector<std::size_t> todo) : todo_(std::move(todo)) {}
  std::optional<std::size_t> Next();
  void Cancel();

 private:
  std::vector<std::size_t> todo_;
  std::size_t next_ = 0;
  bool cancelled_ = false;
  std::mutex mutex_;
};

}  // namespace bt::fleet::internal
