// The effect library: twin extensions the update loop may add (docs/update.md §2).
//
// Each effect is a set of EffectParameters (or operating/structure) fields of the twin, with
// bounds and units, the residual signature it explains, and a data-driven initial estimate.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "twin/twin_parameters.h"
#include "update/residual.h"

namespace bt::update {

enum class EffectKind {
  kSpeedError,        ///< True speed = declared · ratio.
  kSlip,              ///< Random ball slip (twin EffectParameters::slip_std_fraction).
  kContactAngle,      ///< Effective contact angle (moves outer and inner lines apart).
  kLoadModulation,    ///< Load-zone modulation at 1× (sidebands ±f_r).
  kUnbalance,         ///< Rotating 1× force m·e·Ω².
  kMisalignment,      ///< Rotating 2× force.
  kResonance,         ///< Structural resonance frequency.
  kLineFrequency,     ///< Electrical line interference at the sensor.
  kSpeedFluctuation,  ///< f(t)·(1 + a·sin 2π f_m t).
};
/// "speed_error", "slip", "contact_angle", "load_modulation", "unbalance", "misalignment",
/// "resonance", "line_frequency", "speed_fluctuation".
const char* EffectName(EffectKind kind);
/// Inverse of EffectName; ConfigError listing the names.
EffectKind ParseEffect(const std::string& name);
std::vector<EffectKind> AllEffects();

struct ParameterSpec {
  std::string name;  ///< e.g. "speed_ratio".
  std::string unit;  ///< "1", "kg*m", "N", "Hz", "rad", "g".
  double lower = 0.0;
  double upper = 0.0;
  /// False for a parameter that only shapes the effect (the line frequency, the fluctuation
  /// rate): the significance check asks a strength parameter to exclude its null.
  bool strength = true;
};

/// How the ranking brackets the search of an effect's first parameter (docs/update.md §2).
enum class SearchRange {
  kWhole,           ///< The whole [lower, upper].
  kAroundEstimate,  ///< The initial estimate ± search_half_width.
  /// A coarse estimate bracketed together with the current value:
  /// [0.6·min(x0, now), 1.6·max(x0, min(now, upper))].
  kWithCurrent,
  /// Linear in a force: a probe simulation at the initial estimate is scaled to the measured
  /// excess of shaft order probe_shaft_order (0 = 1×), then [0.2, 3]× the scaled value.
  kProbeScaled,
};

struct EffectSpec {
  EffectKind kind = EffectKind::kSpeedError;
  std::string signature;              ///< What the effect leaves in the residual.
  std::vector<ParameterSpec> params;  ///< Bounds for a twin at fs_hz (resonance, lines).
  /// Parameters that are set from the data in closed form and not refitted (line amplitudes).
  bool closed_form = false;
  /// The residual groups the effect's signature lives in: an accepted effect must take most
  /// of its gain there, not from terms that no effect of the library stands for (§3.6).
  std::vector<TermGroup> explains;
  SearchRange search = SearchRange::kWhole;
  double search_half_width = 0.0;     ///< kAroundEstimate.
  std::size_t probe_shaft_order = 0;  ///< kProbeScaled: index into Signature::shaft.
};

/// The spec of an effect for records sampled at fs_hz.
EffectSpec GetEffectSpec(EffectKind kind, double fs_hz);

/// The ranking's bracket [*lo, *hi] for the first parameter, from its initial estimate x0 (for
/// kProbeScaled, the probe-scaled estimate) and the value `now` the twin has (CurrentValues).
void SearchBracket(const EffectSpec& spec, double x0, double now, double* lo, double* hi);

/// Half width of the 95% interval of parameter i of a closed-form effect with values v, from
/// the measured signature (a line frequency is known to 0.5/T, an amplitude to 2× its floor).
double ClosedFormHalfWidth(const EffectSpec& spec, std::size_t i, const std::vector<double>& v,
                           const Signature& measured);

/// Writes the effect's parameter values into `p` (values in the spec's order and units).
void ApplyEffect(EffectKind kind, const std::vector<double>& values, twin::TwinParameters* p);

/// The effect's parameter values that `p` already has (its "null": adding the effect with
/// these values changes nothing; speed_ratio 1).
std::vector<double> CurrentValues(EffectKind kind, const twin::TwinParameters& p);

/// Whether the measured signature holds what the effect would explain (e.g. unbalance needs
/// a detected 1× line; slip and load modulation need a fault family).
bool EffectApplicable(EffectKind kind, const Signature& measured);

/// The data-driven starting value of the effect's parameters, from the measured signature and
/// the current twin's signature (e.g. the speed ratio from the shaft orders). The caller may
/// refine it by simulation (update.h). `current` holds the twin parameters the effect would
/// be added to.
std::vector<double> InitialEstimate(EffectKind kind, const Signature& measured,
                                    const Signature& twin, const twin::TwinParameters& current);

/// The twin's kinematic fault fundamental and sideband spacing for a family, at its own speed
/// and effective contact angle (used as the twin's SignatureContext).
void TwinFamilyLines(const twin::TwinParameters& p, Family family, double* fundamental_hz,
                     double* sideband_spacing_hz);

}  // namespace bt::update
