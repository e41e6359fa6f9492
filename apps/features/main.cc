// features: time statistics and envelope fault-band peaks per snapshot (or record) and channel.
#include <CLI/CLI.hpp>

#include <iostream>
#include <sstream>

#include "common/app_main.h"
#include "signal/features_job.h"

int main(int argc, char** argv) {
  bt::signal::FeaturesJob job;
  std::vector<std::string> dataset;
  std::string data_root;
  CLI::App app{"Condition-monitoring features of a record, a file or a run (docs/signal.md)"};
  app.add_option("--dataset", dataset, "Catalog record or run: NAME ID, e.g. --dataset cwru 130")
      ->expected(2);
  app.add_option("--data-root", data_root,
                 "Dataset root (default: ../shared/datasets, else $BEARINGTWIN_DATA)");
  app.add_option("--file", job.file, "One file instead of a catalog entry");
  app.add_option("--format", job.format, "Format of --file (default: guessed)")
      ->check(CLI::IsMember({"xjtu", "femto", "cwru", "ims", "paderborn"}));
  app.add_option("--bearing", job.bearing, "Catalog bearing of --file, for the fault lines");
  app.add_option("--rpm", job.rpm, "Shaft speed of --file when the file has none [rpm]")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-rows", job.max_rows, "Refuse files with more rows (docs/reliability.md)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-snapshots", job.max_snapshots,
                 "Refuse run folders with more snapshot files")
      ->check(CLI::PositiveNumber);
  app.add_flag("--json", job.json, "Print a JSON array of objects instead of a table");
  BT_CLI_PARSE(app, argc, argv);
  if (!dataset.empty()) {
    job.dataset = dataset[0];
    job.record_id = dataset[1];
  }
  if (!data_root.empty()) job.data_root = data_root;
  return bt::app::RunMain("features", [&] {
    std::ostringstream out;  // Nothing reaches stdout unless every row was computed.
    bt::signal::RunFeaturesJob(job, out);
    std::cout << out.str();
  });
}
