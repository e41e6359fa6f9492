#include "fleet/calibrate_fleet.h"

#include <cstdlib>
#include <string>
#include <vector>

#include "common/provenance.h"
#include "fleet/manifest.h"

namespace bt::fleet {
namespace {

namespace fs = std::filesystem;

// The row's own flags of the single-run command.
std::vector<std::string> RowArgs(const Row& row) {
  if (!row.Cell("dataset").empty()) return {"--dataset", row.Cell("dataset"), row.Cell("run")};
  std::vector<std::string> a = {"--folder", row.Cell("folder"), "--bearing", row.Cell("bearing"),
                                "--rpm",    row.Cell("rpm")};
  for (const char* c : {"format", "load_n", "fault"})
    if (!row.Cell(c).empty()) {
      a.push_back(std::string(c) == "load_n" ? "--load" : std::string("--") + c);
      a.push_back(row.Cell(c));
    }
  return a;
}

// Every option of `base` that shapes a calibration, as the flags that set it.
std::vector<std::string> OptionArgs(const calibrate::CalibrateJob& base) {
  std::vector<std::string> a = {"--seed",
                                std::to_string(base.seed),
                                "--law",
                                base.options.indicator_fit.law == fit::DegradationLaw::kGebraeel
                                    ? "gebraeel"
                                    : "seed-exponential",
                                "--max-rows",
                                std::to_string(base.options.trend.max_rows),
                                "--max-snapshots",
                                std::to_string(base.options.trend.max_snapshots)};
  if (!base.options.channel.empty()) a.insert(a.end(), {"--channel", base.options.channel});
  if (base.synthetic_snapshot_length > 0)
    a.insert(a.end(),
             {"--synthetic-snapshot-length", std::to_string(base.synthetic_snapshot_length)});
  if (!base.synthetic_if_missing) a.push_back("--no-synthetic");
  return a;
}

}  // namespace

int RunCalibrateManifest(const CalibrateFleet& f) {
  ManifestCommand c;
  c.manifest = f.manifest;
  c.manifest_options.datasets = {"xjtu", "femto", "ims"};
  c.manifest_options.data_root = f.base.data_root;
  c.fleet = f.fleet;
  c.job.tool = "calibrate";
  c.job.options_key = JoinArgs(OptionArgs(f.base));
  c.job.headline_columns = {"synthetic",
                            "snapshots",
                            "channel",
                            "fpt_time_s",
                            "indicator_rate_per_s",
                            "indicator_r_squared",
                            "defect_rate_per_s",
                            "defect_r_squared",
                            "final_defect_width_m"};
  const fs::path out_dir = f.fleet.out_dir;
  c.job.run = [base = f.base, out_dir](const Row& row, const fs::path& dir) {
    calibrate::CalibrateJob j = base;
    j.dataset.clear();
    j.run_id.clear();
    j.folder.clear();
    if (!row.Cell("dataset").empty()) {
      j.dataset = row.Cell("dataset");
      j.run_id = row.Cell("run");
    } else {
      j.folder = row.Cell("folder");
      j.format = row.Cell("format");
      j.bearing = row.Cell("bearing");
      j.rpm = std::strtod(row.Cell("rpm").c_str(), nullptr);
      j.load_n =
          row.Cell("load_n").empty() ? 0.0 : std::strtod(row.Cell("load_n").c_str(), nullptr);
      if (!row.Cell("fault").empty()) j.fault = row.Cell("fault");
    }
    j.out = dir / "calibration.json";
    j.report_dir = dir / "report";
    j.quiet = true;
    j.print_summary = false;
    // The JSON names the single-run command that writes the same files, whatever the layout.
    std::vector<std::string> args = {"calibrate"};
    for (auto&& v : {RowArgs(row), OptionArgs(base)}) args.insert(args.end(), v.begin(), v.end());
    if (base.data_root) args.insert(args.end(), {"--data-root", base.data_root->string()});
    args.insert(args.end(), {"--out", (out_dir / row.id / "calibration.json").string(), "--report",
                             (out_dir / row.id / "report").string(), "--quiet"});
    j.command_line = JoinArgs(args);
    const calibrate::Calibration cal = calibrate::RunCalibrateJob(j);
    const double last_s = cal.trend.snapshots.empty() ? 0.0 : cal.trend.snapshots.back().time_s;
    return nlohmann::json{{"synthetic", cal.run.synthetic},
                          {"snapshots", cal.trend.snapshots.size()},
                          {"channel", cal.indicator_channel},
                          {"fpt_time_s", cal.fpt_time_s},
                          {"indicator_rate_per_s", cal.indicator_law.rate_per_s},
                          {"indicator_r_squared", cal.indicator_law.r_squared},
                          {"defect_rate_per_s", cal.defect_law.rate_per_s},
                          {"defect_r_squared", cal.defect_r_squared},
                          {"final_defect_width_m", calibrate::DefectWidthAt(cal, last_s)}};
  };
  return RunManifestCommand(c);
}

}  // namespace bt::fleet
