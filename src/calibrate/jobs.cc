#include "calibrate/jobs.h"

#include <cstdio>
#include <iostream>

#include "calibrate/calibration_json.h"
#include "calibrate/generate.h"
#include "calibrate/report.h"
#include "common/data_root.h"
#include "common/error.h"
#include "common/temp_dir.h"
#include "ingest/catalog.h"

namespace bt::calibrate {
namespace {

namespace fs = std::filesystem;

std::string F(double v, int digits = 4) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// A stand-in for a catalog run whose files are absent, shaped like it: same bearing,
// condition, failed element, rate, snapshot count and interval.
SyntheticRun SyntheticLike(const ingest::RunSpec& spec, const CalibrateJob& job) {
  SyntheticRun s;
  s.bearing_id = spec.bearing.id;
  s.shaft_speed_hz = spec.condition.shaft_speed_hz;
  s.radial_load_n = spec.condition.radial_load_n;
  s.fault = spec.failed_element == ingest::FaultType::kUnknown ? ingest::FaultType::kOuterRace
                                                               : spec.failed_element;
  s.format = spec.format == ingest::Format::kFemto ? ingest::Format::kFemto : ingest::Format::kXjtu;
  s.sample_rate_hz = spec.sample_rate_hz;
  s.snapshot_length =
      job.synthetic_snapshot_length > 0 ? job.synthetic_snapshot_length : spec.snapshot_length;
  s.num_snapshots = spec.expected_snapshots > 0 ? spec.expected_snapshots : 200;
  s.interval_s = spec.snapshot_interval_s > 0 ? spec.snapshot_interval_s : 60;
  const double life = s.interval_s * (s.num_snapshots - 1);
  // Healthy for the first 45% of the life, then exponential growth from 0.15 mm to about 1 mm
  // at the end (inside the twin map's one-to-one range for a race spall).
  s.onset_s = 0.45 * life;
  s.initial_width_m = 0.15e-3;
  s.rate_per_s = std::log(1.0e-3 / s.initial_width_m) / (life - s.onset_s);
  s.max_width_m = 1.2e-3;
  s.noise_std_g = 0.5;
  s.seed = job.seed + 1000;
  return s;
}

}  // namespace

RunSource CatalogRunSource(const ingest::RunSpec& spec) {
  RunSource run;
  run.dataset = spec.dataset;
  run.run_id = spec.run_id;
  run.format = spec.format;
  run.folder = spec.folder;
  run.bearing = spec.bearing;
  run.condition = spec.condition;
  run.fault = spec.failed_element;
  run.sample_rate_hz = 0;
  return run;
}

RunSource FolderRunSource(const fs::path& folder, const std::string& format,
                          const std::string& bearing, double rpm, double load_n,
                          const std::string& fault) {
  if (folder.empty()) throw ConfigError("give --dataset NAME RUN or --folder DIR");
  if (bearing.empty()) throw ConfigError("--folder needs --bearing (one of the catalog ids)");
  if (!(rpm > 0)) throw ConfigError("--folder needs --rpm > 0");
  RunSource run;
  run.dataset = "folder";
  run.run_id = folder.filename().empty() ? folder.parent_path().filename().string()
                                         : folder.filename().string();
  run.format = ingest::ParseFormat(format.empty() ? "xjtu" : format);
  run.folder = folder;
  run.bearing = ingest::CatalogBearing(bearing);
  run.condition.shaft_speed_hz = rpm / 60.0;
  run.condition.radial_load_n = load_n;
  run.fault = ingest::ParseFaultType(fault);
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw DataError("'" + folder.string() + "': no such folder");
  return run;
}

Calibration RunCalibrateJob(const CalibrateJob& job) {
  const Progress progress(job.quiet);
  RunSource run;
  std::optional<TempDir> synthetic_dir;
  fs::path default_out;
  if (!job.dataset.empty()) {
    const auto root = ResolveDataRoot(job.data_root);
    const ingest::RunSpec spec =
        ingest::ResolveRun(job.dataset, job.run_id, root ? *root : fs::path("."));
    default_out = fs::path("results") / (spec.dataset + "_" + spec.run_id + ".json");
    run = CatalogRunSource(spec);
    std::error_code ec;
    if (!root || !fs::is_directory(spec.folder, ec)) {
      const std::string help = ingest::MissingDataHelp(spec.dataset);
      if (!job.synthetic_if_missing || spec.format == ingest::Format::kIms) {
        ingest::RequireRunData(spec);  // Throws the DataError that says what is missing.
        throw DataError("data root not found. " + DataRootHelp() + "\n" + help);
      }
      std::fprintf(stderr,
                   "calibrate: the measured data for %s %s are not here.\n%s\n"
                   "calibrate: SHOWING THE JOB ON A RUN THAT THE TWIN GENERATES INSTEAD (marked "
                   "\"synthetic\": true in the output). Pass --data-root DIR to use real data.\n",
                   spec.dataset.c_str(), spec.run_id.c_str(), help.c_str());
      synthetic_dir.emplace("bearingtwin-synthetic-" + spec.dataset + "_" + spec.run_id);
      const SyntheticRun s = SyntheticLike(spec, job);
      progress.Report("calibrate: writing " + std::to_string(s.num_snapshots) +
                      " synthetic snapshots of " + std::to_string(s.snapshot_length) + " samples");
      const RunSource syn = WriteSyntheticRun(s, synthetic_dir->path(), 2, progress);
      run.folder = syn.folder;
      run.format = syn.format;
      run.fault = syn.fault;
      run.synthetic = true;
      run.notes = syn.notes;
      run.notes.insert(run.notes.begin(),
                       "SYNTHETIC: the measured files were not found; this calibration is of a run "
                       "generated by the twin in the shape of " +
                           spec.dataset + " " + spec.run_id);
    }
    if (run.fault == ingest::FaultType::kUnknown) {
      run.fault = ingest::ParseFaultType(job.fault);
      run.notes.push_back(std::string("the catalog does not name the failed element; assumed '") +
                          job.fault + "' (--fault)");
    }
  } else {
    run = FolderRunSource(job.folder, job.format, job.bearing, job.rpm, job.load_n, job.fault);
    default_out = fs::path("results") / ("folder_" + run.run_id + ".json");
  }
  const fs::path out = job.out.empty() ? default_out : job.out;

  CalibrateOptions options = job.options;
  options.seed = job.seed;
  Calibration c = Calibrate(run, options, progress);
  c.provenance.command_line = job.command_line;
  if (run.synthetic)  // The inputs were temporary: name them by their file, not the temp path.
    for (auto& in : c.provenance.inputs)
      in.path = "synthetic/" + fs::path(in.path).filename().string();
  std::function<void()> write_after;
  if (job.after_calibration) write_after = job.after_calibration(c, out);
  // Everything is computed before the first byte is written; each file lands atomically.
  if (!job.report_dir.empty()) WriteCalibrationReport(c, job.report_dir);
  if (run.synthetic) c.run.folder = "synthetic (removed after the run)";
  SaveCalibration(c, out);
  if (write_after) write_after();
  if (!job.print_summary) return c;

  const auto* c1 = c.defect_law.FindParameter("c1");
  const auto* a1 = c.indicator_law.FindParameter("c1");
  std::cout << "calibrate: " << c.run.dataset << " " << c.run.run_id
            << (c.run.synthetic ? " (SYNTHETIC)" : "") << ", " << c.trend.snapshots.size()
            << " snapshots, indicator RMS '" << c.indicator_channel << "'\n"
            << "  FPT: snapshot " << c.trend.snapshots[c.fpt.index].index << " at "
            << F(c.fpt_time_s / 60) << " min\n"
            << "  RMS law   A(t) = " << F(c.indicator_law.amplitude) << " m/s^2 * exp("
            << F(c.indicator_law.rate_per_s) << " /s * t), c1 95% [" << F(a1 ? a1->ci95_low : NAN)
            << ", " << F(a1 ? a1->ci95_high : NAN) << "], R^2 " << F(c.indicator_law.r_squared)
            << "\n"
            << "  defect law d(t) = " << F(c.defect_law.amplitude * 1e3) << " mm * exp("
            << F(c.defect_law.rate_per_s) << " /s * t), c1 95% [" << F(c1 ? c1->ci95_low : NAN)
            << ", " << F(c1 ? c1->ci95_high : NAN) << "], R^2 " << F(c.defect_law.r_squared) << "\n"
            << "  wrote " << out.string()
            << (job.report_dir.empty() ? "" : " and " + (job.report_dir / "report.md").string())
            << "\n";
  return c;
}

TrendComparison RunGenerateJob(const GenerateJob& job) {
  const Calibration c = LoadCalibration(job.from);
  GenerateOptions o;
  o.out_dir = job.out_dir;
  o.seed = job.seed;
  o.threads = job.threads;
  const TrendComparison cmp = Generate(c, o, Progress(job.quiet), job.command_line);
  std::cout << "generate: wrote " << cmp.time_s.size() << " twin snapshots to "
            << job.out_dir.string() << "\n"
            << "  RMS trend error " << F(cmp.rms_mean_abs_error_pct)
            << " % (from the FPT: " << F(cmp.rms_degradation_error_pct)
            << " %), kurtosis mean abs error " << F(cmp.kurtosis_mean_abs_error) << " (twin "
            << F(cmp.kurtosis_twin_mean) << ", measured " << F(cmp.kurtosis_measured_mean) << ")\n";
  return cmp;
}

}  // namespace bt::calibrate
