// Shared main() wrapper of the CLIs: parses flags with CLI11 and maps every exception class
// onto its documented exit code (docs/errors.md). Apps stay thin: parse, call, report.
#pragma once

#include <CLI/CLI.hpp>
#include <malloc.h>

#include <cstdio>
#include <exception>
#include <functional>

#include "common/error.h"

namespace bt::app {

/// Streaming a long run allocates and frees one large snapshot buffer after another. glibc's
/// dynamic mmap threshold then moves those buffers onto the heap, where fragmentation makes the
/// peak memory grow with the number of snapshots (48 MiB at 113 snapshots, 100 MiB at 339).
/// A fixed threshold keeps them in mmap, so peak memory stays flat (docs/performance.md).
inline void KeepLargeBuffersOutOfHeap() { mallopt(M_MMAP_THRESHOLD, 64 * 1024); }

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

/// Parses argv with CLI11; returns from main with exit code 2 on a usage error, 0 on --help.
#define BT_CLI_PARSE(app, argc, argv)                                           \
  try {                                                                          \
    (app).parse((argc), (argv));                                                 \
  } catch (const CLI::ParseError& e) {                                           \
    int rc = (app).exit(e);                                                      \
    return rc == 0 ? 0 : static_cast<int>(bt::ExitCode::kUsage);                \
  }
