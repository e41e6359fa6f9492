// The flags that name a run-to-failure run, shared by calibrate and predict: a catalog run
// (--dataset NAME RUN, --data-root) or a plain folder of snapshots (--folder, --format,
// --bearing, --rpm, --load). Job is any job with those fields (CalibrateJob, PredictJob).
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace bt::app {

template <class Job>
class RunFlags {
 public:
  /// Adds the flags to `app`; `example_run` is shown in the --dataset help, e.g. "xjtu 2_5".
  RunFlags(CLI::App& app, Job& job, const std::string& example_run) : job_(job) {
    app.add_option("--dataset", dataset_, "Catalog run: NAME RUN, e.g. --dataset " + example_run)
        ->expected(2);
    app.add_option("--data-root", data_root_,
                   "Dataset root (default: ../shared/datasets, else $BEARINGTWIN_DATA)");
    app.add_option("--folder", job.folder, "A plain folder of snapshots instead of a catalog run");
    app.add_option("--format", job.format, "Snapshot format for --folder")
        ->check(CLI::IsMember({"xjtu", "femto", "ims"}));
    app.add_option("--bearing", job.bearing, "Catalog bearing id for --folder (e.g. uer204)");
    app.add_option("--rpm", job.rpm, "Shaft speed for --folder [rpm]")->check(CLI::PositiveNumber);
    app.add_option("--load", job.load_n, "Radial load for --folder [N]")
        ->check(CLI::NonNegativeNumber);
  }

  /// After parsing: the catalog run and the data root into the job.
  void Apply() const {
    if (dataset_.size() == 2) {
      job_.dataset = dataset_[0];
      job_.run_id = dataset_[1];
    }
    if (!data_root_.empty()) job_.data_root = data_root_;
  }

 private:
  Job& job_;
  std::vector<std::string> dataset_;
  std::string data_root_;
};

}  // namespace bt::app
