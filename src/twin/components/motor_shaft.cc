#include "twin/components/motor_shaft.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bt::twin {

MotorShaft::MotorShaft(const OperatingParameters& operating, const EffectParameters& effects)
    : Component("motor_shaft"),
      operating_((operating.Validate(), operating)),
      fluctuation_fraction_((effects.Validate(), effects.speed_fluctuation_fraction)),
      fluctuation_hz_(effects.speed_fluctuation_hz) {
  shaft_speed_ = &DeclareOutputPort("shaft_speed", 1, PortRate::kContinuous);
}

double MotorShaft::ShaftSpeedHz(double t) const {
  double f = operating_.shaft_speed_hz;
  switch (operating_.speed_profile) {
    case SpeedProfile::kConstant:
      break;
    case SpeedProfile::kRamp:
      if (operating_.speed_ramp_s > 0 && t < operating_.speed_ramp_s) {
        f *= std::max(0.0, t) / operating_.speed_ramp_s;
      }
      break;
    case SpeedProfile::kTimeSeries: {
      const auto& ts = operating_.speed_series_time_s;
      const auto& fs = operating_.speed_series_hz;
      if (t <= ts.front()) {
        f = fs.front();
      } else if (t >= ts.back()) {
        f = fs.back();
      } else {
        const auto it = std::upper_bound(ts.begin(), ts.end(), t);
        const std::size_t i = static_cast<std::size_t>(it - ts.begin());
        const double w = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
        f = fs[i - 1] + w * (fs[i] - fs[i - 1]);
      }
      break;
    }
  }
  if (fluctuation_fraction_ != 0) {
    f *= 1.0 + fluctuation_fraction_ * std::sin(2 * std::numbers::pi * fluctuation_hz_ * t);
  }
  return f;
}

double MotorShaft::MaxShaftSpeedHz() const {
  double f = operating_.shaft_speed_hz;
  if (operating_.speed_profile == SpeedProfile::kTimeSeries) {
    f = *std::max_element(operating_.speed_series_hz.begin(), operating_.speed_series_hz.end());
  }
  return f * (1.0 + std::abs(fluctuation_fraction_));
}

void MotorShaft::CalcContinuous(double t, const double* /*x*/, const double* const* /*inputs*/,
                                double* const* outputs, double* /*xdot*/) const {
  outputs[0][0] = ShaftSpeedHz(t);
}

}  // namespace bt::twin
