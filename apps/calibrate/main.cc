// calibrate: fit the degradation law to a run-to-failure run and map it through the twin.
#include <CLI/CLI.hpp>

#include "calibrate/jobs.h"
#include "common/app_main.h"
#include "common/error.h"
#include "common/fleet_flags.h"
#include "common/provenance.h"
#include "common/run_flags.h"
#include "fleet/calibrate_fleet.h"
#include "update/close_loop.h"

int main(int argc, char** argv) {
  bt::calibrate::CalibrateJob job;
  std::string law = "seed-exponential";
  CLI::App app{"Calibrate the bearing twin on a run-to-failure run (docs/calibration.md)"};
  const bt::app::RunFlags run_flags(app, job, "xjtu 2_5");
  app.add_option("--fault", job.fault, "Failed element when the catalog does not say")
      ->check(CLI::IsMember({"outer", "inner", "ball", "cage"}));
  app.add_option("--channel", job.options.channel,
                 "Health-indicator channel (default: the one that rises most)");
  app.add_option("--law", law, "Degradation law")
      ->check(CLI::IsMember({"seed-exponential", "gebraeel"}));
  app.add_option("--out", job.out, "Calibration JSON (default results/<dataset>_<run>.json)");
  app.add_option("--report", job.report_dir, "Folder for the Markdown/SVG report");
  app.add_option("--seed", job.seed, "Seed of the twin noise");
  app.add_flag(
      "--no-synthetic", [&](std::int64_t) { job.synthetic_if_missing = false; },
      "Fail when the data are absent instead of showing the job on twin-generated data");
  app.add_option("--synthetic-snapshot-length", job.synthetic_snapshot_length,
                 "Samples per synthetic snapshot (default: the dataset's)")
      ->check(CLI::Range(256L, 1L << 22));
  app.add_option("--max-rows", job.options.trend.max_rows,
                 "Refuse snapshot files with more rows (docs/reliability.md)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-snapshots", job.options.trend.max_snapshots,
                 "Refuse run folders with more snapshot files")
      ->check(CLI::PositiveNumber);
  bool close_loop = false;
  bt::update::CloseLoopOptions loop;
  app.add_flag("--close-loop", close_loop,
               "Then run update on the last snapshot against the calibrated twin (docs/update.md)");
  app.add_option("--close-loop-json", loop.json_out,
                 "Update JSON (default <out stem>.update.json)");
  app.add_option("--close-loop-report", loop.report_dir, "Folder for the update report");
  app.add_flag("--quiet", job.quiet, "No progress on stderr");
  bt::fleet::CalibrateFleet fleet;
  app.add_option("--manifest", fleet.manifest, "CSV of runs, one calibration each (docs/fleet.md)")
      ->excludes("--dataset")
      ->excludes("--folder")
      ->excludes("--out")
      ->excludes("--report")
      ->excludes("--close-loop");
  app.add_option("--out-dir", fleet.fleet.out_dir,
                 "Output folder of a --manifest run: DIR/<id>/, summaries")
      ->needs("--manifest");
  bt::app::AddFleetFlags(app, fleet.fleet);
  bt::app::DescribeSingleRunJobs(app, "Twin-map sizes simulated");
  BT_CLI_PARSE(app, argc, argv);
  bt::app::KeepLargeBuffersOutOfHeap();
  run_flags.Apply();
  if (law == "gebraeel") {
    job.options.indicator_fit.law = bt::fit::DegradationLaw::kGebraeel;
    job.options.defect_fit.law = bt::fit::DegradationLaw::kGebraeel;
  }
  job.command_line = bt::JoinCommandLine(argc, argv);
  if (close_loop) {
    loop.update.seed = job.seed;
    loop.quiet = job.quiet;
    job.after_calibration = bt::update::CloseLoopStage(loop);
  } else if (!loop.json_out.empty() || !loop.report_dir.empty()) {
    return bt::app::RunMain("calibrate", [] {
      throw bt::ConfigError("--close-loop-json and --close-loop-report need --close-loop");
    });
  }
  job.options.twin_map.jobs = bt::app::ThreadsOfOneRun(fleet.fleet, !fleet.manifest.empty());
  if (!fleet.manifest.empty()) {
    fleet.base = job;
    fleet.fleet.quiet = job.quiet;
    fleet.fleet.command_line = job.command_line;
    return bt::app::RunFleetMain("calibrate",
                                 [&] { return bt::fleet::RunCalibrateManifest(fleet); });
  }
  return bt::app::RunMain("calibrate", [&] { bt::calibrate::RunCalibrateJob(job); });
}
