// Running the twin: TwinParameters → a Recording like the measured ones.
#pragma once

#include <cstdint>

#include "ingest/recording.h"
#include "twin/integrator.h"
#include "twin/twin_parameters.h"

namespace bt::twin {

struct SimOptions {
  double duration_s = 1.0;  ///< Length of the returned recording.
  double fs_hz = 12000.0;   ///< Output sample rate.
  std::uint64_t seed = 0;   ///< Noise and slip; same parameters + seed → identical output.
  IntegratorOptions integrator;
  double discard_s = 0.0;  ///< Settling time simulated before the returned part, then dropped.
  void Validate() const;
};

struct SimulationResult {
  ingest::Recording recording;
  IntegratorStats stats;
  int decimation = 1;  ///< M: internal rate = M·fs.
  double internal_rate_hz = 0;
  double ball_stiffness = 0;  ///< K_b used [N/m^1.5].
};

/// The internal-rate multiple M for these parameters (docs/model.md "step choice"): the
/// smallest M >= 2 with ω_max/(M·fs) <= sensor.max_omega_step.
int ChooseDecimation(const TwinParameters& params, double fs_hz);

/// Simulates the twin and returns channels "horizontal" and "vertical" in g at fs. Re-entrant
/// (no shared state): calls may run concurrently. Throws ConfigError for bad parameters or
/// options, SolverError when the integration fails.
ingest::Recording Simulate(const TwinParameters& params, const SimOptions& options);
SimulationResult SimulateWithStats(const TwinParameters& params, const SimOptions& options);

}  // namespace bt::twin
