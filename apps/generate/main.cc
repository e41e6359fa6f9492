// generate: full-life twin data from a calibrated curve, or twin training sets from a grid.
#include <CLI/CLI.hpp>

#include "calibrate/jobs.h"
#include "common/app_main.h"
#include "common/fleet_flags.h"
#include "common/provenance.h"
#include "fleet/grid.h"

int main(int argc, char** argv) {
  bt::calibrate::GenerateJob job;
  bt::fleet::GridCommand grid;
  CLI::App app{
      "Generate full-life twin data from a calibration JSON (docs/calibration.md), or one twin "
      "record per combination of a grid (docs/fleet.md)"};
  auto* from = app.add_option("--from", job.from, "Calibration JSON written by calibrate")
                   ->check(CLI::ExistingFile);
  auto* grid_flag = app.add_option("--grid", grid.grid, "Grid JSON of axis values (docs/fleet.md)")
                        ->excludes(from);
  app.add_option("--out", job.out_dir,
                 "Output folder for the snapshots and the report, or the grid's records")
      ->required();
  app.add_option("--seed", job.seed, "Seed of the twin noise (--from)")->excludes(grid_flag);
  app.add_option("--threads", job.threads, "Worker threads (--from)")
      ->check(CLI::Range(1, 64))
      ->excludes(grid_flag);
  app.add_flag("--quiet", job.quiet, "No progress on stderr");
  bt::app::AddFleetFlags(app, grid.fleet);
  BT_CLI_PARSE(app, argc, argv);
  bt::app::KeepLargeBuffersOutOfHeap();
  job.command_line = bt::JoinCommandLine(argc, argv);
  if (!grid.grid.empty()) {
    grid.fleet.out_dir = job.out_dir;
    grid.fleet.quiet = job.quiet;
    grid.fleet.command_line = job.command_line;
    return bt::app::RunFleetMain("generate", [&] { return bt::fleet::RunGrid(grid); });
  }
  if (job.from.empty())
    return bt::app::RunMain("generate",
                            [] { throw bt::ConfigError("give --from FILE or --grid FILE"); });
  return bt::app::RunMain("generate", [&] { bt::calibrate::RunGenerateJob(job); });
}
