// predict: remaining useful life of a run from its degradation law (docs/prognosis.md).
#include <CLI/CLI.hpp>

#include "common/app_main.h"
#include "common/provenance.h"
#include "common/run_flags.h"
#include "prognosis/jobs.h"

int main(int argc, char** argv) {
  bt::prognosis::PredictJob job;
  CLI::App app{
      "Predict the remaining useful life of a run at its last snapshot (docs/prognosis.md)"};
  const bt::app::RunFlags run_flags(app, job, "femto 1_3");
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
  run_flags.Apply();
  job.command_line = bt::JoinCommandLine(argc, argv);
  return bt::app::RunMain("predict", [&] { bt::prognosis::RunPredictJob(job); });
}
