// generate: full-life twin data from a calibrated curve.
#include <CLI/CLI.hpp>

#include "calibrate/jobs.h"
#include "common/app_main.h"
#include "common/provenance.h"

int main(int argc, char** argv) {
  bt::calibrate::GenerateJob job;
  CLI::App app{"Generate full-life twin data from a calibration JSON (docs/calibration.md)"};
  app.add_option("--from", job.from, "Calibration JSON written by calibrate")->required()->check(CLI::ExistingFile);
  app.add_option("--out", job.out_dir, "Output folder for the snapshots and the report")->required();
  app.add_option("--seed", job.seed, "Seed of the twin noise");
  app.add_option("--threads", job.threads, "Worker threads")->check(CLI::Range(1, 64));
  app.add_flag("--quiet", job.quiet, "No progress on stderr");
  BT_CLI_PARSE(app, argc, argv);
  bt::app::KeepLargeBuffersOutOfHeap();
  job.command_line = bt::JoinCommandLine(argc, argv);
  return bt::app::RunMain("generate", [&] { bt::calibrate::RunGenerateJob(job); });
}
