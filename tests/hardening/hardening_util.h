// Shared helpers of the hardening tests: scratch folders, raw file writes, running a CLI of
// BT_BIN_DIR with its exit code and output, and listing what a run left behind.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/fresh_dir.h"

extern char** environ;

namespace bt::hardening {

namespace fs = std::filesystem;

/// A fresh folder under the temp folder, named after the test, removed at the end.
class TempDir : public test_support::TempDir {
 public:
  TempDir() : test_support::TempDir("bt_hardening_") {}
};

inline void WriteBytes(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every regular file under `dir`, relative to it. Files may vanish while it lists them (a
/// writer renaming its temporary file), so nothing here touches a file after listing it:
/// lexically_relative instead of fs::relative, which resolves the path and throws if it is gone.
inline std::set<std::string> FilesUnder(const fs::path& dir) {
  std::set<std::string> out;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return out;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    std::error_code type_ec;
    if (it->is_regular_file(type_ec)) out.insert(it->path().lexically_relative(dir).string());
  }
  return out;
}

/// The CLI `name` in BT_BIN_DIR, or "" when it is not built (yet).
inline fs::path CliPath(const std::string& name) {
  const char* dir = std::getenv("BT_BIN_DIR");
  const fs::path p = fs::path(dir ? dir : BT_BINARY_DIR "/bin") / name;
  return ::access(p.c_str(), X_OK) == 0 ? p : fs::path();
}

struct CliResult {
  int exit_code = -1;  ///< -1 if the process did not exit normally (signal).
  int signal = 0;
  std::string out, err;
};

/// Starts `argv` (argv[0] a path) with stdout and stderr sent to files beside `scratch`.
/// Returns the pid; the caller waits or kills.
inline pid_t SpawnCli(const std::vector<std::string>& argv, const fs::path& out_file,
                      const fs::path& err_file) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

inline CliResult WaitCli(pid_t pid, const fs::path& out_file, const fs::path& err_file) {
  CliResult r;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = ReadBytes(out_file);
  r.err = ReadBytes(err_file);
  return r;
}

/// Runs a CLI to completion. Its stdout/stderr go through files in `log_dir` (not the folder
/// whose contents a test checks).
inline CliResult RunCli(const std::vector<std::string>& argv, const fs::path& log_dir) {
  fs::create_directories(log_dir);
  const fs::path out = log_dir / "stdout.txt", err = log_dir / "stderr.txt";
  const pid_t pid = SpawnCli(argv, out, err);
  if (pid < 0) return {};
  return WaitCli(pid, out, err);
}

/// True if `help` (a CLI's --help text) lists `flag`.
inline bool HelpHasFlag(const fs::path& cli, const std::string& flag, const fs::path& log_dir) {
  const CliResult r = RunCli({cli.string(), "--help"}, log_dir);
  return r.out.find(flag) != std::string::npos;
}

}  // namespace bt::hardening
