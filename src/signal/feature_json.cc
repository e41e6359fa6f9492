#include "signal/feature_json.h"

#include <cmath>
#include <cstdio>
#include <utility>

namespace bt::signal {
namespace {

// The single list both outputs are built from, so JSON keys and table columns cannot drift.
std::vector<std::pair<std::string, double>> NumericFields(const FeatureRow& r) {
  const TimeStats& s = r.stats;
  std::vector<std::pair<std::string, double>> v = {
      {"time_s", r.time_s},
      {"shaft_speed_hz", r.shaft_speed_hz},
      {"mean", s.mean},
      {"std_dev", s.std_dev},
      {"rms", s.rms},
      {"peak", s.peak},
      {"peak_to_peak", s.peak_to_peak},
      {"crest_factor", s.crest_factor},
      {"kurtosis", s.kurtosis},
      {"skewness", s.skewness},
      {"shape_factor", s.shape_factor},
      {"impulse_factor", s.impulse_factor},
      {"margin_factor", s.margin_factor},
  };
  const std::pair<const char*, const FamilyLine*> families[] = {
      {"ftf", &r.ftf}, {"bpfo", &r.bpfo}, {"bpfi", &r.bpfi}, {"bsf", &r.bsf}};
  for (const auto& [name, line] : families) {
    v.push_back({std::string(name) + "_peak_hz", line->peak_hz});
    v.push_back({std::string(name) + "_peak_amp", line->peak_amp});
    v.push_back({std::string(name) + "_snr", line->snr});
  }
  v.push_back({"band_low_hz", r.band_low_hz});
  v.push_back({"band_high_hz", r.band_high_hz});
  return v;
}

}  // namespace

nlohmann::json ToJson(const FeatureRow& row) {
  nlohmann::json j = nlohmann::json::object();
  j["source"] = row.source;
  j["channel"] = row.channel;
  for (const auto& [key, value] : NumericFields(row))
    j[key] = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  return j;
}

const std::vector<std::string>& FeatureColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = {"source", "channel"};
    for (const auto& field : NumericFields(FeatureRow{})) c.push_back(field.first);
    return c;
  }();
  return columns;
}

std::vector<std::string> FeatureValues(const FeatureRow& row) {
  std::vector<std::string> v = {row.source, row.channel};
  for (const auto& [key, value] : NumericFields(row)) {
    if (std::isnan(value)) {
      v.push_back("nan");
    } else {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.10g", value);
      v.push_back(buf);
    }
  }
  return v;
}

}  // namespace bt::signal
