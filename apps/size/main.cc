// size: the defect width of one measured record, through the structure-identified twin.
#include <CLI/CLI.hpp>

#include "calibrate/size.h"
#include "common/app_main.h"
#include "common/fleet_flags.h"
#include "common/provenance.h"
#include "fleet/record_fleet.h"

int main(int argc, char** argv) {
  bt::calibrate::SizeJob job;
  std::vector<std::string> dataset;
  std::string data_root;
  double load = -1;
  CLI::App app{"Estimate a defect width from one record through the twin (docs/size.md)"};
  app.add_option("--dataset", dataset, "Catalog record: NAME RECORD, e.g. --dataset cwru 234")
      ->expected(2);
  app.add_option("--data-root", data_root,
                 "Dataset root (default: ../shared/datasets, else $BEARINGTWIN_DATA)");
  app.add_option("--file", job.file, "A record file instead of a catalog record");
  app.add_option("--format", job.format, "Format of --file")
      ->check(CLI::IsMember({"cwru", "xjtu", "femto", "ims", "paderborn"}));
  app.add_option("--bearing", job.bearing, "Catalog bearing id for --file (e.g. 6205)");
  app.add_option("--rpm", job.rpm, "Shaft speed [rpm] (default: the file's own, CWRU)")
      ->check(CLI::PositiveNumber);
  app.add_option("--load", load,
                 "Radial load on the bearing [N] (default: the record's, else assumed)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--fault", job.fault, "Faulty element (default: the catalog's)")
      ->check(CLI::IsMember({"outer", "inner", "ball"}));
  app.add_option("--channel", job.channel,
                 "Channel to size (default: the catalog's, else the first)");
  app.add_option("--json", job.json_out, "Write the result JSON here");
  app.add_option("--report", job.report_dir,
                 "Write report.md, report.html and the plot into this folder");
  app.add_option("--seed", job.options.seed, "Seed of the twin noise and the bootstrap");
  app.add_flag("--quiet", job.quiet, "No progress on stderr");
  bt::fleet::SizeFleet fleet;
  app.add_option("--manifest", fleet.manifest, "CSV of records, one size run each (docs/fleet.md)")
      ->excludes("--dataset")
      ->excludes("--file")
      ->excludes("--json")
      ->excludes("--report");
  app.add_option("--out-dir", fleet.fleet.out_dir,
                 "Output folder of a --manifest run: DIR/<id>/, summaries")
      ->needs("--manifest");
  bt::app::AddFleetFlags(app, fleet.fleet);
  bt::app::DescribeSingleRunJobs(app, "Twin runs of the size grid");
  BT_CLI_PARSE(app, argc, argv);
  if (!dataset.empty()) {
    job.dataset = dataset[0];
    job.record_id = dataset[1];
  }
  if (!data_root.empty()) job.data_root = data_root;
  if (load >= 0) job.load_n = load;
  job.command_line = bt::JoinCommandLine(argc, argv);
  job.options.jobs = bt::app::ThreadsOfOneRun(fleet.fleet, !fleet.manifest.empty());
  if (!fleet.manifest.empty()) {
    fleet.base = job;
    fleet.fleet.quiet = job.quiet;
    fleet.fleet.command_line = job.command_line;
    return bt::app::RunFleetMain("size", [&] { return bt::fleet::RunSizeManifest(fleet); });
  }
  return bt::app::RunMain("size", [&] { bt::calibrate::RunSizeJob(job); });
}
