#include "update/effects.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "common/robust_stats.h"

namespace bt::update {
namespace {

bool AnyDetected(const std::vector<Line>& lines) {
  return std::any_of(lines.begin(), lines.end(), [](const Line& l) { return l.detected; });
}

// r = d·cos φ / D that gives the measured order of a family.
double RatioForOrder(Family family, double order, const ingest::BearingGeometry& g) {
  const double n = g.num_balls;
  switch (family) {
    case Family::kBpfo:
      return 1 - 2 * order / n;
    case Family::kBpfi:
      return 2 * order / n - 1;
    case Family::kBsf2x: {
      // bsf_2x = (D/d)(1 − r²).
      const double q = 1 - order * g.ball_diameter_m / g.pitch_diameter_m;
      return q > 0 ? std::sqrt(q) : 0.0;
    }
    case Family::kNone:
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

const char* EffectName(EffectKind k) {
  switch (k) {
    case EffectKind::kSpeedError:
      return "speed_error";
    case EffectKind::kSlip:
      return "slip";
    case EffectKind::kContactAngle:
      return "contact_angle";
    case EffectKind::kLoadModulation:
      return "load_modulation";
    case EffectKind::kUnbalance:
      return "unbalance";
    case EffectKind::kMisalignment:
      return "misalignment";
    case EffectKind::kResonance:
      return "resonance";
    case EffectKind::kLineFrequency:
      return "line_frequency";
    case EffectKind::kSpeedFluctuation:
      return "speed_fluctuation";
  }
  return "?";
}

std::vector<EffectKind> AllEffects() {
  return {EffectKind::kSpeedError,     EffectKind::kSlip,          EffectKind::kContactAngle,
          EffectKind::kLoadModulation, EffectKind::kUnbalance,     EffectKind::kMisalignment,
          EffectKind::kResonance,      EffectKind::kLineFrequency, EffectKind::kSpeedFluctuation};
}

EffectKind ParseEffect(const std::string& name) {
  std::string names;
  for (EffectKind k : AllEffects()) {
    if (name == EffectName(k)) return k;
    names += (names.empty() ? "" : ", ") + std::string(EffectName(k));
  }
  throw ConfigError("unknown effect '" + name + "'; must be one of " + names);
}

EffectSpec GetEffectSpec(EffectKind kind, double fs_hz) {
  EffectSpec s;
  s.kind = kind;
  switch (kind) {
    case EffectKind::kSpeedError:
      s.signature = "all shaft-locked lines (shaft orders and fault lines) scale together";
      s.explains = {TermGroup::kFaultFrequency, TermGroup::kShaftFrequency};
      s.params = {{"speed_ratio", "1", 0.95, 1.05}};
      s.search = SearchRange::kAroundEstimate;  // The shaft orders pin the ratio.
      s.search_half_width = 0.003;
      break;
    case EffectKind::kSlip:
      s.signature =
          "fault harmonics smeared: their floor rises and the higher harmonics fade; "
          "shaft lines stay put";
      s.explains = {TermGroup::kFaultLevel, TermGroup::kFaultFloor};
      s.params = {{"slip_std_fraction", "1", 0.0, 0.05}};
      break;
    case EffectKind::kContactAngle:
      s.signature =
          "outer- and inner-race lines move in opposite directions (BPFO + BPFI = n·f_r "
          "stays); shaft lines stay put";
      // Shift >= 0: for the zero-angle catalog bearings cos is even, so −φ and +φ are the same
      // twin and a symmetric range would make every interval hold 0.
      s.explains = {TermGroup::kFaultFrequency};
      s.params = {{"contact_angle_shift_rad", "rad", 0.0, 0.35}};
      s.search = SearchRange::kAroundEstimate;  // Inverted from the fault order.
      s.search_half_width = 0.06;
      break;
    case EffectKind::kLoadModulation:
      s.signature = "sidebands at ±f_r around the fault harmonics (±FTF around ball lines)";
      s.explains = {TermGroup::kSideband};
      s.params = {{"load_modulation_index", "1", 0.0, 0.9}};
      break;
    case EffectKind::kUnbalance:
      s.signature = "a 1× shaft line (rotating force m·e·Ω²)";
      s.explains = {TermGroup::kShaftLevel, TermGroup::kShaftFrequency};
      s.params = {{"unbalance_kg_m", "kg*m", 0.0, 0.05}};
      s.search = SearchRange::kProbeScaled;
      s.probe_shaft_order = 0;
      break;
    case EffectKind::kMisalignment:
      s.signature = "a 2× shaft line";
      s.explains = {TermGroup::kShaftLevel, TermGroup::kShaftFrequency};
      s.params = {{"misalignment_force_n", "N", 0.0, 5000.0}};
      s.search = SearchRange::kProbeScaled;
      s.probe_shaft_order = 1;
      break;
    case EffectKind::kResonance:
      s.signature = "the band energies and the spectral centroid move (the envelope band's centre)";
      s.explains = {TermGroup::kBandEnergy, TermGroup::kResonance};
      s.params = {{"resonator_frequency_hz", "Hz", 300.0, 0.45 * fs_hz}};
      // The smoothed-spectrum peak is coarse (100 Hz cells, and the twin's transfer shapes
      // it): bracket it together with the current resonator frequency.
      s.search = SearchRange::kWithCurrent;
      break;
    case EffectKind::kLineFrequency:
      s.signature = "fixed lines at 50 or 60 Hz and harmonics that do not follow speed";
      s.explains = {TermGroup::kElectricalLine};
      s.params = {{"line_frequency_hz", "Hz", 45.0, 65.0, /*strength=*/false},
                  {"line_amplitude_1_g", "g", 0.0, 10.0},
                  {"line_amplitude_2_g", "g", 0.0, 10.0},
                  {"line_amplitude_3_g", "g", 0.0, 10.0}};
      s.closed_form = true;
      break;
    case EffectKind::kSpeedFluctuation:
      s.signature = "line width (floor around each harmonic) grows with harmonic order";
      s.explains = {TermGroup::kFaultFloor, TermGroup::kShaftLevel};
      s.params = {{"speed_fluctuation_fraction", "1", 0.0, 0.03},
                  {"speed_fluctuation_hz", "Hz", 0.2, 10.0, /*strength=*/false}};
      break;
  }
  return s;
}

void SearchBracket(const EffectSpec& spec, double x0, double now, double* lo, double* hi) {
  *lo = spec.params[0].lower;
  *hi = spec.params[0].upper;
  switch (spec.search) {
    case SearchRange::kWhole:
      break;
    case SearchRange::kAroundEstimate:
      *lo = std::max(*lo, x0 - spec.search_half_width);
      *hi = std::min(*hi, x0 + spec.search_half_width);
      break;
    case SearchRange::kWithCurrent:
      *lo = std::max(*lo, 0.6 * std::min(x0, now));
      *hi = std::min(*hi, 1.6 * std::max(x0, std::min(now, *hi)));
      break;
    case SearchRange::kProbeScaled:
      *lo = 0.2 * x0;
      *hi = std::min(*hi, 3.0 * x0);
      break;
  }
}

double ClosedFormHalfWidth(const EffectSpec& spec, std::size_t i, const std::vector<double>& v,
                           const Signature& measured) {
  if (spec.kind != EffectKind::kLineFrequency) return 0.0;
  // Additive lines: the measured line is known to within its noise floor, its frequency to
  // half a bin.
  if (i == 0) return 0.5 / std::max(measured.duration_s, 1e-9);
  double half = 0;
  for (const Line& l : measured.line) {
    if (std::abs(l.expected_hz - v[0] * static_cast<double>(i)) < 2.0) half = 2 * l.floor;
  }
  return half;
}

void ApplyEffect(EffectKind kind, const std::vector<double>& v, twin::TwinParameters* p) {
  const EffectSpec spec = GetEffectSpec(kind, 1e9);
  BT_DEMAND(v.size() == spec.params.size());
  auto& e = p->effects;
  switch (kind) {
    case EffectKind::kSpeedError:
      p->operating.shaft_speed_hz *= v[0];
      break;
    case EffectKind::kSlip:
      e.slip_std_fraction = v[0];
      break;
    case EffectKind::kContactAngle:
      e.contact_angle_shift_rad = v[0];
      break;
    case EffectKind::kLoadModulation:
      e.load_modulation_index = v[0];
      break;
    case EffectKind::kUnbalance:
      e.unbalance_kg_m = v[0];
      break;
    case EffectKind::kMisalignment:
      e.misalignment_force_n = v[0];
      break;
    case EffectKind::kResonance:
      p->structure.resonator_frequency_hz = v[0];
      break;
    case EffectKind::kLineFrequency:
      e.line_frequency_hz = v[0];
      e.line_harmonic_amplitudes_g = {v[1], v[2], v[3]};
      break;
    case EffectKind::kSpeedFluctuation:
      e.speed_fluctuation_fraction = v[0];
      e.speed_fluctuation_hz = v[1];
      break;
  }
}

std::vector<double> CurrentValues(EffectKind kind, const twin::TwinParameters& p) {
  const auto& e = p.effects;
  switch (kind) {
    case EffectKind::kSpeedError:
      return {1.0};
    case EffectKind::kSlip:
      return {e.slip_std_fraction};
    case EffectKind::kContactAngle:
      return {e.contact_angle_shift_rad};
    case EffectKind::kLoadModulation:
      return {e.load_modulation_index};
    case EffectKind::kUnbalance:
      return {e.unbalance_kg_m};
    case EffectKind::kMisalignment:
      return {e.misalignment_force_n};
    case EffectKind::kResonance:
      return {p.structure.resonator_frequency_hz};
    case EffectKind::kLineFrequency: {
      std::vector<double> v = {e.line_frequency_hz, 0, 0, 0};
      for (std::size_t i = 0; i < std::min<std::size_t>(3, e.line_harmonic_amplitudes_g.size());
           ++i)
        v[i + 1] = e.line_harmonic_amplitudes_g[i];
      return v;
    }
    case EffectKind::kSpeedFluctuation:
      return {e.speed_fluctuation_fraction, e.speed_fluctuation_hz};
  }
  return {};
}

bool EffectApplicable(EffectKind kind, const Signature& m) {
  const bool fault = m.context.family != Family::kNone && AnyDetected(m.fault);
  switch (kind) {
    case EffectKind::kSpeedError:
      return fault || AnyDetected(m.shaft);
    case EffectKind::kSlip:
    case EffectKind::kContactAngle:
    case EffectKind::kLoadModulation:
      return fault;
    case EffectKind::kUnbalance:
      return !m.shaft.empty() && m.shaft[0].detected;
    case EffectKind::kMisalignment:
      return m.shaft.size() > 1 && m.shaft[1].detected;
    case EffectKind::kResonance:
      return true;
    case EffectKind::kLineFrequency:
      return AnyDetected(m.line);
    case EffectKind::kSpeedFluctuation:
      return fault || AnyDetected(m.shaft);
  }
  return false;
}

void TwinFamilyLines(const twin::TwinParameters& p, Family family, double* f0, double* spacing) {
  const twin::FaultOrders o = twin::TwinFaultOrders(p);
  const double fr = p.operating.shaft_speed_hz;
  switch (family) {
    case Family::kBpfo:
      *f0 = o.bpfo * fr;
      *spacing = fr;
      break;
    case Family::kBpfi:
      *f0 = o.bpfi * fr;
      *spacing = fr;
      break;
    case Family::kBsf2x:
      *f0 = 2 * o.bsf_spin * fr;
      *spacing = o.ftf * fr;
      break;
    case Family::kNone:
      *f0 = 0;
      *spacing = 0;
      break;
  }
}

std::vector<double> InitialEstimate(EffectKind kind, const Signature& m, const Signature& t,
                                    const twin::TwinParameters& current) {
  const EffectSpec spec = GetEffectSpec(kind, m.fs_hz);
  auto clamp = [&](std::size_t i, double v) {
    if (!std::isfinite(v)) v = 0.5 * (spec.params[i].lower + spec.params[i].upper);
    return std::clamp(v, spec.params[i].lower, spec.params[i].upper);
  };
  const double fr = current.operating.shaft_speed_hz;
  switch (kind) {
    case EffectKind::kSpeedError: {
      // The shaft orders pin the speed; without them, the fault fundamental (then the speed
      // is confounded with the contact angle, which the loop reports).
      std::vector<double> ratios;
      for (std::size_t k = 0; k < m.shaft.size(); ++k) {
        if (m.shaft[k].detected) ratios.push_back(m.shaft[k].frequency_hz / ((k + 1) * fr));
      }
      if (ratios.empty() && !m.fault.empty() && m.fault[0].detected) {
        double f0 = 0, sp = 0;
        TwinFamilyLines(current, m.context.family, &f0, &sp);
        ratios.push_back(m.fault[0].frequency_hz / f0);
      }
      // The speed effect multiplies the current speed, which may already carry a ratio.
      return {clamp(0, FiniteMedian(ratios))};
    }
    case EffectKind::kContactAngle: {
      // Invert the family's order for r = d·cos φ/D at the current speed.
      std::vector<double> orders;
      for (std::size_t k = 0; k < m.fault.size(); ++k) {
        if (m.fault[k].detected) orders.push_back(m.fault[k].frequency_hz / ((k + 1) * fr));
      }
      const double r = RatioForOrder(m.context.family, FiniteMedian(orders), current.geometry);
      const double c = r * current.geometry.pitch_diameter_m / current.geometry.ball_diameter_m;
      const double phi = std::acos(std::clamp(c, -1.0, 1.0));
      return {clamp(0, phi - current.geometry.contact_angle_rad)};
    }
    case EffectKind::kResonance:
      return {clamp(0, m.resonance_peak_hz)};
    case EffectKind::kLineFrequency: {
      // The family (50 or 60 Hz) with the larger measured level above the twin's; the
      // amplitudes are the measured line amplitudes (interference adds to the vibration).
      double best_base = 50, best_level = -1;
      for (double base : {50.0, 60.0}) {
        double level = 0;
        for (std::size_t i = 0; i < m.line.size(); ++i) {
          const double h = m.line[i].expected_hz / base;
          if (std::abs(h - std::round(h)) > 1e-9 || !m.line[i].detected) continue;
          level += m.line[i].amplitude;
        }
        if (level > best_level) {
          best_level = level;
          best_base = base;
        }
      }
      std::vector<double> v = {best_base, 0, 0, 0};
      double freq_sum = 0, weight = 0;
      for (std::size_t i = 0; i < m.line.size(); ++i) {
        const double h = m.line[i].expected_hz / best_base;
        const int hi = static_cast<int>(std::lround(h));
        if (std::abs(h - hi) > 1e-9 || hi < 1 || hi > 3 || !m.line[i].detected) continue;
        const double twin_a = i < t.line.size() ? t.line[i].amplitude : 0.0;
        const double a2 = m.line[i].amplitude * m.line[i].amplitude -
                          (std::isfinite(twin_a) ? twin_a * twin_a : 0.0);
        v[static_cast<std::size_t>(hi)] = a2 > 0 ? std::sqrt(a2) : 0.0;
        freq_sum += m.line[i].frequency_hz / hi * m.line[i].amplitude;
        weight += m.line[i].amplitude;
      }
      if (weight > 0) v[0] = freq_sum / weight;
      for (std::size_t i = 0; i < v.size(); ++i) v[i] = clamp(i, v[i]);
      return v;
    }
    case EffectKind::kSlip:
      return {0.01};
    case EffectKind::kLoadModulation:
      return {0.2};
    case EffectKind::kUnbalance:
      return {1e-3};
    case EffectKind::kMisalignment:
      return {50.0};
    case EffectKind::kSpeedFluctuation:
      return {0.003, 1.0};
  }
  return {};
}

}  // namespace bt::update
