// A housing accelerometer: one DoF of the bearing, anti-aliased and decimated to fs.
#pragma once

#include <vector>

#include "twin/framework/component.h"
#include "twin/twin_parameters.h"

namespace bt::twin {

/// y(k) = (h ∗ a)(k·M)/g0 + Σ_h A_h·sin(2π·h·f_line·t_k) + noise(k),  t_k = k/fs.
/// a is the acceleration of the DoF wired to the input (e.g. the bearing's
/// "accel_resonator_y"), sampled at the internal rate M·fs; h is
/// a zero-phase (centred) Blackman low-pass with passband edge cutoff_fraction·fs and
/// stopband edge fs/2; edges are padded with the first/last sample. Line harmonics at or above
/// fs/2 are left out (a real anti-alias filter would remove them too). g0 = 9.80665 m/s².
/// Inputs: "acceleration" [m/s²] (size 1, continuous), "noise" [g] (size 1, sampled).
/// Outputs: "measurement" [g], size 1, sampled at fs.
class Accelerometer final : public Component {
 public:
  Accelerometer(double cutoff_fraction, const EffectParameters& effects,
                std::string name = "accelerometer");
  const InputPort& acceleration_input() const { return *acceleration_; }
  const InputPort& noise_input() const { return *noise_; }
  const OutputPort& measurement_output() const { return *measurement_; }

  /// Taps of the anti-alias filter at decimation M (odd; half of them past the last sample
  /// are needed at the internal rate).
  static int FilterTaps(double cutoff_fraction, int decimation);

  void CalcSampled(const SampledContext& context, const std::vector<const Stream*>& inputs,
                   std::vector<Stream>* outputs) const override;

 private:
  const double cutoff_fraction_;
  const double line_hz_;
  const std::vector<double> line_amplitudes_g_;
  const InputPort* acceleration_ = nullptr;
  const InputPort* noise_ = nullptr;
  const OutputPort* measurement_ = nullptr;
};

}  // namespace bt::twin
