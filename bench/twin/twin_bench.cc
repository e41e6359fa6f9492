// Cost of the twin: wall seconds per simulated second for a 6205 with an outer-race defect,
// sampled at 25.6 kHz, with the fast integrator and the CVODE reference (bench/twin/RESULTS.md).
//
//   twin_bench                     Google Benchmark run (all benchmarks)
//   twin_bench --dump-params FILE  writes the benchmarked TwinParameters as JSON (the input of
//                                  bench/twin/scipy_twin.py), then exits
#include <benchmark/benchmark.h>

#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "twin/components/bearing.h"
#include "twin/components/hydraulic_load.h"
#include "twin/components/motor_shaft.h"
#include "twin/framework/diagram_builder.h"
#include "twin/internal/cvode_integrator.h"
#include "twin/simulate.h"
#include "twin/twin_parameters.h"
#include "twin/twin_parameters_json.h"

namespace bt::twin {
namespace {

constexpr double kFsHz = 25600.0;

// The benchmarked case: the 6205 defaults (1750 rpm, 900 N) with an outer-race spall at the
// default width/depth, smooth (C¹) profile unless `rectangular`.
TwinParameters BenchParameters(bool rectangular = false) {
  TwinParameters p = DefaultTwinParameters("6205");
  p.defect.location = DefectLocation::kOuterRace;
  if (rectangular) p.defect.profile = DefectProfile::kRectangular;
  return p;
}

SimOptions BenchOptions(IntegratorKind kind, double rtol, double duration_s) {
  SimOptions o;
  o.fs_hz = kFsHz;
  o.duration_s = duration_s;
  o.integrator.kind = kind;
  o.integrator.rtol = rtol;
  return o;
}

// Reports wall seconds per simulated second as "s_per_sim_s", plus the integrator's work.
void Report(benchmark::State& state, double simulated_s, const SimulationResult& r) {
  state.counters["s_per_sim_s"] = benchmark::Counter(
      simulated_s, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["steps_per_sim_s"] = static_cast<double>(r.stats.steps) / simulated_s;
  state.counters["rhs_per_sim_s"] = static_cast<double>(r.stats.rhs_evals) / simulated_s;
  state.counters["restarts_per_sim_s"] = static_cast<double>(r.stats.root_restarts) / simulated_s;
  state.counters["decimation"] = r.decimation;
}

// The full Simulate() path (integration + anti-alias filter + noise), as users run it.
void BM_Simulate(benchmark::State& state, IntegratorKind kind, double rtol, double duration_s,
                 bool rectangular) {
  const TwinParameters p = BenchParameters(rectangular);
  const SimOptions o = BenchOptions(kind, rtol, duration_s);
  SimulationResult r;
  for (auto _ : state) {
    r = SimulateWithStats(p, o);
    benchmark::DoNotOptimize(r.recording.channels.data());
  }
  Report(state, duration_s, r);
}

// Issue 11's twin: the bearing carries the load, extended profile, 3 kHz resonator (M = 2).
void BM_SimulateIssue11(benchmark::State& state, double duration_s) {
  TwinParameters p = BenchParameters();
  p.operating.bearing_carries_load = true;
  p.defect.profile = DefectProfile::kExtended;
  p.structure.resonator_frequency_hz = 3000;
  const SimOptions o = BenchOptions(IntegratorKind::kFast, 1e-4, duration_s);
  SimulationResult r;
  for (auto _ : state) {
    r = SimulateWithStats(p, o);
    benchmark::DoNotOptimize(r.recording.channels.data());
  }
  Report(state, duration_s, r);
}

// The mechanical diagram alone (motor, load, bearing: every continuous state of Simulate),
// integrated by CVODE with a chosen output mode at Simulate's internal rate. Used to pick
// CV_NORMAL vs CV_ONE_STEP + CVodeGetDky.
void BM_CvodeOutputMode(benchmark::State& state, internal::CvodeOutputMode mode, double rtol,
                        double duration_s) {
  const TwinParameters p = BenchParameters();
  const int m = ChooseDecimation(p, kFsHz);
  const double dt = 1.0 / (kFsHz * m);
  const long n = static_cast<long>(duration_s * kFsHz * m) + 1;
  DiagramBuilder builder;
  auto& motor = builder.Add<MotorShaft>(p.operating, p.effects);
  auto& load = builder.Add<HydraulicLoad>(p.operating.radial_load_n, p.operating.load_ramp_s);
  auto& bearing = builder.Add<Bearing>(p, 0, duration_s * p.operating.shaft_speed_hz + 2);
  builder.Connect(motor.shaft_speed_output(), bearing.shaft_speed_input());
  builder.Connect(load.radial_load_output(), bearing.radial_load_input());
  const std::unique_ptr<Diagram> diagram = builder.Build();
  internal::CvodeSettings settings;
  settings.rtol = rtol;
  IntegratorStats stats;
  double sink = 0;
  for (auto _ : state) {
    stats = internal::IntegrateCvode(
        *diagram, 0.0, dt, n, settings, mode,
        [&](long, double, const double* x, const double* xdot) { sink += x[3] + xdot[8]; });
    benchmark::DoNotOptimize(sink);
  }
  state.counters["s_per_sim_s"] = benchmark::Counter(
      duration_s, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["steps_per_sim_s"] = static_cast<double>(stats.steps) / duration_s;
  state.counters["rhs_per_sim_s"] = static_cast<double>(stats.rhs_evals) / duration_s;
}

// Spans: long enough that start-up (equilibrium solve, filter design) is negligible, short
// enough that the slowest case stays within a few seconds per repetition.
BENCHMARK_CAPTURE(BM_Simulate, fast, IntegratorKind::kFast, 1e-4, 1.0, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateIssue11, fast_issue11, 1.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, reference_rtol1e - 4, IntegratorKind::kReference, 1e-4, 0.25, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, reference_rtol1e - 6, IntegratorKind::kReference, 1e-6, 0.1, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, fast_rectangular, IntegratorKind::kFast, 1e-4, 1.0, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, reference_rtol1e - 4_rectangular, IntegratorKind::kReference, 1e-4,
                  0.25, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CvodeOutputMode, normal_rtol1e - 4, internal::CvodeOutputMode::kNormal, 1e-4,
                  0.25)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CvodeOutputMode, one_step_rtol1e - 4, internal::CvodeOutputMode::kOneStep,
                  1e-4, 0.25)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CvodeOutputMode, normal_rtol1e - 6, internal::CvodeOutputMode::kNormal, 1e-6,
                  0.1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CvodeOutputMode, one_step_rtol1e - 6, internal::CvodeOutputMode::kOneStep,
                  1e-6, 0.1)
    ->Unit(benchmark::kMillisecond);

int DumpParams(const char* path) {
  const nlohmann::json j = BenchParameters();
  nlohmann::json out = j;
  // What scipy_twin.py needs beyond TwinParameters, computed by the twin itself.
  out["_bench"] = {{"fs_hz", kFsHz},
                   {"decimation", ChooseDecimation(BenchParameters(), kFsHz)},
                   {"ball_stiffness_n_per_m1_5", EffectiveBallStiffness(BenchParameters())}};
  std::ofstream f(path);
  f << out.dump(2) << "\n";
  if (!f) {
    std::cerr << "twin_bench: cannot write " << path << "\n";
    return 5;
  }
  return 0;
}

}  // namespace
}  // namespace bt::twin

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--dump-params") == 0) {
    return bt::twin::DumpParams(argv[2]);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
