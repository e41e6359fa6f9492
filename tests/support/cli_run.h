// Runs a shell command and captures its stdout (and stderr with `with_stderr`) and exit code.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace bt::test_support {

struct CommandResult {
  int exit_code = -1;  ///< -1 when the command could not start or did not exit normally.
  std::string out;
};

inline CommandResult RunCommand(const std::string& command, bool with_stderr = true) {
  CommandResult r;
  FILE* p = popen((command + (with_stderr ? " 2>&1" : " 2>/dev/null")).c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace bt::test_support
