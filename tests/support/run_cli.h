// Runs one of the built CLIs with a shell command line and returns its exit code and its
// combined stdout + stderr. The binaries are found in $BT_BIN_DIR (set by ctest), else in the
// build tree.
#pragma once

#include <cstdlib>
#include <string>

#include "support/cli_run.h"

namespace bt::test_support {

struct CliResult {
  int code = -1;
  std::string out;
};

/// `args` starts with the tool name, e.g. "size --dataset cwru 234"; `prefix` goes before the
/// tool (e.g. "mpirun -np 3").
inline CliResult Exec(const std::string& args, const std::string& prefix = "") {
  const char* bin = std::getenv("BT_BIN_DIR");
  const std::string cmd = prefix + (prefix.empty() ? "" : " ") +
                          std::string(bin ? bin : BT_BINARY_DIR "/bin") + "/" + args;
  const CommandResult run = RunCommand(cmd, /*with_stderr=*/true);
  return {run.exit_code, run.out};
}

}  // namespace bt::test_support
