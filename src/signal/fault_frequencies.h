// Kinematic bearing fault frequencies ([RandallAntoni2011]; [SmithRandall2015], p. 3; keys in
// docs/references.md, worked values in docs/signal.md §2.1): stationary outer ring, rotating
// inner ring, pure rolling. Measured lines sit 1–2% off these because of slip.
#pragma once

#include "ingest/recording.h"

namespace bt::signal {

/// Fault lines as orders: events per shaft revolution (multiply by shaft_speed_hz for Hz).
/// With r = d·cos φ / D:
///   ftf = (1 − r)/2, bpfo = n·ftf, bpfi = n·(1 + r)/2,
///   bsf_spin = (D / 2d)·(1 − r²)   (one ball's spin relative to the cage),
///   bsf_2x = 2·bsf_spin            (a ball defect striking either race; CWRU's "BSF").
struct FaultOrders {
  double ftf = 0.0;
  double bpfo = 0.0;
  double bpfi = 0.0;
  double bsf_spin = 0.0;
  double bsf_2x = 0.0;
};

struct FaultFrequencies {
  double shaft_speed_hz = 0.0;
  double ftf_hz = 0.0;
  double bpfo_hz = 0.0;
  double bpfi_hz = 0.0;
  double bsf_spin_hz = 0.0;
  double bsf_2x_hz = 0.0;
  FaultOrders orders;
};

/// Validates the geometry (ConfigError naming the field).
FaultOrders ComputeFaultOrders(const ingest::BearingGeometry& bearing);

/// Orders × shaft_speed_hz. Throws ConfigError unless shaft_speed_hz is finite and > 0.
FaultFrequencies ComputeFaultFrequencies(const ingest::BearingGeometry& bearing,
                                         double shaft_speed_hz);

}  // namespace bt::signal
