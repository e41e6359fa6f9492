#include "fleet/record_fleet.h"

#include <cstdlib>
#include <string>
#include <vector>

#include "common/provenance.h"
#include "common/validate.h"
#include "fleet/manifest.h"

namespace bt::fleet {
namespace {

namespace fs = std::filesystem;

// The record a row names, as the single-run command's flags.
std::vector<std::string> RecordArgs(const Row& row) {
  if (!row.Cell("dataset").empty()) return {"--dataset", row.Cell("dataset"), row.Cell("run")};
  std::vector<std::string> a = {"--file", row.Cell("folder")};
  for (const char* c : {"format", "bearing", "rpm", "load_n", "fault"}) {
    if (row.Cell(c).empty()) continue;
    a.push_back(std::string(c) == "load_n" ? "--load" : std::string("--") + c);
    a.push_back(row.Cell(c));
  }
  return a;
}

double NumberCell(const Row& row, const char* column) {
  return row.Cell(column).empty() ? 0.0 : std::strtod(row.Cell(column).c_str(), nullptr);
}

// The fields both record jobs share, set from a row (the manifest reader has checked them).
template <class Job>
void SetRecord(const Row& row, Job* j) {
  j->dataset = row.Cell("dataset");
  j->record_id = row.Cell("run");
  j->file = row.Cell("folder");
  j->format = row.Cell("format");
  j->bearing = row.Cell("bearing");
  j->rpm = NumberCell(row, "rpm");
  if (!row.Cell("fault").empty()) j->fault = row.Cell("fault");
}

std::vector<std::string> Concat(std::initializer_list<std::vector<std::string>> parts) {
  std::vector<std::string> all;
  for (const auto& p : parts) all.insert(all.end(), p.begin(), p.end());
  return all;
}

ManifestCommand RecordCommand(const fs::path& manifest, const FleetOptions& fleet,
                              const std::optional<fs::path>& data_root, const char* tool) {
  ManifestCommand c;
  c.manifest = manifest;
  c.manifest_options.datasets = {"cwru", "paderborn"};  // The seeded-fault record sets.
  c.manifest_options.data_root = data_root;
  c.manifest_options.folder_is_directory = false;  // A folder row names one record file.
  c.fleet = fleet;
  c.job.tool = tool;
  return c;
}

std::vector<std::string> DataRootArgs(const std::optional<fs::path>& root) {
  if (!root) return {};
  return {"--data-root", root->string()};
}

}  // namespace

int RunSizeManifest(const SizeFleet& f) {
  ManifestCommand c = RecordCommand(f.manifest, f.fleet, f.base.data_root, "size");
  std::vector<std::string> options = {"--seed", std::to_string(f.base.options.seed)};
  if (!f.base.channel.empty()) options.insert(options.end(), {"--channel", f.base.channel});
  c.job.options_key = JoinArgs(options);
  c.job.headline_columns = {"fault", "defect_width_mm", "lower95_mm", "upper95_mm"};
  const fs::path out_dir = f.fleet.out_dir;
  c.job.run = [base = f.base, options, out_dir](const Row& row, const fs::path& dir) {
    calibrate::SizeJob j = base;
    SetRecord(row, &j);
    j.load_n.reset();
    if (!row.Cell("load_n").empty()) j.load_n = NumberCell(row, "load_n");
    j.json_out = dir / "size.json";
    j.quiet = true;
    j.print_summary = false;
    // The JSON names the single-run command that writes the same file, whatever the layout.
    j.command_line =
        JoinArgs(Concat({{"size"},
                         RecordArgs(row),
                         options,
                         DataRootArgs(base.data_root),
                         {"--json", (out_dir / row.id / "size.json").string(), "--quiet"}}));
    const calibrate::SizeResult r = calibrate::RunSizeJob(j);
    return nlohmann::json{{"fault", r.fault},
                          {"defect_width_mm", r.defect_width_m * 1e3},
                          {"lower95_mm", r.lower95_m * 1e3},
                          {"upper95_mm", r.upper95_m * 1e3}};
  };
  return RunManifestCommand(c);
}

int RunUpdateManifest(const UpdateFleet& f) {
  ManifestCommand c = RecordCommand(f.manifest, f.fleet, f.base.data_root, "update");
  const update::UpdateOptions& o = f.base.options;
  std::vector<std::string> options = {"--seed",
                                      std::to_string(o.seed),
                                      "--twin-seconds",
                                      FormatValue(o.twin_duration_s),
                                      "--max-steps",
                                      std::to_string(o.max_steps),
                                      "--twin-replicates",
                                      std::to_string(o.twin_replicates),
                                      "--bootstrap",
                                      std::to_string(o.bootstrap_replicates)};
  if (f.base.resonator_hz > 0)
    options.insert(options.end(), {"--resonator-hz", FormatValue(f.base.resonator_hz)});
  if (!f.base.channel.empty()) options.insert(options.end(), {"--channel", f.base.channel});
  c.job.options_key = JoinArgs(options);
  c.job.headline_columns = {"verdict", "added", "fault_frequency_error_before_pct",
                            "fault_frequency_error_after_pct"};
  const fs::path out_dir = f.fleet.out_dir;
  c.job.run = [base = f.base, options, out_dir](const Row& row, const fs::path& dir) {
    update::UpdateJob j = base;
    SetRecord(row, &j);
    j.load_n = NumberCell(row, "load_n");
    j.holdout_files.clear();
    j.holdout_rpm.clear();
    j.holdout_records.clear();
    j.json_out = dir / "update.json";
    j.report_dir = dir / "report";
    j.quiet = true;
    j.print_table = false;
    j.command_line =
        JoinArgs(Concat({{"update"},
                         RecordArgs(row),
                         options,
                         DataRootArgs(base.data_root),
                         {"--json", (out_dir / row.id / "update.json").string(), "--report",
                          (out_dir / row.id / "report").string(), "--quiet"}}));
    const nlohmann::json report = update::RunUpdateJob(j);
    const nlohmann::json& first = report.at("records").at(0);
    return nlohmann::json{
        {"verdict", report.at("verdict")},
        {"added", report.at("added").dump()},
        {"fault_frequency_error_before_pct", first.at("fault_frequency_error_before_pct")},
        {"fault_frequency_error_after_pct", first.at("fault_frequency_error_after_pct")}};
  };
  return RunManifestCommand(c);
}

}  // namespace bt::fleet
