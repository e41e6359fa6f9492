// Measurement and environment noise of the seed paper's hybrid noise block.
#pragma once

#include <cstdint>

#include "twin/framework/component.h"
#include "twin/twin_parameters.h"

namespace bt::twin {

/// n(k) = σ·z(k) + b(k): z standard normal white; b band-limited white noise with two-sided
/// PSD N0 [g²/Hz] for |f| ≤ B and 0 beyond (variance 2·N0·B), made by low-pass filtering
/// white noise of variance N0·fs (Blackman-windowed sinc, cutoff B, transition B/4).
/// Seeded by MixSeed(context.seed, stream_id): same seed, same noise, bit for bit.
/// Outputs: "noise" [g], size 1, sampled at fs.
class HybridNoise final : public Component {
 public:
  HybridNoise(const NoiseParameters& params, std::uint64_t stream_id, std::string name = "noise");
  const OutputPort& noise_output() const { return *noise_; }

  void CalcSampled(const SampledContext& context, const std::vector<const Stream*>& inputs,
                   std::vector<Stream>* outputs) const override;

 private:
  const NoiseParameters params_;
  const std::uint64_t stream_id_;
  const OutputPort* noise_ = nullptr;
};

}  // namespace bt::twin
