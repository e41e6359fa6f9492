#include "update/job.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "common/atomic_file.h"
#include "common/data_root.h"
#include "common/error.h"
#include "ingest/catalog.h"
#include "ingest/read_recording.h"
#include "update/report.h"

namespace bt::update {
namespace {

MeasuredInput FromDataset(const UpdateJob& job, const std::string& dataset, const std::string& id,
                          Provenance* prov) {
  const auto root = ResolveDataRoot(job.data_root);
  if (!root) throw DataError("no data root: " + DataRootHelp());
  const ingest::RecordSpec spec = ingest::ResolveRecord(dataset, id, *root);
  ingest::RequireRecordData(spec);
  ingest::ReadOptions ro;
  ro.channel = job.channel.empty() ? spec.channel : job.channel;
  MeasuredInput in;
  in.recording = ingest::ReadRecording(spec.file, spec.format, ro);
  if (in.recording.bearing.num_balls <= 0) in.recording.bearing = spec.bearing;
  std::string speed_from = "file";
  if (!(in.recording.condition.shaft_speed_hz > 0)) {
    in.recording.condition = spec.condition;
    speed_from = "catalog";
  }
  in.condition_source = "speed: " + speed_from + "; load: " +
                        (in.recording.condition.radial_load_n > 0 ? speed_from : "twin default");
  in.channel = ro.channel;
  in.fault = spec.fault;
  in.label = dataset + "/" + id;
  prov->inputs.push_back(
      {std::filesystem::relative(spec.file, *root).string(), Sha256File(spec.file)});
  return in;
}

// The catalog's condition of a file that is a known record of the format's dataset (the
// file's stem is its id, e.g. 131.mat); nullopt otherwise.
std::optional<ingest::OperatingCondition> CatalogCondition(const UpdateJob& job,
                                                           ingest::Format format,
                                                           const std::string& file) {
  const std::string dataset = ingest::FormatName(format);
  const std::vector<std::string> known = ingest::CatalogDatasets();
  if (std::find(known.begin(), known.end(), dataset) == known.end()) return std::nullopt;
  try {
    const auto root = ResolveDataRoot(job.data_root);
    const ingest::RecordSpec spec = ingest::ResolveRecord(
        dataset, std::filesystem::path(file).stem().string(), root.value_or("."));
    if (spec.condition.shaft_speed_hz > 0) return spec.condition;
  } catch (const Error&) {
    // Not a record of the catalog (or a dataset of runs, not records).
  }
  return std::nullopt;
}

// A record file with its condition (docs/update.md §4). The fit file: --rpm/--load when given,
// else the file's own, else the catalog's. A held-out file (holdout_index >= 0): the file's
// own, else the catalog's, else --holdout-rpm; --load only where neither carries a load.
MeasuredInput FromFile(const UpdateJob& job, const std::string& file, int holdout_index,
                       Provenance* prov) {
  const bool held_out = holdout_index >= 0;
  const ingest::Format format =
      job.format.empty() ? ingest::GuessFormat(file) : ingest::ParseFormat(job.format);
  ingest::ReadOptions ro;
  ro.channel = job.channel;
  MeasuredInput in;
  in.recording = ingest::ReadRecording(file, format, ro);
  if (in.recording.channels.empty()) throw DataError(file + ": no channels");
  if (!job.bearing.empty()) in.recording.bearing = ingest::CatalogBearing(job.bearing);
  if (in.recording.bearing.num_balls <= 0)
    throw ConfigError(file + " carries no bearing geometry; give --bearing");
  ingest::OperatingCondition& cond = in.recording.condition;
  std::string speed_from = "file", load_from = "file";
  if (!held_out && job.rpm > 0) {
    cond.shaft_speed_hz = job.rpm / 60.0;
    speed_from = "--rpm";
  }
  if (!held_out && job.load_n > 0) {
    cond.radial_load_n = job.load_n;
    load_from = "--load";
  }
  const auto catalog = CatalogCondition(job, format, file);
  if (!(cond.shaft_speed_hz > 0) && catalog) {
    cond.shaft_speed_hz = catalog->shaft_speed_hz;
    speed_from = "catalog";
  }
  if (!(cond.radial_load_n > 0) && catalog && catalog->radial_load_n > 0) {
    cond.radial_load_n = catalog->radial_load_n;
    load_from = "catalog";
  }
  const double rpm_flag =
      held_out && static_cast<std::size_t>(holdout_index) < job.holdout_rpm.size()
          ? job.holdout_rpm[static_cast<std::size_t>(holdout_index)]
          : 0.0;
  if (rpm_flag > 0) {
    if (cond.shaft_speed_hz > 0 &&
        std::abs(60.0 * cond.shaft_speed_hz - rpm_flag) > 0.01 * rpm_flag) {
      std::ostringstream os;
      os << file << ": the record runs at " << 60.0 * cond.shaft_speed_hz << " rpm (" << speed_from
         << ") but --holdout-rpm gives " << rpm_flag;
      throw ConfigError(os.str());
    }
    if (!(cond.shaft_speed_hz > 0)) {
      cond.shaft_speed_hz = rpm_flag / 60.0;
      speed_from = "--holdout-rpm";
    }
  }
  if (held_out && !(cond.radial_load_n > 0) && job.load_n > 0) {
    cond.radial_load_n = job.load_n;
    load_from = "--load";
  }
  if (!(cond.shaft_speed_hz > 0)) {
    throw ConfigError(held_out ? file +
                                     " carries no shaft speed and is not a catalog record; give "
                                     "--holdout-rpm R (one per --holdout file)"
                               : file + " carries no shaft speed; give --rpm");
  }
  if (!(cond.radial_load_n > 0)) load_from = "twin default";
  in.condition_source = "speed: " + speed_from + "; load: " + load_from;
  in.channel = job.channel.empty() ? in.recording.channels.front().name : job.channel;
  in.fault = ingest::ParseFaultType(job.fault);
  if (in.fault == ingest::FaultType::kUnknown && in.recording.fault != ingest::FaultType::kUnknown)
    in.fault = in.recording.fault;
  in.label = std::filesystem::path(file).filename().string();
  prov->inputs.push_back({file, Sha256File(file)});
  return in;
}

}  // namespace

void UpdateJob::Validate() const {
  if (file.empty() && dataset.empty())
    throw ConfigError("give --file FILE or --dataset DATASET ID");
  if (!file.empty() && !dataset.empty())
    throw ConfigError("UpdateJob: give either a file or a catalog record, not both");
  if (!holdout_rpm.empty() && holdout_rpm.size() != holdout_files.size()) {
    throw ConfigError(
        "--holdout-rpm takes one speed per --holdout file: " + std::to_string(holdout_rpm.size()) +
        " speeds for " + std::to_string(holdout_files.size()) + " files");
  }
  options.Validate();
}

UpdateStage RunUpdateStage(const UpdateProblem& problem, const UpdateOptions& options,
                           const Provenance& provenance, const std::filesystem::path& json_out,
                           const std::filesystem::path& report_dir, const std::string& title,
                           const Progress& progress, bool print_table) {
  UpdateStage stage;
  stage.result = RunUpdate(problem, options, progress);
  if (print_table) std::printf("%s%s", title.c_str(), MarkdownTable(stage.result).c_str());
  std::string text;
  if (!json_out.empty()) text = ToJson(stage.result, provenance).dump(2) + "\n";
  stage.write = [json_out, report_dir, text, result = stage.result]() {
    if (!json_out.empty()) WriteFileAtomic(json_out, text);
    if (!report_dir.empty()) WriteReportDir(result, report_dir);
  };
  return stage;
}

UpdateProblem ResolveUpdateProblem(const UpdateJob& job, Provenance* prov) {
  job.Validate();
  std::vector<MeasuredInput> fit, hold;
  if (!job.file.empty()) {
    fit.push_back(FromFile(job, job.file, -1, prov));
  } else {
    fit.push_back(FromDataset(job, job.dataset, job.record_id, prov));
  }
  for (std::size_t i = 0; i < job.holdout_files.size(); ++i)
    hold.push_back(FromFile(job, job.holdout_files[i], static_cast<int>(i), prov));
  for (const auto& [dataset, id] : job.holdout_records)
    hold.push_back(FromDataset(job, dataset, id, prov));
  return MakeProblem(fit, hold, job.resonator_hz);
}

nlohmann::json RunUpdateJob(const UpdateJob& job) {
  Provenance prov;
  prov.command_line = job.command_line;
  prov.seed = job.options.seed;
  const Progress progress(job.quiet);
  const UpdateProblem problem = ResolveUpdateProblem(job, &prov);
  progress.Report("update: " + problem.holdout_description);
  UpdateStage stage = RunUpdateStage(problem, job.options, prov, job.json_out, job.report_dir, "",
                                     progress, job.print_table);
  stage.write();
  return ToJson(stage.result, prov);
}

}  // namespace bt::update
