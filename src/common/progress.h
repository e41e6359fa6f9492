// Progress messages for long steps. They go to stderr so that stdout stays machine-readable.
#pragma once

#include <string>

namespace bt {

class Progress {
 public:
  explicit Progress(bool quiet = false) : quiet_(quiet) {}
  /// One line, e.g. "calibrate: read 120/339 snapshots".
  void Report(const std::string& message) const;
  /// "stage: done/total" with a percentage, throttled to about 10 lines per stage.
  void Step(const std::string& stage, long done, long total) const;
  bool quiet() const { return quiet_; }

 private:
  bool quiet_;
};

}  // namespace bt
