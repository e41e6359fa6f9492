#include "signal/fault_frequencies.h"

#include <cmath>
#include <string>

#include "common/error.h"

namespace bt::signal {

FaultOrders ComputeFaultOrders(const ingest::BearingGeometry& bearing) {
  bearing.Validate();
  const double d = bearing.ball_diameter_m;
  const double pitch = bearing.pitch_diameter_m;
  const double n = bearing.num_balls;
  const double r = d * std::cos(bearing.contact_angle_rad) / pitch;
  FaultOrders o;
  o.ftf = 0.5 * (1.0 - r);
  o.bpfo = n * o.ftf;
  o.bpfi = 0.5 * n * (1.0 + r);
  o.bsf_spin = pitch / (2.0 * d) * (1.0 - r * r);
  o.bsf_2x = 2.0 * o.bsf_spin;
  return o;
}

FaultFrequencies ComputeFaultFrequencies(const ingest::BearingGeometry& bearing,
                                         double shaft_speed_hz) {
  if (!(shaft_speed_hz > 0) || !std::isfinite(shaft_speed_hz))
    throw ConfigError("ComputeFaultFrequencies: shaft_speed_hz = " +
                      std::to_string(shaft_speed_hz) + "; must be finite and > 0");
  FaultFrequencies f;
  f.orders = ComputeFaultOrders(bearing);
  f.shaft_speed_hz = shaft_speed_hz;
  f.ftf_hz = f.orders.ftf * shaft_speed_hz;
  f.bpfo_hz = f.orders.bpfo * shaft_speed_hz;
  f.bpfi_hz = f.orders.bpfi * shaft_speed_hz;
  f.bsf_spin_hz = f.orders.bsf_spin * shaft_speed_hz;
  f.bsf_2x_hz = f.orders.bsf_2x * shaft_speed_hz;
  return f;
}

}  // namespace bt::signal
