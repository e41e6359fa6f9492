// simulate: run the bearing twin and write XJTU-SY CSV, a CWRU-style .mat and a parameter
// sidecar (docs/model.md). Flags map onto bt::twin::SimulateCommand; the work is in the library.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>

#include "common/app_main.h"
#include "common/provenance.h"
#include "twin/simulate_command.h"

int main(int argc, char** argv) {
  CLI::App app{"Simulate the 5-DoF bearing digital twin"};
  bt::twin::SimulateCommand cmd;
  double rpm = 0, load = 0, width_mm = 0, depth_mm = 0, ramp_s = 0;
  std::string fault, params;
  std::string integrator = "fast";
  app.add_option("--bearing", cmd.bearing, "Catalog bearing")
      ->check(CLI::IsMember({"6203", "6205", "uer204"}));
  auto* o_rpm = app.add_option("--rpm", rpm, "Shaft speed [rpm]")->check(CLI::Range(1.0, 60000.0));
  auto* o_load = app.add_option("--load", load, "Radial load [N]")->check(CLI::Range(0.0, 1e6));
  auto* o_fault = app.add_option("--fault", fault, "Defect location")
                      ->check(CLI::IsMember({"none", "outer", "inner", "ball"}));
  auto* o_w = app.add_option("--defect-width-mm", width_mm, "Defect width B [mm]")
                  ->check(CLI::PositiveNumber);
  auto* o_h = app.add_option("--defect-depth-mm", depth_mm, "Defect depth H [mm]")
                  ->check(CLI::NonNegativeNumber);
  auto* o_ramp = app.add_option("--ramp-s", ramp_s, "Motor and load ramp time [s] (0 = none)")
                     ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", cmd.sim.duration_s, "Recorded duration [s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--fs", cmd.sim.fs_hz, "Output sample rate [Hz]")->check(CLI::PositiveNumber);
  app.add_option("--seed", cmd.sim.seed, "Noise and slip seed");
  app.add_option("--discard-s", cmd.sim.discard_s, "Settling time simulated, then dropped [s]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--out", cmd.out_csv, "Output CSV (XJTU-SY format)")->required();
  auto* o_params =
      app.add_option("--params", params, "Parameter JSON (strict)")->check(CLI::ExistingFile);
  app.add_option("--integrator", integrator, "fast | reference")
      ->check(CLI::IsMember({"fast", "reference"}));
  BT_CLI_PARSE(app, argc, argv);

  return bt::app::RunMain("simulate", [&] {
    if (*o_rpm) cmd.rpm = rpm;
    if (*o_load) cmd.load_n = load;
    if (*o_fault) cmd.fault = fault;
    if (*o_w) cmd.defect_width_mm = width_mm;
    if (*o_h) cmd.defect_depth_mm = depth_mm;
    if (*o_ramp) cmd.ramp_s = ramp_s;
    if (*o_params) cmd.params_path = params;
    cmd.sim.integrator.kind = integrator == "reference" ? bt::twin::IntegratorKind::kReference
                                                        : bt::twin::IntegratorKind::kFast;
    bt::Provenance prov;
    prov.command_line = bt::JoinCommandLine(argc, argv);
    const auto result = bt::twin::RunSimulateCommand(cmd, prov);
    std::fprintf(stderr, "simulate: wrote %s (%zu samples at %g Hz, internal %g Hz, %ld steps)\n",
                 cmd.out_csv.string().c_str(), result.recording.num_samples(),
                 result.recording.sample_rate_hz, result.internal_rate_hz, result.stats.steps);
  });
}
