// Every parameter of the bearing twin, grouped as the model is (docs/model.md).
//
// SI units throughout; accelerations at the sensor in g. Each struct has a default on every
// field and a Validate() that throws ConfigError("Struct::field = value; must be rule").
#pragma once

#include <string>
#include <vector>

#include "ingest/recording.h"

namespace bt::twin {

/// Lumped masses, stiffnesses and dampings of the Sawalhi–Randall 5-DoF model. Defaults:
/// Ruan et al. 2021 (after Mishra), a 6205 on the Ruan test bench.
struct StructureParameters {
  double shaft_mass_kg = 3.2638;               ///< m_s (shaft and inner race).
  double shaft_stiffness_n_per_m = 7.42e7;     ///< K_s.
  double shaft_damping_n_s_per_m = 1376.8;     ///< R_s.
  double pedestal_mass_kg = 6.638;             ///< m_p (pedestal and outer race).
  double pedestal_stiffness_n_per_m = 1.51e7;  ///< K_p.
  double pedestal_damping_n_s_per_m = 2210.7;  ///< R_p.
  double resonator_mass_kg = 1.0;              ///< m_r.
  /// sqrt(K_r/m_r)/2π. 15 kHz (K_r = 8.8826e9 N/m) is above the Nyquist frequency of 12 and
  /// 25.6 kHz recordings: the anti-alias filter then removes the resonance band itself.
  double resonator_frequency_hz = 15000.0;
  double resonator_damping_ratio = 0.05;  ///< R_r = 2ζ·sqrt(K_r·m_r) = 9424.8 N·s/m.
  double gravity_m_per_s2 = 9.80665;
  void Validate() const;
  double resonator_stiffness_n_per_m() const;
  double resonator_damping_n_s_per_m() const;
};

/// Hertzian ball–race contact.
struct ContactParameters {
  /// K_b in Q = K_b·δ^1.5 [N/m^1.5]; 0 = computed from the geometry (Harris [HarrisKotzalas],
  /// exact elliptic integrals; values in docs/model.md) with `groove_conformity`.
  double ball_stiffness_n_per_m1_5 = 0.0;
  double groove_conformity = 0.52;  ///< Groove radius / ball diameter, both races; (0.5, 0.6].
  double radial_clearance_m = 0.0;  ///< c in δ_j; 0 reproduces the seed paper.
  void Validate() const;
};

enum class DefectLocation { kNone, kOuterRace, kInnerRace, kBall };
/// kSmooth (default): raised-cosine entry and exit ramps over `ramp_fraction` of the span (C¹
/// force). kRectangular: full depth at once (the seed paper's profile); its edges are exposed as
/// root functions. kExtended (race defects): Sawalhi & Randall 2008 Part II, the ball rolls
/// down the entry edge (gradual de-stressing) and is re-stressed abruptly where it strikes the
/// exit edge (docs/model.md "Extended defects"); a ball defect uses the smooth profile.
enum class DefectProfile { kSmooth, kRectangular, kExtended };

struct DefectParameters {
  DefectLocation location = DefectLocation::kNone;
  double width_m = 1.0e-3;  ///< B: circumferential width of the spall.
  double depth_m = 0.6e-3;  ///< H: true depth; the depth felt is min(H, ball drop into B).
  /// Outer race: centre of the fixed window (default 3π/2, the bottom of the race = load-zone
  /// centre for a downward load). Inner race: centre at t = 0 (the window turns with θ_s).
  /// Ball: spin angle of the spall at t = 0.
  double angle_rad = 4.71238898038469;
  int ball_index = 0;  ///< Ball carrying a ball defect (0-based, < num_balls).
  DefectProfile profile = DefectProfile::kSmooth;
  double ramp_fraction = 0.2;  ///< kSmooth: entry and exit ramp length, fraction of the span.
  void Validate() const;
};

enum class SpeedProfile {
  kConstant,    ///< f(t) = f0.
  kRamp,        ///< f(t) = f0·min(1, t/T_ramp): the motor run-up.
  kTimeSeries,  ///< Linear interpolation of (speed_series_time_s, speed_series_hz), held at ends.
};

struct OperatingParameters {
  double shaft_speed_hz = 1750.0 / 60.0;  ///< f0 (set speed).
  SpeedProfile speed_profile = SpeedProfile::kConstant;
  double speed_ramp_s = 0.5;                ///< T_ramp for kRamp.
  std::vector<double> speed_series_time_s;  ///< Strictly increasing, for kTimeSeries.
  std::vector<double> speed_series_hz;      ///< >= 0, same length.
  /// Radial load [N], towards 6 o'clock. With `bearing_carries_load` it is the load the bearing
  /// carries (the ball loads sum to it at static equilibrium, the shaft supports carry only the
  /// shaft's weight; 0 = an unloaded bearing). Without, the seed's reading: a force on the
  /// shaft, shared by K_s and the bearing (docs/model.md "Load path").
  double radial_load_n = 900.0;
  /// Off by default until the update tests are re-baselined (docs/model.md "Load path").
  bool bearing_carries_load = false;
  double load_ramp_s = 0.0;  ///< 0 = applied from t = 0; else linear ramp.
  void Validate() const;
};

/// Effects the model-updating work fits later; each is off at its default.
struct EffectParameters {
  /// Random ball slip: each ball's angle gets an offset of this std, as a fraction of the
  /// ball spacing 2π/n, redrawn once per cage revolution and blended smoothly (1–2 % typical).
  double slip_std_fraction = 0.0;
  double unbalance_kg_m = 0.0;        ///< m·e: rotating force m·e·Ω² at 1× on the shaft.
  double misalignment_force_n = 0.0;  ///< Amplitude of a rotating 2× force on the shaft.
  double speed_fluctuation_fraction = 0.0;  ///< a in f(t)·(1 + a·sin(2π f_m t)).
  double speed_fluctuation_hz = 1.0;        ///< f_m.
  double load_modulation_index = 0.0;       ///< m in load·(1 + m·cos θ_s): ±f_r sidebands.
  double contact_angle_shift_rad = 0.0;     ///< Effective contact angle = geometry's + shift.
  double line_frequency_hz = 50.0;          ///< Electrical line interference at the sensor...
  std::vector<double> line_harmonic_amplitudes_g;  ///< ...harmonic k+1 amplitude [g]; empty = off.
  void Validate() const;
};

/// Hybrid noise added at the sensor: Gaussian white of std σ plus band-limited white noise of
/// two-sided PSD N0 for |f| ≤ B (variance 2·N0·B), independent per channel.
struct NoiseParameters {
  double gaussian_std_g = 0.02;
  double bandlimited_psd_g2_per_hz = 0.0;
  double bandwidth_hz = 1000.0;
  void Validate() const;
};

/// Which DoF each channel measures.
enum class SensorDof { kShaftX, kShaftY, kPedestalX, kPedestalY, kResonatorY };

struct SensorParameters {
  SensorDof horizontal_dof = SensorDof::kPedestalX;  ///< Housing, horizontal.
  SensorDof vertical_dof = SensorDof::kResonatorY;   ///< Housing, vertical (through resonator).
  /// Anti-alias low-pass cutoff as a fraction of fs (stopband edge at fs/2).
  double anti_alias_cutoff_fraction = 0.42;
  /// The internal rate is the smallest multiple M·fs (M >= 2) with ω_max·h <= this, where
  /// ω_max is the fastest linear mode (usually the resonator).
  double max_omega_step = 1.0;
  /// Sensitivity correction: each channel is gain × (acceleration + noise). 1 = the twin's g is
  /// the sensor's g; structure identification (src/identify) may set it by a level match.
  double gain = 1.0;
  void Validate() const;
};

struct TwinParameters {
  ingest::BearingGeometry geometry;  ///< Default: none (DefaultTwinParameters fills it).
  StructureParameters structure;
  ContactParameters contact;
  DefectParameters defect;
  OperatingParameters operating;
  EffectParameters effects;
  NoiseParameters noise;
  SensorParameters sensor;
  void Validate() const;
};

/// Parameters for a catalog bearing: "6205" (CWRU drive end), "6203" (Paderborn) or "uer204"
/// (XJTU-SY), with the structure defaults above. Throws ConfigError for other ids.
TwinParameters DefaultTwinParameters(const std::string& bearing_id);

/// K_b [N/m^1.5] of one ball between both races, Harris's point-contact formulas with exact
/// elliptic integrals. `groove_conformity` applies to both races.
double HertzBallStiffness(const ingest::BearingGeometry& geometry, double groove_conformity);

/// K_b actually used: contact.ball_stiffness_n_per_m1_5 if > 0, else HertzBallStiffness.
double EffectiveBallStiffness(const TwinParameters& p);

/// Kinematic fault frequencies of the twin at shaft speed f [Hz], with the effective contact
/// angle (geometry + effects.contact_angle_shift_rad), in orders of shaft speed.
struct FaultOrders {
  double ftf = 0, bpfo = 0, bpfi = 0, bsf_spin = 0;
};
FaultOrders TwinFaultOrders(const TwinParameters& p);

}  // namespace bt::twin
