// The flags every fleet-capable CLI shares (docs/fleet.md), and a main() wrapper for bodies
// that return their own exit code (a fleet run exits non-zero when a row failed).
#pragma once

#include <CLI/CLI.hpp>

#include <algorithm>
#include <functional>
#include <string>

#include "common/app_main.h"
#include "common/parallel.h"
#include "fleet/fleet.h"

namespace bt::app {

/// --jobs and --force; the command adds its own source flag (--manifest, --grid) and out folder.
inline void AddFleetFlags(CLI::App& app, bt::fleet::FleetOptions& options) {
  app.add_option("--jobs", options.jobs,
                 "Rows run at once (default: every core; under mpirun: docs/fleet.md)")
      ->check(CLI::Range(1, 4096));
  app.add_flag("--force", options.force, "Redo rows whose outputs are up to date");
}

/// For a command whose single run also has parallel work: --jobs then sets its threads, and
/// with --manifest the rows at once, each row's own work sharing out the rest of the cores.
inline void DescribeSingleRunJobs(CLI::App& app, const std::string& single_run_work) {
  app.get_option("--jobs")->description(
      single_run_work +
      " at once (default: every core; the output does not change); with "
      "--manifest: rows at once (docs/fleet.md)");
}

/// The threads of one run's own work. A single run (`manifest` false) gets --jobs (0: every
/// core). A manifest row, with `options.jobs` rows at once, gets the cores that the rows leave,
/// at least one (each row of the default run is on one thread; --jobs 1 gives the one row
/// every core). The outputs do not depend on it.
inline int ThreadsOfOneRun(const bt::fleet::FleetOptions& options, bool manifest) {
  if (!manifest) return options.jobs;
  return std::max(1, bt::ResolveJobs(0) / bt::ResolveJobs(options.jobs));
}

/// RunMain for a body that returns the exit code.
inline int RunFleetMain(const char* tool, const std::function<int()>& body) {
  int rc = 0;
  const int error = RunMain(tool, [&] { rc = body(); });
  return error != 0 ? error : rc;
}

}  // namespace bt::app
