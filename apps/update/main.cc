// update: find the residual between a measured record and the twin, trace it to effects the
// twin lacks, add them and report the error before and after (docs/update.md).
//   update --file 130.mat --format cwru --bearing 6205 --rpm 1796 --fault outer [--holdout F...]
//   update --dataset cwru 130 --holdout-dataset cwru 131 [--json OUT] [--report DIR] [--seed K]
//          [--jobs N: twin simulations at once, default every core; the output is the same]
//   update --manifest records.csv --out-dir DIR [--jobs N]   (docs/fleet.md)
#include <string>
#include <vector>

#include "common/app_main.h"
#include "common/error.h"
#include "common/fleet_flags.h"
#include "common/provenance.h"
#include "fleet/record_fleet.h"
#include "update/job.h"

int main(int argc, char** argv) {
  CLI::App app{"Close the loop: residual twin vs measured, effects, before/after errors"};
  bt::update::UpdateJob f;
  std::vector<std::string> dataset, holdout_dataset;
  std::string data_root, json_out, report_dir;
  auto* file_opt = app.add_option("--file", f.file, "Measured record")->check(CLI::ExistingFile);
  app.add_option("--format", f.format, "xjtu|femto|cwru|ims|paderborn (default: guessed)");
  app.add_option("--bearing", f.bearing, "Catalog bearing id (6205, 6203, uer204, ...)");
  app.add_option("--rpm", f.rpm, "Declared shaft speed [rpm]")->check(CLI::PositiveNumber);
  app.add_option("--load", f.load_n, "Declared radial load [N]")->check(CLI::PositiveNumber);
  app.add_option("--fault", f.fault, "outer|inner|ball|none (default: the record's label)");
  app.add_option("--channel", f.channel, "Measured channel (default: the catalog's or the first)");
  app.add_option("--holdout", f.holdout_files,
                 "Held-out record(s), same format and bearing; each at its own speed (the "
                 "file's, else the catalog's, else --holdout-rpm)")
      ->check(CLI::ExistingFile);
  app.add_option("--holdout-rpm", f.holdout_rpm,
                 "Speed [rpm] of each --holdout file (one per file), for files that carry none")
      ->check(CLI::PositiveNumber);
  auto* ds_opt = app.add_option("--dataset", dataset, "Catalog record: DATASET ID (e.g. cwru 130)")
                     ->expected(2);
  app.add_option("--holdout-dataset", holdout_dataset,
                 "Held-out catalog record(s): DATASET ID [DATASET ID ...]")
      ->expected(2, 40);
  file_opt->excludes(ds_opt);
  app.add_option("--json", json_out, "Write the JSON report here");
  app.add_option("--report", report_dir, "Write report.md and SVG plots into this folder");
  app.add_option("--seed", f.options.seed, "Twin noise seed (common to every evaluation)");
  app.add_option("--twin-seconds", f.options.twin_duration_s, "Twin simulation length [s]")
      ->check(CLI::Range(0.2, 60.0));
  app.add_option("--max-steps", f.options.max_steps, "Effects added at most")
      ->check(CLI::Range(0, 9));
  app.add_option("--twin-replicates", f.options.twin_replicates,
                 "Twin seeds averaged per evaluation (default 4)")
      ->check(CLI::Range(1, 64));
  app.add_option(
         "--bootstrap", f.options.bootstrap_replicates,
         "Bootstrap records for the intervals of an added effect (0: profile only; default 8)")
      ->check(CLI::Range(0, 1000));
  app.add_option("--resonator-hz", f.resonator_hz,
                 "Declared resonator frequency [Hz] (default: the twin's, 15 kHz)")
      ->check(CLI::PositiveNumber);
  app.add_option("--data-root", data_root, "Dataset root folder");
  app.add_flag("--quiet", f.quiet, "No progress on stderr");
  bt::fleet::UpdateFleet fleet;
  app.add_option("--manifest", fleet.manifest,
                 "CSV of records, one update each, without held-out records (docs/fleet.md)")
      ->excludes("--dataset")
      ->excludes("--file")
      ->excludes("--holdout")
      ->excludes("--holdout-dataset")
      ->excludes("--holdout-rpm")
      ->excludes("--json")
      ->excludes("--report");
  app.add_option("--out-dir", fleet.fleet.out_dir,
                 "Output folder of a --manifest run: DIR/<id>/, summaries")
      ->needs("--manifest");
  bt::app::AddFleetFlags(app, fleet.fleet);
  bt::app::DescribeSingleRunJobs(app, "Twin simulations");
  BT_CLI_PARSE(app, argc, argv);
  if (!fleet.manifest.empty()) {
    if (!data_root.empty()) f.data_root = data_root;
    f.command_line = bt::JoinCommandLine(argc, argv);
    f.options.jobs = bt::app::ThreadsOfOneRun(fleet.fleet, /*manifest=*/true);
    fleet.base = f;
    fleet.fleet.quiet = f.quiet;
    fleet.fleet.command_line = f.command_line;
    return bt::app::RunFleetMain("update", [&] { return bt::fleet::RunUpdateManifest(fleet); });
  }

  return bt::app::RunMain("update", [&] {
    if (holdout_dataset.size() % 2 != 0)
      throw bt::ConfigError("--holdout-dataset takes pairs DATASET ID");
    if (dataset.size() == 2) {
      f.dataset = dataset[0];
      f.record_id = dataset[1];
    }
    for (std::size_t i = 0; i + 1 < holdout_dataset.size(); i += 2)
      f.holdout_records.emplace_back(holdout_dataset[i], holdout_dataset[i + 1]);
    if (!data_root.empty()) f.data_root = data_root;
    f.options.jobs = bt::app::ThreadsOfOneRun(fleet.fleet, /*manifest=*/false);
    f.json_out = json_out;
    f.report_dir = report_dir;
    f.command_line = bt::JoinCommandLine(argc, argv);
    bt::update::RunUpdateJob(f);
  });
}
