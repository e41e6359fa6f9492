#include "twin/components/hybrid_noise.h"

#include <algorithm>
#include <cmath>

#include "twin/internal/dsp.h"

namespace bt::twin {

HybridNoise::HybridNoise(const NoiseParameters& params, std::uint64_t stream_id, std::string name)
    : Component(std::move(name)), params_((params.Validate(), params)), stream_id_(stream_id) {
  set_sampled(true);
  noise_ = &DeclareOutputPort("noise", 1, PortRate::kSampled);
}

void HybridNoise::CalcSampled(const SampledContext& context,
                              const std::vector<const Stream*>& /*inputs*/,
                              std::vector<Stream>* outputs) const {
  const long n = context.num_output_samples;
  const double fs = context.output_rate_hz;
  Stream& out = (*outputs)[0];
  out.rate_hz = fs;
  out.size = 1;
  out.values.assign(static_cast<std::size_t>(n), 0.0);
  internal::GaussianSource white(internal::MixSeed(context.seed, 2 * stream_id_));
  if (params_.gaussian_std_g > 0) {
    for (double& v : out.values) v = params_.gaussian_std_g * white.Next();
  }
  if (params_.bandlimited_psd_g2_per_hz > 0) {
    internal::GaussianSource band(internal::MixSeed(context.seed, 2 * stream_id_ + 1));
    const double sigma_w = std::sqrt(params_.bandlimited_psd_g2_per_hz * fs);
    const double cutoff = params_.bandwidth_hz / fs;
    if (cutoff >= 0.5) {  // The band covers all of [0, fs/2]: plain white noise.
      for (double& v : out.values) v += sigma_w * band.Next();
      return;
    }
    const int taps = std::min(internal::BlackmanTapsFor(0.25 * cutoff), 8191);
    std::vector<double> h = internal::DesignLowPass(cutoff, taps);
    // Windowed sinc with unit DC gain keeps the in-band PSD at N0.
    std::vector<double> w(static_cast<std::size_t>(n + taps - 1));
    for (double& v : w) v = sigma_w * band.Next();
    for (long k = 0; k < n; ++k) {
      double acc = 0;
      const double* wp = w.data() + k;
      for (int i = 0; i < taps; ++i) acc += h[i] * wp[i];
      out.values[k] += acc;
    }
  }
}

}  // namespace bt::twin
