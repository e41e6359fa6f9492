// freqs: kinematic fault frequencies of a bearing at a shaft speed (docs/signal.md §2).
//   freqs --bearing 6203 --rpm 1500 [--json]
//   freqs --geometry 6.75,28.55,8,0 --shaft-hz 25
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/app_main.h"
#include "ingest/catalog.h"
#include "signal/fault_frequencies.h"

int main(int argc, char** argv) {
  CLI::App app{"Kinematic bearing fault frequencies (FTF, BPFO, BPFI, BSF spin, 2xBSF) in Hz"};
  std::string bearing_id;
  std::vector<double> geometry;
  double rpm = 0, shaft_hz = 0;
  bool json = false;
  auto* bearing_opt = app.add_option(
      "--bearing", bearing_id, "Catalog bearing id (" + [] {
        std::string ids;
        for (const auto& id : bt::ingest::CatalogBearingIds())
          ids += (ids.empty() ? "" : ", ") + id;
        return ids;
      }() + ")");
  auto* geometry_opt = app.add_option("--geometry", geometry,
                                      "Ad hoc bearing: ball_mm,pitch_mm,num_balls,contact_deg")
                           ->delimiter(',')
                           ->expected(4);
  bearing_opt->excludes(geometry_opt);
  auto* rpm_opt = app.add_option("--rpm", rpm, "Shaft speed in rpm")->check(CLI::PositiveNumber);
  auto* hz_opt =
      app.add_option("--shaft-hz", shaft_hz, "Shaft speed in Hz")->check(CLI::PositiveNumber);
  rpm_opt->excludes(hz_opt);
  app.add_flag("--json", json, "Print one JSON object instead of a table");
  BT_CLI_PARSE(app, argc, argv);

  return bt::app::RunMain("freqs", [&] {
    if (bearing_id.empty() && geometry.empty())
      throw bt::ConfigError("give --bearing ID or --geometry d_mm,D_mm,n,alpha_deg");
    if (rpm_opt->count() == 0 && hz_opt->count() == 0)
      throw bt::ConfigError("give --rpm or --shaft-hz");
    bt::ingest::BearingGeometry g;
    if (!bearing_id.empty()) {
      g = bt::ingest::CatalogBearing(bearing_id);
    } else {
      if (geometry[2] != std::round(geometry[2]))
        throw bt::ConfigError("--geometry num_balls = " + std::to_string(geometry[2]) +
                              "; must be a whole number");
      g.ball_diameter_m = geometry[0] * 1e-3;
      g.pitch_diameter_m = geometry[1] * 1e-3;
      g.num_balls = static_cast<int>(geometry[2]);
      g.contact_angle_rad = geometry[3] * std::numbers::pi / 180.0;
    }
    const double speed_hz = hz_opt->count() > 0 ? shaft_hz : rpm / 60.0;
    const bt::signal::FaultFrequencies f = bt::signal::ComputeFaultFrequencies(g, speed_hz);

    if (json) {
      nlohmann::json j = {{"bearing", g.id},
                          {"ball_diameter_m", g.ball_diameter_m},
                          {"pitch_diameter_m", g.pitch_diameter_m},
                          {"num_balls", g.num_balls},
                          {"contact_angle_rad", g.contact_angle_rad},
                          {"shaft_speed_hz", f.shaft_speed_hz},
                          {"rpm", 60.0 * f.shaft_speed_hz},
                          {"ftf_hz", f.ftf_hz},
                          {"bpfo_hz", f.bpfo_hz},
                          {"bpfi_hz", f.bpfi_hz},
                          {"bsf_spin_hz", f.bsf_spin_hz},
                          {"bsf_2x_hz", f.bsf_2x_hz},
                          {"orders",
                           {{"ftf", f.orders.ftf},
                            {"bpfo", f.orders.bpfo},
                            {"bpfi", f.orders.bpfi},
                            {"bsf_spin", f.orders.bsf_spin},
                            {"bsf_2x", f.orders.bsf_2x}}}};
      std::printf("%s\n", j.dump(2).c_str());
      return;
    }
    std::printf(
        "bearing %s: d = %.4g mm, D = %.4g mm, %d balls, contact %.4g deg; %.6g rpm (%.6g Hz)\n",
        g.id.empty() ? "(ad hoc)" : g.id.c_str(), g.ball_diameter_m * 1e3, g.pitch_diameter_m * 1e3,
        g.num_balls, g.contact_angle_rad * 180.0 / std::numbers::pi, 60.0 * f.shaft_speed_hz,
        f.shaft_speed_hz);
    std::printf("%-10s %12s %10s\n", "line", "Hz", "order");
    const struct {
      const char* name;
      double hz, order;
    } rows[] = {{"FTF", f.ftf_hz, f.orders.ftf},
                {"BPFO", f.bpfo_hz, f.orders.bpfo},
                {"BPFI", f.bpfi_hz, f.orders.bpfi},
                {"BSF", f.bsf_spin_hz, f.orders.bsf_spin},
                {"2xBSF", f.bsf_2x_hz, f.orders.bsf_2x}};
    for (const auto& r : rows) std::printf("%-10s %12.4f %10.5f\n", r.name, r.hz, r.order);
  });
}
