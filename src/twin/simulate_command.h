// The `simulate` CLI's work as a library call: flags → parameters → files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "common/provenance.h"
#include "twin/simulate.h"

namespace bt::twin {

/// Unset optionals keep the value of the base parameters (from `params_path`, else
/// DefaultTwinParameters(bearing)).
struct SimulateCommand {
  std::string bearing = "6205";
  std::optional<std::filesystem::path> params_path;
  std::optional<double> rpm;
  std::optional<double> load_n;
  std::optional<std::string> fault;  ///< none | outer | inner | ball.
  std::optional<double> defect_width_mm;
  std::optional<double> defect_depth_mm;
  std::optional<double> ramp_s;  ///< Motor and load ramp (0 = none).
  SimOptions sim;
  std::filesystem::path out_csv;
  void Validate() const;
};

/// The parameters the command simulates (base + overrides), validated.
TwinParameters ResolveParameters(const SimulateCommand& command);

/// Simulates and writes `out_csv` (XJTU-SY CSV), the .mat beside it (CWRU layout, the vertical
/// channel as DE) and `<stem>.params.json` (parameters, options, seed, provenance). Nothing is
/// written when the parameters or options are invalid (ConfigError).
SimulationResult RunSimulateCommand(const SimulateCommand& command, Provenance provenance);

/// `<out without extension>.mat` and `<out without extension>.params.json`.
std::filesystem::path MatPathFor(const std::filesystem::path& out_csv);
std::filesystem::path SidecarPathFor(const std::filesystem::path& out_csv);

}  // namespace bt::twin
