// Shared main() wrapper of the CLIs: parses flags with CLI11 and maps every exception class
// onto its documented exit code (docs/errors.md). Apps stay thin: parse, call, report.
#pragma once

#include <malloc.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <string>

#include "common/error.h"
#include "common/provenance.h"

namespace bt::app {

/// Streaming a long run allocates and frees one large snapshot buffer after another. glibc's
/// dynamic mmap threshold then moves those buffers onto the heap, where fragmentation makes the
/// peak memory grow with the number of snapshots (48 MiB at 113 snapshots, 100 MiB at 339).
/// A fixed threshold keeps them in mmap, so peak memory stays flat (docs/performance.md).
inline void KeepLargeBuffersOutOfHeap() { mallopt(M_MMAP_THRESHOLD, 64 * 1024); }

/// `--version`: "<tool> (bearingtwin) <version>, git <commit>", the same two values that every
/// exported result records as provenance (docs/provenance.md).
inline void AddVersionFlag(CLI::App& app, const char* argv0) {
  const std::string tool = std::filesystem::path(argv0).filename().string();
  app.set_version_flag("--version",
                       tool + " (bearingtwin) " + bt::ToolVersion() + ", git " + bt::GitCommit(),
                       "Print the version and git commit, then exit");
}

/// Runs `body` and turns exceptions into an error line on stderr and a non-zero exit code.
inline int RunMain(const char* tool, const std::function<void()>& body) {
  try {
    body();
    return 0;
  } catch (const bt::Error& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return static_cast<int>(e.exit_code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", tool, e.what());
    return static_cast<int>(bt::ExitCode::kInternal);
  }
}

}  // namespace bt::app

/// Adds --version, parses argv with CLI11; returns from main with exit code 2 on a usage error,
/// 0 on --help or --version.
#define BT_CLI_PARSE(app, argc, argv)                            \
  bt::app::AddVersionFlag((app), (argv)[0]);                     \
  try {                                                          \
    (app).parse((argc), (argv));                                 \
  } catch (const CLI::ParseError& e) {                           \
    int rc = (app).exit(e);                                      \
    return rc == 0 ? 0 : static_cast<int>(bt::ExitCode::kUsage); \
  }
