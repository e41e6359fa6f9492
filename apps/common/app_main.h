// Shared main() wrapper of the CLIs: parses flags with CLI11 and maps every exception class
// onto its documented exit code (docs/errors.md). Apps stay thin: parse, call, report.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <functional>

#include "common/error.h"

namespace bt::app {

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
