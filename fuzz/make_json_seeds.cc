// Writes the seed corpus of the JSON fuzz targets: documents written by bearingtwin's own
// serialisers (twin::to_json, calibrate::ToJson), so the fuzzer starts from valid files.
//
//   bt_fuzz_json_seeds OUT_DIR     ->  OUT_DIR/fuzz_<loader>/<seed files>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "twin/twin_parameters.h"
#include "twin/twin_parameters_json.h"
#ifdef BT_FUZZ_HAVE_CALIBRATION
#include "calibrate/calibration_json.h"
#endif

namespace fs = std::filesystem;

namespace {

void Put(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

void JsonSeeds(const fs::path& out) {
  using bt::twin::DefectLocation;
  int k = 0;
  for (DefectLocation loc : {DefectLocation::kNone, DefectLocation::kOuterRace,
                             DefectLocation::kInnerRace, DefectLocation::kBall}) {
    const int index = k++;
    bt::twin::TwinParameters p = bt::twin::DefaultTwinParameters(index % 2 ? "6203" : "6205");
    p.defect.location = loc;
    if (loc == DefectLocation::kInnerRace) {
      p.operating.speed_profile = bt::twin::SpeedProfile::kTimeSeries;
      p.operating.speed_series_time_s = {0.0, 0.5, 1.0};
      p.operating.speed_series_hz = {10.0, 20.0, 25.0};
    }
    nlohmann::json j;
    bt::twin::to_json(j, p);
    Put(out / "fuzz_twin_params_json" / ("params" + std::to_string(index) + ".json"),
        j.dump(index % 2 ? 2 : -1));
  }
#ifdef BT_FUZZ_HAVE_CALIBRATION
  namespace cal = bt::calibrate;
  cal::Calibration c;
  c.run.dataset = "xjtu";
  c.run.run_id = "2_5";
  c.run.folder = "XJTU-SY/37.5Hz11kN/Bearing2_5";
  c.run.bearing.id = "uer204";
  c.run.bearing.ball_diameter_m = 7.92e-3;
  c.run.bearing.pitch_diameter_m = 34.55e-3;
  c.run.bearing.num_balls = 8;
  c.run.condition = {37.5, 11000};
  c.run.fault = bt::ingest::FaultType::kOuterRace;
  c.trend.sample_rate_hz = 25600;
  c.trend.snapshot_length = 32768;
  c.trend.fault_family = "bpfo";
  c.trend.fault_frequency_hz = 114.7;
  for (long i = 1; i <= 3; ++i) {
    cal::SnapshotFeatures s;
    s.index = i;
    s.time_s = 60.0 * (i - 1);
    s.file = std::to_string(i) + ".csv";
    s.sha256 = std::string(64, 'a');
    s.num_samples = 32768;
    for (const char* ch : {"horizontal", "vertical"}) {
      cal::ChannelFeatures f;
      f.channel = ch;
      f.rms_g = 0.3 * i;
      f.kurtosis = 3.1;
      f.peak_g = 1.2 * i;
      f.crest_factor = 4;
      f.fault_line_hz = 114.7;
      f.fault_line_amp_g2 = 1e-4;
      f.fault_line_snr = 2;
      s.channels.push_back(f);
    }
    c.trend.snapshots.push_back(s);
    c.indicator_g.push_back(0.3 * i);
    c.defect.push_back({i, 60.0 * (i - 1), 1e-4 * i, 5e-5, 0.1, false, i > 1});
  }
  c.indicator_channel = "horizontal";
  c.fpt.found = true;
  c.fpt.index = 1;
  c.fpt.rule = "adaptive";
  c.fpt_time_s = 60;
  c.healthy_rms_g = 0.3;
  for (auto* law : {&c.indicator_law, &c.defect_law}) {
    law->amplitude = 1e-4;
    law->rate_per_s = 1e-3;
    law->params = {
        {"c0", "m", bt::fit::ParameterEstimate::Kind::kFitted, 1e-4, 1e-5, 8e-5, 1.2e-4},
        {"c1", "1/s", bt::fit::ParameterEstimate::Kind::kFitted, 1e-3, 1e-4, 8e-4, 1.2e-3}};
    law->covariance = {{1e-10, 0}, {0, 1e-8}};
    law->num_fitted = 2;
    law->num_points = 2;
    law->r_squared = 0.9;
    law->usable = true;
  }
  c.map.base = bt::twin::DefaultTwinParameters("uer204");
  c.map.growth_depth_m = 5e-5;
  c.map.twin_channel = "horizontal";
  c.map.fault_family = "bpfo";
  c.map.sample_rate_hz = 25600;
  c.map.window_samples = 4096;
  c.map.windows = 2;
  c.map.points = {{0, 0, 0.2, 3, 0.8, 1}, {1e-4, 5e-5, 0.3, 4, 1.2, 2}};
  c.provenance.command_line = "calibrate --dataset xjtu 2_5";
  c.provenance.seed = 1;
  c.provenance.inputs.push_back({"XJTU-SY/37.5Hz11kN/Bearing2_5/1.csv", std::string(64, 'b')});
  c.notes = {"seed corpus"};
  const nlohmann::json j = cal::ToJson(c);
  Put(out / "fuzz_calibration_json/calibration.json", j.dump(2));
  Put(out / "fuzz_calibration_json/compact.json", j.dump());
  try {
    cal::CalibrationFromJson(j, "seed");
    std::printf("bt_fuzz_seeds: calibration seed is accepted by CalibrationFromJson\n");
  } catch (const bt::Error& e) {
    std::printf(
        "bt_fuzz_seeds: note: calibration seed is rejected (%s); it still seeds the parser\n",
        e.what());
  }
#endif
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bt_fuzz_json_seeds OUT_DIR\n");
    return 2;
  }
  try {
    JsonSeeds(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bt_fuzz_json_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
