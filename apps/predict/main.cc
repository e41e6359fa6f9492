// predict: remaining useful life of a run from its degradation law (docs/prognosis.md).
#include <CLI/CLI.hpp>

#include "common/app_main.h"
#include "common/provenance.h"
#include "prognosis/jobs.h"

int main(int argc, char** argv) {
  bt::prognosis::PredictJob job;
  std::vector<std::string> dataset;
  std::string data_root;
  CLI::App app{
      "Predict the remaining useful life of a run at its last snapshot (docs/prognosis.md)"};
  app.add_option("--dataset", dataset, "Catalog run: NAME RUN, e.g. --dataset femto 1_3")
      ->expected(2);
  app.add_option("--data-root", data_root,
                 "Dataset root (default: ../shared/datasets, else $BEARINGTWIN_DATA)");
  app.add_option("--folder", job.folder, "A plain folder of snapshots instead of a catalog run");
  app.add_option("--format", job.format, "Snapshot format for --folder")
      ->check(CLI::IsMember({"xjtu", "femto", "ims"}));
  app.add_option("--bearing", job.bearing, "Catalog bearing id for --folder (e.g. uer204)");
  app.add_option("--rpm", job.rpm, "Shaft speed for --folder [rpm]")->check(CLI::PositiveNumber);
  app.add_option("--load", job.load_n, "Radial load for --folder [N]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--threshold-g", job.threshold_g,
                 "Failure amplitude [g] (default: the catalog's rule, FEMTO 20 g)")
      ->check(CLI::PositiveNumber);
  app.add_option("--channel", job.options.channel,
                 "Health-indicator channel (default: the one that rises most)");
  app.add_option("--prior", job.priors,
                 "calibrate JSON of another run, as a fleet prior (repeatable)");
  app.add_option("--json", job.json_out, "Prediction JSON");
  app.add_option("--report", job.report_dir, "Folder for the Markdown/SVG report");
  app.add_flag("--quiet", job.quiet, "No progress on stderr");
  BT_CLI_PARSE(app, argc, argv);
  bt::app::KeepLargeBuffersOutOfHeap();
  if (!dataset.empty()) {
    job.dataset = dataset[0];
    job.run_id = dataset[1];
  }
  if (!data_root.empty()) job.data_root = data_root;
  job.command_line = bt::JoinCommandLine(argc, argv);
  return bt::app::RunMain("predict", [&] { bt::prognosis::RunPredictJob(job); });
}
