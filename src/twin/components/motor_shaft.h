// The drive motor and shaft: the shaft speed the bearing sees.
#pragma once

#include "twin/framework/component.h"
#include "twin/twin_parameters.h"

namespace bt::twin {

/// Speed profile f(t) [Hz] of the shaft, times (1 + a·sin(2π·f_m·t)) when the speed-fluctuation
/// effect is on (a = effects.speed_fluctuation_fraction, f_m = effects.speed_fluctuation_hz).
/// Stateless. Outputs: "shaft_speed" [Hz], size 1, continuous.
class MotorShaft final : public Component {
 public:
  MotorShaft(const OperatingParameters& operating, const EffectParameters& effects);
  const OutputPort& shaft_speed_output() const { return *shaft_speed_; }
  /// f(t) [Hz]; the same function the port carries.
  double ShaftSpeedHz(double t) const;
  /// Upper bound of f(t) over all t [Hz].
  double MaxShaftSpeedHz() const;

  void CalcContinuous(double t, const double* x, const double* const* inputs,
                      double* const* outputs, double* xdot) const override;

 private:
  const OperatingParameters operating_;
  const double fluctuation_fraction_;
  const double fluctuation_hz_;
  const OutputPort* shaft_speed_ = nullptr;
};

}  // namespace bt::twin
