#include "twin/simulate.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "common/error.h"
#include "twin/components/accelerometer.h"
#include "twin/components/bearing.h"
#include "twin/components/hybrid_noise.h"
#include "twin/components/hydraulic_load.h"
#include "twin/components/motor_shaft.h"
#include "twin/framework/diagram_builder.h"
#include "twin/internal/dsp.h"

namespace bt::twin {
namespace {

// Stream ids of MixSeed, fixed so that adding a stream never changes the others.
constexpr std::uint64_t kSlipStream = 1;
constexpr std::uint64_t kHorizontalNoiseStream = 2;
constexpr std::uint64_t kVerticalNoiseStream = 3;

ingest::FaultType ToFaultType(DefectLocation l) {
  switch (l) {
    case DefectLocation::kNone:
      return ingest::FaultType::kNone;
    case DefectLocation::kOuterRace:
      return ingest::FaultType::kOuterRace;
    case DefectLocation::kInnerRace:
      return ingest::FaultType::kInnerRace;
    case DefectLocation::kBall:
      return ingest::FaultType::kBall;
  }
  return ingest::FaultType::kUnknown;
}

}  // namespace

void SimOptions::Validate() const {
  auto reject = [](const char* field, double v, const char* rule) {
    std::ostringstream os;
    os << "SimOptions::" << field << " = " << v << "; must be " << rule;
    throw ConfigError(os.str());
  };
  if (!(duration_s > 0) || !(duration_s <= 3600)) reject("duration_s", duration_s, "in (0, 3600]");
  if (!(fs_hz >= 100) || !(fs_hz <= 1e6)) reject("fs_hz", fs_hz, "in [100, 1e6]");
  if (!(discard_s >= 0) || !(discard_s <= 3600)) reject("discard_s", discard_s, "in [0, 3600]");
  integrator.Validate();
}

int ChooseDecimation(const TwinParameters& p, double fs_hz) {
  const auto& s = p.structure;
  // Fastest linear mode of the structure, and of shaft against pedestal on the contact
  // stiffness at the static load (dQ/dδ of the Stribeck-loaded ball times the n/2 loaded balls).
  double w2 = std::max({s.resonator_stiffness_n_per_m() / s.resonator_mass_kg,
                        s.shaft_stiffness_n_per_m / s.shaft_mass_kg,
                        s.pedestal_stiffness_n_per_m / s.pedestal_mass_kg});
  const double kb = EffectiveBallStiffness(p);
  // The bearing load: the declared one, or (seed reading) at most the load plus shaft weight.
  const double w = p.operating.radial_load_n +
                   (p.operating.bearing_carries_load ? 0.0 : s.shaft_mass_kg * s.gravity_m_per_s2);
  const double q = std::max(5 * w / p.geometry.num_balls, 1.0);
  const double k_ball = 1.5 * std::cbrt(kb * kb * q);  // 1.5·K_b^(2/3)·Q^(1/3).
  const double mu = s.shaft_mass_kg * s.pedestal_mass_kg / (s.shaft_mass_kg + s.pedestal_mass_kg);
  w2 = std::max(w2, 0.5 * p.geometry.num_balls * k_ball / mu);
  const double h_max = p.sensor.max_omega_step / std::sqrt(w2);
  return std::max(2, static_cast<int>(std::ceil(1.0 / (fs_hz * h_max) - 1e-9)));
}

SimulationResult SimulateWithStats(const TwinParameters& params, const SimOptions& options) {
  params.Validate();
  options.Validate();
  const double fs = options.fs_hz;
  const int m = ChooseDecimation(params, fs);
  const long n_discard = std::lround(options.discard_s * fs);
  const long n_keep = std::max(1L, std::lround(options.duration_s * fs));
  const long n_out = n_discard + n_keep;
  const int half = (Accelerometer::FilterTaps(params.sensor.anti_alias_cutoff_fraction, m) - 1) / 2;
  const long n_int = (n_out - 1) * m + 1 + half;  // The centred filter looks `half` ahead.
  const double dt_int = 1.0 / (fs * m);
  const double t_end = (n_int - 1) * dt_int;

  // Wiring (docs/model.md "ports").
  DiagramBuilder builder;
  auto& motor = builder.Add<MotorShaft>(params.operating, params.effects);
  auto& load =
      builder.Add<HydraulicLoad>(params.operating.radial_load_n, params.operating.load_ramp_s);
  const double max_cage_revs = motor.MaxShaftSpeedHz() * t_end * 0.5 + 1;
  auto& bearing =
      builder.Add<Bearing>(params, internal::MixSeed(options.seed, kSlipStream), max_cage_revs);
  auto& noise_h = builder.Add<HybridNoise>(params.noise, kHorizontalNoiseStream, "noise_h");
  auto& noise_v = builder.Add<HybridNoise>(params.noise, kVerticalNoiseStream, "noise_v");
  auto& sensor_h = builder.Add<Accelerometer>(params.sensor.anti_alias_cutoff_fraction,
                                              params.effects, "sensor_h");
  auto& sensor_v = builder.Add<Accelerometer>(params.sensor.anti_alias_cutoff_fraction,
                                              params.effects, "sensor_v");
  builder.Connect(motor.shaft_speed_output(), bearing.shaft_speed_input());
  builder.Connect(load.radial_load_output(), bearing.radial_load_input());
  builder.Connect(bearing.dof_acceleration_output(params.sensor.horizontal_dof),
                  sensor_h.acceleration_input());
  builder.Connect(bearing.dof_acceleration_output(params.sensor.vertical_dof),
                  sensor_v.acceleration_input());
  builder.Connect(noise_h.noise_output(), sensor_h.noise_input());
  builder.Connect(noise_v.noise_output(), sensor_v.noise_input());
  const std::unique_ptr<Diagram> diagram = builder.Build();

  // Record every continuous port the sensors read, at the internal rate.
  const auto& ports = diagram->recorded_ports();
  std::vector<Stream> recorded(ports.size());
  for (std::size_t i = 0; i < ports.size(); ++i) {
    recorded[i].rate_hz = fs * m;
    recorded[i].size = ports[i]->size();
    recorded[i].values.resize(static_cast<std::size_t>(n_int) * ports[i]->size());
  }
  const Diagram& d = *diagram;
  SimulationResult result;
  result.stats =
      Integrate(d, 0.0, dt_int, n_int, options.integrator,
                [&](long k, double t, const double* x, const double* xdot) {
                  for (std::size_t i = 0; i < ports.size(); ++i) {
                    d.EvalContinuousOutput(*ports[i], t, x, xdot,
                                           recorded[i].values.data() + k * recorded[i].size);
                  }
                });

  SampledContext ctx;
  ctx.output_rate_hz = fs;
  ctx.internal_rate_hz = fs * m;
  ctx.decimation = m;
  ctx.num_output_samples = n_out;
  ctx.seed = options.seed;
  const Diagram::SampledResult streams = d.RunSampled(ctx, std::move(recorded));

  ingest::Recording& rec = result.recording;
  rec.sample_rate_hz = fs;
  rec.time_s = 0;
  rec.condition.shaft_speed_hz = params.operating.shaft_speed_hz;
  rec.condition.radial_load_n = params.operating.radial_load_n;
  rec.bearing = params.geometry;
  rec.fault = ToFaultType(params.defect.location);
  rec.source_file = "";
  for (auto [name, port] : {std::pair{"horizontal", &sensor_h.measurement_output()},
                            std::pair{"vertical", &sensor_v.measurement_output()}}) {
    const Stream& s = streams.at(*port);
    ingest::Channel ch;
    ch.name = name;
    ch.unit = "g";
    ch.samples.assign(s.values.begin() + n_discard, s.values.end());
    if (params.sensor.gain != 1.0)
      for (double& v : ch.samples) v *= params.sensor.gain;
    rec.channels.push_back(std::move(ch));
  }
  result.decimation = m;
  result.internal_rate_hz = fs * m;
  result.ball_stiffness = bearing.ball_stiffness();
  return result;
}

ingest::Recording Simulate(const TwinParameters& params, const SimOptions& options) {
  return SimulateWithStats(params, options).recording;
}

}  // namespace bt::twin
