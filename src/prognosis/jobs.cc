#include "prognosis/jobs.h"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "calibrate/calibration_json.h"
#include "calibrate/jobs.h"
#include "common/atomic_file.h"
#include "common/data_root.h"
#include "common/error.h"
#include "common/progress.h"
#include "ingest/catalog.h"

namespace bt::prognosis {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string F(double v, int digits = 4) {
  if (!std::isfinite(v)) return "unbounded";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

json Matrix(const double m[2][2]) {
  return {{Num(m[0][0]), Num(m[0][1])}, {Num(m[1][0]), Num(m[1][1])}};
}

}  // namespace

std::vector<FleetRun> LoadFleet(const std::vector<fs::path>& files) {
  std::vector<FleetRun> fleet;
  for (const auto& f : files)
    fleet.push_back(FleetRunFromCalibration(calibrate::LoadCalibration(f), f.string()));
  return fleet;
}

calibrate::RunSource ResolvePredictRun(const PredictJob& job, double* catalog_threshold_g) {
  *catalog_threshold_g = 0;
  if (job.dataset.empty())
    return calibrate::FolderRunSource(job.folder, job.format, job.bearing, job.rpm, job.load_n,
                                      "outer");
  const auto root = ResolveDataRoot(job.data_root);
  if (!root)
    throw DataError("data root not found. " + DataRootHelp() + "\n" +
                    ingest::MissingDataHelp(job.dataset));
  const ingest::RunSpec spec = ingest::ResolveRun(job.dataset, job.run_id, *root);
  ingest::RequireRunData(spec);  // No synthetic stand-in: a prediction of made-up data is none.
  *catalog_threshold_g = spec.failure_threshold_g;
  return calibrate::CatalogRunSource(spec);
}

json PredictionToJson(const Prediction& p, const calibrate::RunSource& run,
                      const Provenance& provenance) {
  json inputs = json::array();
  for (const auto& in : provenance.inputs)
    inputs.push_back({{"path", in.path}, {"sha256", in.sha256}});
  json prior = nullptr;
  if (p.used_prior)
    prior = {{"sources", p.prior.sources},
             {"same_condition", p.prior.same_condition},
             {"mean", {Num(p.prior.mean[0]), Num(p.prior.mean[1])}},
             {"cov", Matrix(p.prior.cov)},
             {"log_noise_var", Num(p.prior.log_noise_var)},
             {"min_post_fpt_life_s", Num(p.prior.min_post_fpt_life_s)}};
  json life = nullptr;
  if (!p.life.sources.empty())
    life = {{"sources", p.life.sources},
            {"same_condition", p.life.same_condition},
            {"post_fpt_lives_s", p.life.lives_s},
            {"log_mean", Num(p.life.log_mean)},
            {"log_sd", Num(p.life.log_sd)}};
  return {{"schema_version", "bearingtwin.prediction/1"},
          {"estimate", p.estimate},  // growth_law, or fleet_reliability when the law is refused.
          {"dataset", run.dataset},
          {"run_id", run.run_id},
          {"condition",
           {{"shaft_speed_hz", run.condition.shaft_speed_hz},
            {"radial_load_n", run.condition.radial_load_n}}},
          {"health_indicator", {{"feature", "rms"}, {"channel", p.channel}, {"unit", "g"}}},
          {"num_snapshots", p.time_s.size()},
          {"t_prediction_s", p.t_prediction_s},
          {"fpt_s", p.fpt_s},
          {"fpt",
           {{"index", p.fpt.index},
            {"rule", p.fpt.rule},
            {"threshold_g", p.fpt.threshold},
            {"transients_rejected", p.fpt.transients}}},
          {"threshold",
           {{"amplitude_g", p.threshold_g},
            {"crest_factor", p.crest_factor},
            {"rms_g", p.threshold_rms_g}}},
          {"law",
           {{"formula", "ln y = a + b*(t - fpt_s) + eps, eps ~ N(0, sigma2); y = RMS [m/s^2]"},
            {"a", p.log_amplitude},
            {"b_per_s", p.rate_per_s},
            {"cov", Matrix(p.cov)},
            {"sigma2", p.log_noise_var},
            {"r_squared", Num(p.r_squared)},
            {"num_points", p.num_degradation_points},
            {"usable", p.law_usable},
            {"refusal", p.law_refusal.empty() ? json(nullptr) : json(p.law_refusal)}}},
          {"life_distribution", life},
          {"prior", prior},
          {"rul_s", Num(p.rul_s)},
          {"lower95_s", Num(p.lower95_s)},
          {"upper95_s", Num(p.upper95_s)},  // null = unbounded.
          {"notes", p.notes},
          {"provenance",
           {{"tool", provenance.tool},
            {"version", provenance.version},
            {"git_commit", provenance.git_commit},
            {"command_line", provenance.command_line},
            {"seed", nullptr},
            {"inputs", inputs}}}};
}

Prediction RunPredictJob(const PredictJob& job) {
  const Progress progress(job.quiet);
  double catalog_threshold = 0;
  const calibrate::RunSource run = ResolvePredictRun(job, &catalog_threshold);
  const std::string where =
      run.dataset == "folder" ? "'" + run.folder.string() + "'"
                              : run.dataset + " " + run.run_id + " ('" + run.folder.string() + "')";
  PredictOptions options = job.options;
  options.threshold_g = job.threshold_g > 0 ? job.threshold_g : catalog_threshold;
  if (!(options.threshold_g > 0))
    throw ConfigError(
        where + ": the catalog records no failure threshold for this run; give --threshold-g A");
  options.Validate();
  const std::vector<FleetRun> fleet = LoadFleet(job.priors);
  calibrate::TrendOptions trend_options;
  const calibrate::FeatureTrend trend =
      calibrate::ExtractFeatureTrend(run, trend_options, progress);
  const Prediction p = Predict(trend, run.condition, fleet, options, where);
  progress.Report("predict: FPT at " + F(p.fpt_s) + " s, " +
                  std::to_string(p.num_degradation_points) + " points after it, threshold RMS " +
                  F(p.threshold_rms_g) + " g");

  Provenance prov;
  prov.command_line = job.command_line;
  for (const auto& s : trend.snapshots)
    prov.inputs.push_back({(run.folder / s.file).string(), s.sha256});
  for (const auto& f : job.priors) prov.inputs.push_back({f.string(), Sha256File(f)});
  // Everything is computed before the first byte is written; each file lands atomically.
  if (!job.report_dir.empty()) WritePredictionReport(p, run, job.report_dir);
  if (!job.json_out.empty())
    WriteFileAtomic(job.json_out, PredictionToJson(p, run, prov).dump(2) + "\n");

  std::cout << "predict: " << where << " at t = " << F(p.t_prediction_s) << " s ("
            << p.time_s.size() << " snapshots), indicator RMS '" << p.channel << "'\n"
            << "  FPT " << F(p.fpt_s) << " s; law ln y = " << F(p.log_amplitude) << " + "
            << F(p.rate_per_s) << " /s * (t - FPT), R^2 " << F(p.r_squared)
            << (p.used_prior ? ", with the fleet prior" : "") << "\n"
            << "  failure at " << F(p.threshold_g) << " g (RMS " << F(p.threshold_rms_g) << " g)\n"
            << (p.law_usable
                    ? ""
                    : "  law refused (" + p.law_refusal + "): fleet reliability estimate\n")
            << "  RUL " << F(p.rul_s) << " s, 95% [" << F(p.lower95_s) << ", " << F(p.upper95_s)
            << "] s\n";
  return p;
}

}  // namespace bt::prognosis
