#include "twin/components/accelerometer.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "twin/internal/dsp.h"

namespace bt::twin {
namespace {
constexpr double kStandardGravity = 9.80665;
}

Accelerometer::Accelerometer(double cutoff_fraction, const EffectParameters& effects,
                             std::string name)
    : Component(std::move(name)),
      cutoff_fraction_(cutoff_fraction),
      line_hz_((effects.Validate(), effects.line_frequency_hz)),
      line_amplitudes_g_(effects.line_harmonic_amplitudes_g) {
  SensorParameters check;
  check.anti_alias_cutoff_fraction = cutoff_fraction;
  check.Validate();
  set_sampled(true);
  acceleration_ = &DeclareInputPort("acceleration", 1, PortRate::kContinuous);
  noise_ = &DeclareInputPort("noise", 1, PortRate::kSampled);
  measurement_ = &DeclareOutputPort("measurement", 1, PortRate::kSampled);
}

int Accelerometer::FilterTaps(double cutoff_fraction, int decimation) {
  // Transition from the passband edge to fs/2, in cycles per internal sample.
  return internal::BlackmanTapsFor((0.5 - cutoff_fraction) / decimation);
}

void Accelerometer::CalcSampled(const SampledContext& context,
                                const std::vector<const Stream*>& inputs,
                                std::vector<Stream>* outputs) const {
  const Stream& acc = *inputs[0];
  const Stream& noise = *inputs[1];
  const int m = context.decimation;
  const long n_out = context.num_output_samples;
  const long n_in = acc.num_samples();
  BT_DEMAND(noise.num_samples() == n_out);
  BT_DEMAND(n_in >= (n_out - 1) * m + 1);
  const int taps = FilterTaps(cutoff_fraction_, m);
  const int half = (taps - 1) / 2;
  // Cutoff midway through the transition band.
  const std::vector<double> h = internal::DesignLowPass(0.5 * (cutoff_fraction_ + 0.5) / m, taps);

  const double* a = acc.values.data();

  Stream& out = (*outputs)[0];
  out.rate_hz = context.output_rate_hz;
  out.size = 1;
  out.values.resize(static_cast<std::size_t>(n_out));
  const double fs = context.output_rate_hz;
  for (long k = 0; k < n_out; ++k) {
    const long first = k * m - half;  // The window is centred on internal sample k·M.
    double y = 0;
    if (first >= 0 && first + taps <= n_in) {
      const double* ap = a + first;
      for (int i = 0; i < taps; ++i) y += h[i] * ap[i];
    } else {  // Near the ends: hold the first/last sample.
      for (int i = 0; i < taps; ++i) y += h[i] * a[std::clamp(first + i, 0L, n_in - 1)];
    }
    double v = y / kStandardGravity + noise.values[k];
    for (std::size_t hn = 0; hn < line_amplitudes_g_.size(); ++hn) {
      const double f = line_hz_ * static_cast<double>(hn + 1);
      if (f >= 0.5 * fs || line_amplitudes_g_[hn] == 0) continue;
      // Phase from the integer index keeps long runs exact.
      const double cycles = std::fmod(f * static_cast<double>(k) / fs, 1.0);
      v += line_amplitudes_g_[hn] * std::sin(2 * std::numbers::pi * cycles);
    }
    out.values[k] = v;
  }
}

}  // namespace bt::twin
