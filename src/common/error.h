// Error classes shared by every module.
//
// Two kinds of failure are kept apart (docs/errors.md):
//  * BT_DEMAND(cond): a broken internal invariant, i.e. a bug in bearingtwin. It aborts.
//  * bt::Error and its subclasses: bad input or a failed solve, which the caller can handle.
//    Every CLI maps each class onto its own exit code, so scripts can tell them apart.
#pragma once

#include <stdexcept>
#include <string>

namespace bt {

/// Exit codes of every bearingtwin CLI.
enum class ExitCode : int {
  kOk = 0,
  kInternal = 1,  ///< A bug, or an exception we did not expect.
  kUsage = 2,     ///< Bad flags or options (ConfigError, CLI11 parse errors).
  kData = 3,      ///< Bad or missing input data (DataError).
  kSolver = 4,    ///< A fit or integration that could not give a usable answer.
  kIo = 5,        ///< Output could not be written.
};

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
  virtual ExitCode exit_code() const { return ExitCode::kInternal; }
};

/// The input data are wrong or missing. The message names the file, and the line or
/// variable where that makes sense.
class DataError : public Error {
 public:
  explicit DataError(const std::string& what) : Error(what) {}
  ExitCode exit_code() const override { return ExitCode::kData; }
};

/// An option or parameter is out of range. The message names the field, its value and the rule.
class ConfigError : public Error {
 public:
  explicit ConfigError(const std::string& what) : Error(what) {}
  ExitCode exit_code() const override { return ExitCode::kUsage; }
};

/// A solver could not produce a usable result.
class SolverError : public Error {
 public:
  explicit SolverError(const std::string& what) : Error(what) {}
  ExitCode exit_code() const override { return ExitCode::kSolver; }
};

/// An output file could not be written.
class IoError : public Error {
 public:
  explicit IoError(const std::string& what) : Error(what) {}
  ExitCode exit_code() const override { return ExitCode::kIo; }
};

[[noreturn]] void DemandFailed(const char* condition, const char* file, int line);

}  // namespace bt

#define BT_DEMAND(condition)                                              \
  do {                                                                    \
    if (!(condition)) ::bt::DemandFailed(#condition, __FILE__, __LINE__); \
  } while (0)
