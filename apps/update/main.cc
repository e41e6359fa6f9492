// update: find the residual between a measured record and the twin, trace it to effects the
// twin lacks, add them and report the error before and after (docs/update.md).
//   update --file 130.mat --format cwru --bearing 6205 --rpm 1796 --fault outer [--holdout F...]
//   update --dataset cwru 130 --holdout-dataset cwru 131 [--json OUT] [--report DIR] [--seed K]
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/app_main.h"
#include "common/atomic_file.h"
#include "common/data_root.h"
#include "common/progress.h"
#include "common/provenance.h"
#include "ingest/catalog.h"
#include "ingest/read_recording.h"
#include "update/report.h"
#include "update/update.h"

namespace {

struct Flags {
  std::string file, format, bearing, fault = "unknown", channel, json_out, report_dir, data_root;
  std::vector<std::string> holdout_files, dataset, holdout_dataset;
  double rpm = 0, load_n = 0, resonator_hz = 0;
  bt::update::UpdateOptions options;
  bool quiet = false;
};

std::optional<std::filesystem::path> Root(const Flags& f) {
  return bt::ResolveDataRoot(f.data_root.empty() ? std::nullopt
                                                 : std::optional<std::filesystem::path>(f.data_root));
}

bt::update::MeasuredInput FromDataset(const Flags& f, const std::string& dataset,
                                      const std::string& id, bt::Provenance* prov) {
  const auto root = Root(f);
  if (!root) throw bt::DataError("no data root: " + bt::DataRootHelp());
  const bt::ingest::RecordSpec spec = bt::ingest::ResolveRecord(dataset, id, *root);
  bt::ingest::RequireRecordData(spec);
  bt::ingest::ReadOptions ro;
  ro.channel = f.channel.empty() ? spec.channel : f.channel;
  bt::update::MeasuredInput in;
  in.recording = bt::ingest::ReadRecording(spec.file, spec.format, ro);
  if (in.recording.bearing.num_balls <= 0) in.recording.bearing = spec.bearing;
  if (!(in.recording.condition.shaft_speed_hz > 0)) in.recording.condition = spec.condition;
  in.channel = ro.channel;
  in.fault = spec.fault;
  in.label = dataset + "/" + id;
  prov->inputs.push_back({std::filesystem::relative(spec.file, *root).string(),
                          bt::Sha256File(spec.file)});
  return in;
}

bt::update::MeasuredInput FromFile(const Flags& f, const std::string& file, bt::Provenance* prov) {
  const bt::ingest::Format format =
      f.format.empty() ? bt::ingest::GuessFormat(file) : bt::ingest::ParseFormat(f.format);
  bt::ingest::ReadOptions ro;
  ro.channel = f.channel;
  bt::update::MeasuredInput in;
  in.recording = bt::ingest::ReadRecording(file, format, ro);
  if (in.recording.channels.empty()) throw bt::DataError(file + ": no channels");
  if (!f.bearing.empty()) in.recording.bearing = bt::ingest::CatalogBearing(f.bearing);
  if (f.rpm > 0) in.recording.condition.shaft_speed_hz = f.rpm / 60.0;
  if (f.load_n > 0) in.recording.condition.radial_load_n = f.load_n;
  if (in.recording.bearing.num_balls <= 0)
    throw bt::ConfigError(file + " carries no bearing geometry; give --bearing");
  if (!(in.recording.condition.shaft_speed_hz > 0))
    throw bt::ConfigError(file + " carries no shaft speed; give --rpm");
  in.channel = f.channel.empty() ? in.recording.channels.front().name : f.channel;
  in.fault = bt::ingest::ParseFaultType(f.fault);
  if (in.fault == bt::ingest::FaultType::kUnknown && in.recording.fault != bt::ingest::FaultType::kUnknown)
    in.fault = in.recording.fault;
  in.label = std::filesystem::path(file).filename().string();
  prov->inputs.push_back({file, bt::Sha256File(file)});
  return in;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Close the loop: residual twin vs measured, effects, before/after errors"};
  Flags f;
  auto* file_opt = app.add_option("--file", f.file, "Measured record")->check(CLI::ExistingFile);
  app.add_option("--format", f.format, "xjtu|femto|cwru|ims|paderborn (default: guessed)");
  app.add_option("--bearing", f.bearing, "Catalog bearing id (6205, 6203, uer204, ...)");
  app.add_option("--rpm", f.rpm, "Declared shaft speed [rpm]")->check(CLI::PositiveNumber);
  app.add_option("--load", f.load_n, "Declared radial load [N]")->check(CLI::PositiveNumber);
  app.add_option("--fault", f.fault, "outer|inner|ball|none (default: the record's label)");
  app.add_option("--channel", f.channel, "Measured channel (default: the catalog's or the first)");
  app.add_option("--holdout", f.holdout_files, "Held-out record(s), same format and condition flags")
      ->check(CLI::ExistingFile);
  auto* ds_opt = app.add_option("--dataset", f.dataset, "Catalog record: DATASET ID (e.g. cwru 130)")
                     ->expected(2);
  app.add_option("--holdout-dataset", f.holdout_dataset,
                 "Held-out catalog record(s): DATASET ID [DATASET ID ...]")
      ->expected(2, 40);
  file_opt->excludes(ds_opt);
  app.add_option("--json", f.json_out, "Write the JSON report here");
  app.add_option("--report", f.report_dir, "Write report.md and SVG plots into this folder");
  app.add_option("--seed", f.options.seed, "Twin noise seed (common to every evaluation)");
  app.add_option("--twin-seconds", f.options.twin_duration_s, "Twin simulation length [s]")
      ->check(CLI::Range(0.2, 60.0));
  app.add_option("--max-steps", f.options.max_steps, "Effects added at most")->check(CLI::Range(0, 9));
  app.add_option("--twin-replicates", f.options.twin_replicates,
                 "Twin seeds averaged per evaluation (default 4)")
      ->check(CLI::Range(1, 64));
  app.add_option("--bootstrap", f.options.bootstrap_replicates,
                 "Bootstrap records for the intervals of an added effect (0: profile only; default 8)")
      ->check(CLI::Range(0, 1000));
  app.add_option("--resonator-hz", f.resonator_hz,
                 "Declared resonator frequency [Hz] (default: the twin's, 15 kHz)")
      ->check(CLI::PositiveNumber);
  app.add_option("--data-root", f.data_root, "Dataset root folder");
  app.add_flag("--quiet", f.quiet, "No progress on stderr");
  BT_CLI_PARSE(app, argc, argv);

  return bt::app::RunMain("update", [&] {
    if (f.file.empty() && f.dataset.empty()) throw bt::ConfigError("give --file FILE or --dataset DATASET ID");
    if (f.holdout_dataset.size() % 2 != 0)
      throw bt::ConfigError("--holdout-dataset takes pairs DATASET ID");
    f.options.Validate();
    bt::Provenance prov;
    prov.command_line = bt::JoinCommandLine(argc, argv);
    prov.seed = f.options.seed;
    const bt::Progress progress(f.quiet);
    std::vector<bt::update::MeasuredInput> fit, hold;
    if (!f.file.empty()) {
      fit.push_back(FromFile(f, f.file, &prov));
    } else {
      fit.push_back(FromDataset(f, f.dataset[0], f.dataset[1], &prov));
    }
    for (const auto& h : f.holdout_files) hold.push_back(FromFile(f, h, &prov));
    for (std::size_t i = 0; i + 1 < f.holdout_dataset.size(); i += 2)
      hold.push_back(FromDataset(f, f.holdout_dataset[i], f.holdout_dataset[i + 1], &prov));
    const bt::update::UpdateProblem problem = bt::update::MakeProblem(fit, hold, f.resonator_hz);
    progress.Report("update: " + problem.holdout_description);
    const bt::update::UpdateResult result = bt::update::RunUpdate(problem, f.options, progress);
    std::printf("%s", bt::update::MarkdownTable(result).c_str());
    if (!f.json_out.empty())
      bt::WriteFileAtomic(f.json_out, bt::update::ToJson(result, prov).dump(2) + "\n");
    if (!f.report_dir.empty()) bt::update::WriteReportDir(result, f.report_dir);
  });
}
