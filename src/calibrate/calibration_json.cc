#include "calibrate/calibration_json.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include "calibrate/internal/schema_text.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common/json_schema.h"
#include "twin/twin_parameters_json.h"

namespace bt::calibrate {
namespace {

using nlohmann::json;

// JSON has no NaN: non-finite numbers are written as null and read back as NaN.
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double NumOf(const json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

const char* KindName(fit::ParameterEstimate::Kind k) {
  switch (k) {
    case fit::ParameterEstimate::Kind::kFitted:
      return "fitted";
    case fit::ParameterEstimate::Kind::kDerived:
      return "derived";
    case fit::ParameterEstimate::Kind::kFixed:
      return "fixed";
    case fit::ParameterEstimate::Kind::kNoise:
      return "noise";
  }
  return "fitted";
}

fit::ParameterEstimate::Kind KindOf(const std::string& s) {
  if (s == "derived") return fit::ParameterEstimate::Kind::kDerived;
  if (s == "fixed") return fit::ParameterEstimate::Kind::kFixed;
  if (s == "noise") return fit::ParameterEstimate::Kind::kNoise;
  return fit::ParameterEstimate::Kind::kFitted;
}

json FitToJson(const fit::DegradationFit& f, const std::string& time_origin) {
  json params = json::array();
  for (const auto& p : f.params)
    params.push_back({{"name", p.name},
                      {"unit", p.unit},
                      {"kind", KindName(p.kind)},
                      {"value", Num(p.value)},
                      {"std_error", Num(p.std_error)},
                      {"ci95", {Num(p.ci95_low), Num(p.ci95_high)}}});
  json cov = json::array();
  for (const auto& row : f.covariance) {
    json r = json::array();
    for (double v : row) r.push_back(Num(v));
    cov.push_back(r);
  }
  return {{"law", fit::DegradationLawName(f.law)},
          {"formula", f.law == fit::DegradationLaw::kSeedExponential
                          ? (f.has_offset ? "y = phi + c0*exp(c1*t)" : "y = c0*exp(c1*t)")
                          : "h = phi + theta*exp(beta*t + eps - sigma2/2)"},
          {"time_origin", time_origin},
          {"has_offset", f.has_offset},
          {"amplitude", Num(f.amplitude)},
          {"rate_per_s", Num(f.rate_per_s)},
          {"offset", Num(f.offset)},
          {"parameters", params},
          {"covariance", cov},
          {"num_fitted", f.num_fitted},
          {"degrees_of_freedom", f.degrees_of_freedom},
          {"r_squared", Num(f.r_squared)},
          {"rmse", Num(f.rmse)},
          {"num_points", f.num_points},
          {"num_downweighted", f.num_downweighted},
          {"loss", fit::RobustLossName(f.loss)},
          {"usable", f.usable},
          {"message", f.message}};
}

fit::DegradationFit FitFromJson(const json& j) {
  fit::DegradationFit f;
  const std::string law = j.at("law").get<std::string>();
  f.law = law == fit::DegradationLawName(fit::DegradationLaw::kGebraeel)
              ? fit::DegradationLaw::kGebraeel
              : fit::DegradationLaw::kSeedExponential;
  f.has_offset = j.at("has_offset").get<bool>();
  f.amplitude = NumOf(j.at("amplitude"));
  f.rate_per_s = NumOf(j.at("rate_per_s"));
  f.offset = NumOf(j.at("offset"));
  for (const auto& p : j.at("parameters")) {
    fit::ParameterEstimate e;
    e.name = p.at("name").get<std::string>();
    e.unit = p.at("unit").get<std::string>();
    e.kind = KindOf(p.at("kind").get<std::string>());
    e.value = NumOf(p.at("value"));
    e.std_error = NumOf(p.at("std_error"));
    e.ci95_low = NumOf(p.at("ci95").at(0));
    e.ci95_high = NumOf(p.at("ci95").at(1));
    f.params.push_back(e);
  }
  for (const auto& row : j.at("covariance")) {
    std::vector<double> r;
    for (const auto& v : row) r.push_back(NumOf(v));
    f.covariance.push_back(r);
  }
  f.num_fitted = j.at("num_fitted").get<int>();
  f.degrees_of_freedom = j.at("degrees_of_freedom").get<int>();
  f.r_squared = NumOf(j.at("r_squared"));
  f.rmse = NumOf(j.at("rmse"));
  f.num_points = j.at("num_points").get<int>();
  f.usable = j.at("usable").get<bool>();
  f.message = j.at("message").get<std::string>();
  f.termination = f.usable ? fit::FitTermination::kConvergence : fit::FitTermination::kFailure;
  return f;
}

json GeometryToJson(const ingest::BearingGeometry& g) {
  return {{"id", g.id},
          {"ball_diameter_m", g.ball_diameter_m},
          {"pitch_diameter_m", g.pitch_diameter_m},
          {"num_balls", g.num_balls},
          {"contact_angle_rad", g.contact_angle_rad}};
}

ingest::BearingGeometry GeometryFromJson(const json& j) {
  ingest::BearingGeometry g;
  g.id = j.at("id").get<std::string>();
  g.ball_diameter_m = j.at("ball_diameter_m").get<double>();
  g.pitch_diameter_m = j.at("pitch_diameter_m").get<double>();
  g.num_balls = j.at("num_balls").get<int>();
  g.contact_angle_rad = j.at("contact_angle_rad").get<double>();
  return g;
}

json ChannelToJson(const ChannelFeatures& c) {
  return {{"rms_g", Num(c.rms_g)},
          {"kurtosis", Num(c.kurtosis)},
          {"peak_g", Num(c.peak_g)},
          {"crest_factor", Num(c.crest_factor)},
          {"fault_line_hz", Num(c.fault_line_hz)},
          {"fault_line_amp_g2", Num(c.fault_line_amp_g2)},
          {"fault_line_snr", Num(c.fault_line_snr)}};
}

ChannelFeatures ChannelFromJson(const std::string& name, const json& j) {
  ChannelFeatures c;
  c.channel = name;
  c.rms_g = NumOf(j.at("rms_g"));
  c.kurtosis = NumOf(j.at("kurtosis"));
  c.peak_g = NumOf(j.at("peak_g"));
  c.crest_factor = NumOf(j.at("crest_factor"));
  c.fault_line_hz = NumOf(j.at("fault_line_hz"));
  c.fault_line_amp_g2 = NumOf(j.at("fault_line_amp_g2"));
  c.fault_line_snr = NumOf(j.at("fault_line_snr"));
  return c;
}

}  // namespace

json ToJson(const Calibration& c) {
  json snapshots = json::array();
  for (const auto& s : c.trend.snapshots) {
    json ch = json::object();
    for (const auto& f : s.channels) ch[f.channel] = ChannelToJson(f);
    snapshots.push_back({{"index", s.index},
                         {"time_s", s.time_s},
                         {"file", s.file},
                         {"sha256", s.sha256},
                         {"num_samples", s.num_samples},
                         {"channels", ch}});
  }
  json map_points = json::array();
  for (const auto& p : c.map.points)
    map_points.push_back({{"width_m", p.width_m},
                          {"depth_m", p.depth_m},
                          {"rms_g", Num(p.rms_g)},
                          {"kurtosis", Num(p.kurtosis)},
                          {"peak_g", Num(p.peak_g)},
                          {"fault_line_snr", Num(p.fault_line_snr)}});
  json defect = json::array();
  for (const auto& d : c.defect) {
    const double t_rel = d.time_s - c.fpt_time_s;
    const auto band = fit::ConfidenceBand(c.defect_law, t_rel);
    defect.push_back({{"index", d.index},
                      {"time_s", d.time_s},
                      {"width_m", d.width_m},
                      {"depth_m", d.depth_m},
                      {"distance", Num(d.distance)},
                      {"saturated", d.saturated},
                      {"used_in_fit", d.used_in_fit},
                      {"fitted_width_m", Num(fit::Evaluate(c.defect_law, t_rel))},
                      {"fitted_ci95_m", {Num(band.first), Num(band.second)}}});
  }
  json inputs = json::array();
  for (const auto& in : c.provenance.inputs)
    inputs.push_back({{"path", in.path}, {"sha256", in.sha256}});
  json twin_params = c.map.base;
  const auto& snaps = c.trend.snapshots;
  return {{"schema_version", kCalibrationSchemaVersion},
          {"dataset", c.run.dataset},
          {"run_id", c.run.run_id},
          {"source",
           {{"format", ingest::FormatName(c.run.format)},
            {"folder", c.run.folder.string()},
            {"synthetic", c.run.synthetic}}},
          {"bearing", GeometryToJson(c.run.bearing)},
          {"condition",
           {{"shaft_speed_hz", c.run.condition.shaft_speed_hz},
            {"radial_load_n", c.run.condition.radial_load_n}}},
          {"failed_element", ingest::FaultTypeName(c.run.fault)},
          {"sampling",
           {{"sample_rate_hz", c.trend.sample_rate_hz},
            {"snapshot_length", c.trend.snapshot_length},
            {"num_snapshots", snaps.size()},
            {"first_time_s", snaps.empty() ? 0.0 : snaps.front().time_s},
            {"last_time_s", snaps.empty() ? 0.0 : snaps.back().time_s}}},
          {"fault_family",
           {{"name", c.trend.fault_family}, {"frequency_hz", c.trend.fault_frequency_hz}}},
          {"health_indicator",
           {{"feature", "rms"},
            {"channel", c.indicator_channel},
            {"unit", "g"},
            {"healthy_rms_g", c.healthy_rms_g}}},
          {"fpt",
           {{"found", c.fpt.found},
            {"index", c.fpt.index},
            {"snapshot", snaps.empty() ? 0 : snaps[c.fpt.index].index},
            {"time_s", c.fpt_time_s},
            {"rule", c.fpt.rule},
            {"healthy_mean_g", c.fpt.healthy_mean},
            {"healthy_std_g", c.fpt.healthy_std},
            {"threshold_g", c.fpt.threshold}}},
          {"indicator_law",
           FitToJson(c.indicator_law, "t = run time - fpt.time_s [s]; y = RMS [m/s^2]")},
          {"structure",
           {{"snapshot", c.structure_snapshot},
            {"applied", c.structure_applied},
            {"result", c.structure ? identify::StructureToJson(*c.structure) : json(nullptr)}}},
          {"twin_map",
           {{"twin_channel", c.map.twin_channel},
            {"growth_path",
             {{"width", "geometric grid"},
              {"depth_m", c.map.growth_depth_m},
              {"felt_depth", "min(depth_m, d/2 - sqrt((d/2)^2 - (B/2)^2))"}}},
            {"sample_rate_hz", c.map.sample_rate_hz},
            {"window_samples", c.map.window_samples},
            {"windows", c.map.windows},
            {"healthy_deterministic_rms_g", c.map.healthy_deterministic_rms_g},
            {"noise_std_g", c.map.noise_std_g},
            {"points", map_points},
            {"twin_parameters", twin_params}}},
          {"defect_trajectory", defect},
          {"degradation_curve",
           FitToJson(c.defect_law, "t = run time - fpt.time_s [s]; y = defect width [m]")},
          {"quality",
           {{"indicator_r_squared", Num(c.indicator_law.r_squared)},
            {"indicator_rmse_m_per_s2", Num(c.indicator_law.rmse)},
            {"defect_r_squared", Num(c.defect_law.r_squared)},
            {"defect_rmse_m", Num(c.defect_law.rmse)}}},
          {"snapshots", snapshots},
          {"notes", c.notes},
          {"provenance",
           {{"tool", c.provenance.tool},
            {"version", c.provenance.version},
            {"git_commit", c.provenance.git_commit},
            {"command_line", c.provenance.command_line},
            {"seed", c.provenance.seed ? json(*c.provenance.seed) : json(nullptr)},
            {"inputs", inputs}}}};
}

std::vector<std::string> ValidateCalibrationSchema(const nlohmann::json& j) {
  static const json schema = json::parse(internal::kCalibrationSchemaText);
  return ValidateJsonSchema(schema, j);
}

Calibration CalibrationFromJson(const json& j, const std::string& source) {
  if (!j.is_object() || !j.contains("schema_version"))
    throw DataError("'" + source + "': not a bearingtwin calibration (no schema_version)");
  const std::string version =
      j.at("schema_version").is_string() ? j.at("schema_version").get<std::string>() : "?";
  if (version != kCalibrationSchemaVersion && version != kCalibrationSchemaVersion1)
    throw DataError("'" + source + "': schema_version '" + version +
                    "' is not supported; this build reads '" + kCalibrationSchemaVersion +
                    "' and '" + kCalibrationSchemaVersion1 + "'");
  // The schema cannot say "required from /2 on"; the loader does.
  if (version == kCalibrationSchemaVersion && !j.contains("structure"))
    throw DataError("'" + source + "': missing key \"structure\" (required by " + version + ")");
  const auto errors = ValidateCalibrationSchema(j);
  if (!errors.empty()) {
    std::string msg = "'" + source + "' does not match docs/calibration.schema.json:";
    for (std::size_t i = 0; i < errors.size() && i < 5; ++i) msg += "\n  " + errors[i];
    if (errors.size() > 5) msg += "\n  ... " + std::to_string(errors.size() - 5) + " more";
    throw DataError(msg);
  }
  try {
    Calibration c;
    c.run.dataset = j.at("dataset").get<std::string>();
    c.run.run_id = j.at("run_id").get<std::string>();
    c.run.format = ingest::ParseFormat(j.at("source").at("format").get<std::string>());
    c.run.folder = j.at("source").at("folder").get<std::string>();
    c.run.synthetic = j.at("source").at("synthetic").get<bool>();
    c.run.bearing = GeometryFromJson(j.at("bearing"));
    c.run.condition.shaft_speed_hz = j.at("condition").at("shaft_speed_hz").get<double>();
    c.run.condition.radial_load_n = j.at("condition").at("radial_load_n").get<double>();
    c.run.fault = ingest::ParseFaultType(j.at("failed_element").get<std::string>());
    if (j.contains("structure")) {
      const json& st = j.at("structure");
      c.structure_snapshot = st.at("snapshot").get<std::string>();
      c.structure_applied = st.at("applied").get<bool>();
      if (!st.at("result").is_null())
        c.structure = identify::StructureFromJson(st.at("result"), source);
    }
    c.trend.sample_rate_hz = j.at("sampling").at("sample_rate_hz").get<double>();
    c.trend.snapshot_length = j.at("sampling").at("snapshot_length").get<long>();
    c.trend.fault_family = j.at("fault_family").at("name").get<std::string>();
    c.trend.fault_frequency_hz = j.at("fault_family").at("frequency_hz").get<double>();
    c.indicator_channel = j.at("health_indicator").at("channel").get<std::string>();
    c.healthy_rms_g = j.at("health_indicator").at("healthy_rms_g").get<double>();
    c.fpt.found = j.at("fpt").at("found").get<bool>();
    c.fpt.index = j.at("fpt").at("index").get<std::size_t>();
    c.fpt.rule = j.at("fpt").at("rule").get<std::string>();
    c.fpt_time_s = j.at("fpt").at("time_s").get<double>();
    c.indicator_law = FitFromJson(j.at("indicator_law"));
    c.defect_law = FitFromJson(j.at("degradation_curve"));
    c.defect_r_squared = c.defect_law.r_squared;
    const json& m = j.at("twin_map");
    c.map.twin_channel = m.at("twin_channel").get<std::string>();
    c.map.fault_family = c.trend.fault_family;
    c.map.growth_depth_m = m.at("growth_path").at("depth_m").get<double>();
    c.map.sample_rate_hz = m.at("sample_rate_hz").get<double>();
    c.map.window_samples = m.at("window_samples").get<long>();
    c.map.windows = m.at("windows").get<int>();
    c.map.healthy_deterministic_rms_g = m.at("healthy_deterministic_rms_g").get<double>();
    c.map.noise_std_g = m.at("noise_std_g").get<double>();
    for (const auto& p : m.at("points"))
      c.map.points.push_back({p.at("width_m").get<double>(), p.at("depth_m").get<double>(),
                              NumOf(p.at("rms_g")), NumOf(p.at("kurtosis")), NumOf(p.at("peak_g")),
                              NumOf(p.at("fault_line_snr"))});
    c.map.base = m.at("twin_parameters").get<twin::TwinParameters>();
    for (const auto& s : j.at("snapshots")) {
      SnapshotFeatures f;
      f.index = s.at("index").get<long>();
      f.time_s = s.at("time_s").get<double>();
      f.file = s.at("file").get<std::string>();
      f.sha256 = s.at("sha256").get<std::string>();
      f.num_samples = s.at("num_samples").get<long>();
      for (auto it = s.at("channels").begin(); it != s.at("channels").end(); ++it)
        f.channels.push_back(ChannelFromJson(it.key(), it.value()));
      c.trend.snapshots.push_back(f);
    }
    for (const auto& d : j.at("defect_trajectory"))
      c.defect.push_back({d.at("index").get<long>(), d.at("time_s").get<double>(),
                          d.at("width_m").get<double>(), d.at("depth_m").get<double>(),
                          NumOf(d.at("distance")), d.at("saturated").get<bool>(),
                          d.at("used_in_fit").get<bool>()});
    const json& pv = j.at("provenance");
    c.provenance.version = pv.at("version").get<std::string>();
    c.provenance.git_commit = pv.at("git_commit").get<std::string>();
    c.provenance.command_line = pv.at("command_line").get<std::string>();
    if (!pv.at("seed").is_null()) c.provenance.seed = pv.at("seed").get<std::uint64_t>();
    for (const auto& in : pv.at("inputs"))
      c.provenance.inputs.push_back(
          {in.at("path").get<std::string>(), in.at("sha256").get<std::string>()});
    for (const auto& n : j.at("notes")) c.notes.push_back(n.get<std::string>());
    // ConfidenceBand reads covariance[i][j] for i, j < num_fitted (at most c0, c1, φ): refuse
    // a matrix of another shape (fuzz_calibration_json, docs/reliability.md finding 8).
    for (const auto& [key, law] :
         {std::pair<const char*, const fit::DegradationFit*>{"indicator_law", &c.indicator_law},
          {"degradation_curve", &c.defect_law}}) {
      const std::size_t n = static_cast<std::size_t>(std::max(law->num_fitted, 0));
      bool square = law->covariance.empty() || law->covariance.size() == n;
      for (const auto& row : law->covariance) square = square && row.size() == n;
      if (law->num_fitted < 1 || law->num_fitted > 3 || !square)
        throw DataError("'" + source + "': " + key +
                        ".num_fitted = " + std::to_string(law->num_fitted) + " with a " +
                        std::to_string(law->covariance.size()) +
                        "-row covariance; need 1 to 3 "
                        "fitted parameters and a square covariance of that size (or none)");
    }
    // ToJson, generate and the report index snapshots[fpt.index]; refuse what would overrun.
    if (!c.trend.snapshots.empty() && c.fpt.index >= c.trend.snapshots.size())
      throw DataError("'" + source + "': fpt.index = " + std::to_string(c.fpt.index) +
                      " but there are only " + std::to_string(c.trend.snapshots.size()) +
                      " snapshots");
    if (c.trend.snapshots.empty() && c.fpt.index != 0)
      throw DataError("'" + source + "': fpt.index = " + std::to_string(c.fpt.index) +
                      " but there are no snapshots");
    return c;
  } catch (const json::exception& e) {
    throw DataError("'" + source + "': " + e.what());
  } catch (const ConfigError& e) {
    throw DataError("'" + source + "': " + e.what());
  }
}

Calibration LoadCalibration(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError("cannot open calibration file '" + path.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::exception& e) {  // parse_error, and out_of_range for 1e999.
    throw DataError("'" + path.string() + "' is not valid JSON: " + e.what());
  }
  return CalibrationFromJson(j, path.string());
}

void SaveCalibration(const Calibration& c, const std::filesystem::path& path) {
  WriteFileAtomic(path, ToJson(c).dump(2) + "\n");
}

}  // namespace bt::calibrate
