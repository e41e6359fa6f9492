// The residual functor of the exponential laws, in the scaled variables the solver works in.
//
// Scaled variables (docs/fit.md §4): τ = (t − t0)/Δ with t0 = t_min and Δ = t_max − t_min, so
// τ ∈ [0, 1] even when t reaches 1e5 s; ỹ = y / y_ref with y_ref = max |y|. The working
// parameters x = (a, k, φ̃) are O(1):
//   ỹ(τ) = φ̃ + exp(a + k·τ)       (φ̃ only when the law has an offset)
// so the amplitude exp(a) is positive by construction. They map back to physical units by
//   c1 = k/Δ,   ln c0 = ln y_ref + a − k·t0/Δ,   φ = y_ref·φ̃.
#pragma once

#include <cmath>

namespace bt::fit::internal {

/// Largest exponent a + k·τ the model accepts. Beyond it, or when the standardized residual
/// overflows, the residual is reported as not evaluable, so the solver rejects the step
/// instead of producing inf.
inline constexpr double kMaxExponent = 700.0;

/// One observation's standardized residual u = (ỹ − model)·inv_sd, where inv_sd = 1/(s̃·w) with
/// s̃ the noise scale in ỹ units and w the observation's relative weight (1 for the seed law;
/// θ·exp(β·t) for the Gebraeel law's multiplicative noise).
/// kNumParams = 2: x = (a, k); 3: x = (a, k, φ̃).
template <int kNumParams>
class ExponentialResidual {
  static_assert(kNumParams == 2 || kNumParams == 3);

 public:
  ExponentialResidual(double tau, double y_scaled, double inv_sd)
      : tau_(tau), y_scaled_(y_scaled), inv_sd_(inv_sd) {}

  template <typename T>
  bool operator()(const T* const x, T* residual) const {
    using std::exp;
    const T exponent = x[0] + x[1] * tau_;
    if (exponent > T(kMaxExponent)) return false;
    T model = exp(exponent);
    if constexpr (kNumParams == 3) model += x[2];
    residual[0] = (T(y_scaled_) - model) * inv_sd_;
    using std::isfinite;
    return isfinite(residual[0]);  // ceres::isfinite for Jets, found by ADL.
  }

 private:
  const double tau_;
  const double y_scaled_;
  const double inv_sd_;
};

}  // namespace bt::fit::internal
