#include "twin/components/hydraulic_load.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"

namespace bt::twin {

HydraulicLoad::HydraulicLoad(double radial_load_n, double ramp_s)
    : Component("hydraulic_load"), radial_load_n_(radial_load_n), ramp_s_(ramp_s) {
  if (!(radial_load_n >= 0) || !std::isfinite(radial_load_n) || !(ramp_s >= 0) ||
      !std::isfinite(ramp_s)) {
    std::ostringstream os;
    os << "HydraulicLoad: radial_load_n = " << radial_load_n << ", ramp_s = " << ramp_s
       << "; both must be finite and >= 0";
    throw ConfigError(os.str());
  }
  radial_load_ = &DeclareOutputPort("radial_load", 1, PortRate::kContinuous);
}

double HydraulicLoad::RadialLoadN(double t) const {
  if (ramp_s_ > 0 && t < ramp_s_) return radial_load_n_ * std::max(0.0, t) / ramp_s_;
  return radial_load_n_;
}

void HydraulicLoad::CalcContinuous(double t, const double* /*x*/, const double* const* /*inputs*/,
                                   double* const* outputs, double* /*xdot*/) const {
  outputs[0][0] = RadialLoadN(t);
}

}  // namespace bt::twin
