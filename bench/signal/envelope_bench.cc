// Timing of the envelope spectrum and the fast kurtogram on a 32768-sample snapshot
// (XJTU-SY size: 1.28 s at 25.6 kHz). The signal is read from the file written by
// make_signal (the same file scipy_envelope.py reads), so both sides time the same input.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "signal/envelope.h"
#include "signal/kurtogram.h"

namespace {

constexpr double kFs = 25600.0;
constexpr double kBandLow = 2000.0, kBandHigh = 6000.0;

// Raw little-endian float64 samples; path from $BT_BENCH_SIGNAL (run.sh sets it).
const std::vector<double>& Snapshot() {
  static const std::vector<double> x = [] {
    const char* path = std::getenv("BT_BENCH_SIGNAL");
    if (!path) throw std::runtime_error("set BT_BENCH_SIGNAL to the signal file (see run.sh)");
    std::ifstream in(path, std::ios::binary);
    std::vector<double> v(32768);
    in.read(reinterpret_cast<char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
    if (in.gcount() != std::streamsize(v.size() * sizeof(double)))
      throw std::runtime_error(std::string("cannot read 32768 doubles from ") + path);
    return v;
  }();
  return x;
}

void BM_EnvelopeSpectrumGivenBand(benchmark::State& state) {
  const std::vector<double>& x = Snapshot();
  bt::signal::EnvelopeOptions o;
  o.band_low_hz = kBandLow;
  o.band_high_hz = kBandHigh;
  o.edge_fraction = 0.0;  // brick-wall, like the scipy reference's FFT band
  o.window = bt::signal::Window::kRectangular;
  for (auto _ : state) benchmark::DoNotOptimize(bt::signal::ComputeEnvelopeSpectrum(x, kFs, o));
}
BENCHMARK(BM_EnvelopeSpectrumGivenBand)->Unit(benchmark::kMicrosecond);

void BM_EnvelopeSpectrumDefaultOptionsGivenBand(benchmark::State& state) {
  const std::vector<double>& x = Snapshot();
  bt::signal::EnvelopeOptions o;  // Hann SES, raised-cosine edges
  o.band_low_hz = kBandLow;
  o.band_high_hz = kBandHigh;
  for (auto _ : state) benchmark::DoNotOptimize(bt::signal::ComputeEnvelopeSpectrum(x, kFs, o));
}
BENCHMARK(BM_EnvelopeSpectrumDefaultOptionsGivenBand)->Unit(benchmark::kMicrosecond);

void BM_FastKurtogram(benchmark::State& state) {
  const std::vector<double>& x = Snapshot();
  for (auto _ : state) benchmark::DoNotOptimize(bt::signal::FastKurtogram(x, kFs));
}
BENCHMARK(BM_FastKurtogram)->Unit(benchmark::kMillisecond);

void BM_EnvelopeSpectrumKurtogramBand(benchmark::State& state) {
  const std::vector<double>& x = Snapshot();
  bt::signal::EnvelopeOptions o;  // band (0, 0): fast kurtogram
  for (auto _ : state) benchmark::DoNotOptimize(bt::signal::ComputeEnvelopeSpectrum(x, kFs, o));
}
BENCHMARK(BM_EnvelopeSpectrumKurtogramBand)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
