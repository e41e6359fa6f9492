// The hydraulic loading unit: the radial load on the shaft.
#pragma once

#include "twin/framework/component.h"

namespace bt::twin {

/// F(t) = F0·min(1, t/T_ramp) [N] (F0 from t = 0 when T_ramp = 0). Stateless.
/// Outputs: "radial_load" [N], size 1, continuous; positive pushes the shaft downwards.
class HydraulicLoad final : public Component {
 public:
  HydraulicLoad(double radial_load_n, double ramp_s);
  const OutputPort& radial_load_output() const { return *radial_load_; }
  double RadialLoadN(double t) const;

  void CalcContinuous(double t, const double* x, const double* const* inputs,
                      double* const* outputs, double* xdot) const override;

 private:
  const double radial_load_n_;
  const double ramp_s_;
  const OutputPort* radial_load_ = nullptr;
};

}  // namespace bt::twin
