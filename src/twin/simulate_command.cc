#include "twin/simulate_command.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"
#include "ingest/write_recording.h"
#include "twin/twin_parameters_json.h"

namespace bt::twin {
namespace {

DefectLocation ParseFault(const std::string& s) {
  if (s == "none") return DefectLocation::kNone;
  if (s == "outer") return DefectLocation::kOuterRace;
  if (s == "inner") return DefectLocation::kInnerRace;
  if (s == "ball") return DefectLocation::kBall;
  throw ConfigError("SimulateCommand::fault = '" + s + "'; must be none, outer, inner or ball");
}

const char* KindName(IntegratorKind k) { return k == IntegratorKind::kFast ? "fast" : "reference"; }

}  // namespace

void SimulateCommand::Validate() const {
  if (out_csv.empty()) throw ConfigError("SimulateCommand::out_csv = ''; must be a file path");
  if (out_csv.extension() != ".csv") {
    throw ConfigError("SimulateCommand::out_csv = '" + out_csv.string() + "'; must end in .csv");
  }
  if (fault) ParseFault(*fault);
  sim.Validate();
}

std::filesystem::path MatPathFor(const std::filesystem::path& out_csv) {
  auto p = out_csv;
  return p.replace_extension(".mat");
}

std::filesystem::path SidecarPathFor(const std::filesystem::path& out_csv) {
  auto p = out_csv;
  return p.replace_extension(".params.json");
}

TwinParameters ResolveParameters(const SimulateCommand& c) {
  c.Validate();
  TwinParameters p;
  if (c.params_path) {
    std::ifstream in(*c.params_path);
    if (!in) throw DataError("cannot read parameter file " + c.params_path->string());
    nlohmann::json j;
    try {
      in >> j;
    } catch (const nlohmann::json::exception& e) {
      throw DataError(c.params_path->string() + ": not valid JSON: " + e.what());
    }
    try {
      p = j.get<TwinParameters>();
    } catch (const ConfigError& e) {
      throw ConfigError("'" + c.params_path->string() + "': " + e.what());
    }
  } else {
    p = DefaultTwinParameters(c.bearing);
  }
  if (c.rpm) p.operating.shaft_speed_hz = *c.rpm / 60.0;
  if (c.load_n) p.operating.radial_load_n = *c.load_n;
  if (c.fault) p.defect.location = ParseFault(*c.fault);
  if (c.defect_width_mm) p.defect.width_m = *c.defect_width_mm * 1e-3;
  if (c.defect_depth_mm) p.defect.depth_m = *c.defect_depth_mm * 1e-3;
  if (c.ramp_s) {
    p.operating.speed_profile = *c.ramp_s > 0 ? SpeedProfile::kRamp : SpeedProfile::kConstant;
    p.operating.speed_ramp_s = *c.ramp_s;
    p.operating.load_ramp_s = *c.ramp_s;
  }
  p.Validate();
  return p;
}

SimulationResult RunSimulateCommand(const SimulateCommand& command, Provenance provenance) {
  const TwinParameters p = ResolveParameters(command);  // Throws before any file is written.
  SimulationResult result = SimulateWithStats(p, command.sim);

  ingest::WriteRecording(command.out_csv, result.recording, ingest::Format::kXjtu);
  ingest::Recording mat = result.recording;
  mat.channels = {result.recording.channels[result.recording.ChannelIndex("vertical")]};
  mat.channels[0].name = "DE";  // The CWRU layout names channels by position.
  ingest::WriteRecording(MatPathFor(command.out_csv), mat, ingest::Format::kCwru);

  provenance.seed = command.sim.seed;
  nlohmann::json side = {
      {"parameters", p},
      {"sim_options",
       {{"duration_s", command.sim.duration_s},
        {"fs_hz", command.sim.fs_hz},
        {"seed", command.sim.seed},
        {"discard_s", command.sim.discard_s},
        {"integrator",
         {{"kind", KindName(command.sim.integrator.kind)},
          {"fast_max_step_s", command.sim.integrator.fast_max_step_s},
          {"rtol", command.sim.integrator.rtol},
          {"atol", command.sim.integrator.atol},
          {"max_steps", command.sim.integrator.max_steps}}}}},
      {"internal_rate_hz", result.internal_rate_hz},
      {"ball_stiffness_n_per_m1_5", result.ball_stiffness},
      {"integrator_stats",
       {{"steps", result.stats.steps},
        {"rhs_evals", result.stats.rhs_evals},
        {"root_restarts", result.stats.root_restarts}}},
      {"provenance",
       {{"tool", provenance.tool},
        {"version", provenance.version},
        {"git_commit", provenance.git_commit},
        {"command_line", provenance.command_line},
        {"seed", command.sim.seed}}},
  };
  WriteFileAtomic(SidecarPathFor(command.out_csv), side.dump(2) + "\n");
  return result;
}

}  // namespace bt::twin
