#include "twin/twin_parameters.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "common/error.h"
#include "ingest/catalog.h"

namespace bt::twin {
namespace {

template <class T>
[[noreturn]] void Reject(const char* strct, const char* field, T value, const char* rule) {
  std::ostringstream os;
  os << strct << "::" << field << " = " << value << "; must be " << rule;
  throw ConfigError(os.str());
}

bool Finite(double v) { return std::isfinite(v); }
bool Positive(double v) { return Finite(v) && v > 0; }
bool NonNegative(double v) { return Finite(v) && v >= 0; }

#define BT_CHECK_FIELD(strct, field, cond, rule)     \
  do {                                               \
    if (!(cond)) Reject(strct, #field, field, rule); \
  } while (0)

}  // namespace

void StructureParameters::Validate() const {
  const char* s = "StructureParameters";
  BT_CHECK_FIELD(s, shaft_mass_kg, Positive(shaft_mass_kg), "finite and > 0");
  BT_CHECK_FIELD(s, shaft_stiffness_n_per_m, Positive(shaft_stiffness_n_per_m), "finite and > 0");
  BT_CHECK_FIELD(s, shaft_damping_n_s_per_m, NonNegative(shaft_damping_n_s_per_m),
                 "finite and >= 0");
  BT_CHECK_FIELD(s, pedestal_mass_kg, Positive(pedestal_mass_kg), "finite and > 0");
  BT_CHECK_FIELD(s, pedestal_stiffness_n_per_m, Positive(pedestal_stiffness_n_per_m),
                 "finite and > 0");
  BT_CHECK_FIELD(s, pedestal_damping_n_s_per_m, NonNegative(pedestal_damping_n_s_per_m),
                 "finite and >= 0");
  BT_CHECK_FIELD(s, resonator_mass_kg, Positive(resonator_mass_kg), "finite and > 0");
  BT_CHECK_FIELD(s, resonator_frequency_hz,
                 Positive(resonator_frequency_hz) && resonator_frequency_hz <= 1e6, "in (0, 1e6]");
  BT_CHECK_FIELD(s, resonator_damping_ratio,
                 NonNegative(resonator_damping_ratio) && resonator_damping_ratio < 1, "in [0, 1)");
  BT_CHECK_FIELD(s, gravity_m_per_s2, NonNegative(gravity_m_per_s2), "finite and >= 0");
}

double StructureParameters::resonator_stiffness_n_per_m() const {
  const double w = 2 * std::numbers::pi * resonator_frequency_hz;
  return w * w * resonator_mass_kg;
}

double StructureParameters::resonator_damping_n_s_per_m() const {
  return 2 * resonator_damping_ratio * std::sqrt(resonator_stiffness_n_per_m() * resonator_mass_kg);
}

void ContactParameters::Validate() const {
  const char* s = "ContactParameters";
  BT_CHECK_FIELD(s, ball_stiffness_n_per_m1_5, NonNegative(ball_stiffness_n_per_m1_5),
                 "finite and >= 0 (0 = from geometry)");
  BT_CHECK_FIELD(s, groove_conformity, groove_conformity > 0.5 && groove_conformity <= 0.6,
                 "in (0.5, 0.6]");
  BT_CHECK_FIELD(s, radial_clearance_m,
                 NonNegative(radial_clearance_m) && radial_clearance_m <= 1e-3, "in [0, 1e-3]");
}

void DefectParameters::Validate() const {
  const char* s = "DefectParameters";
  const int loc = static_cast<int>(location);
  if (loc < 0 || loc > 3) Reject(s, "location", loc, "none, outer, inner or ball");
  BT_CHECK_FIELD(s, width_m, Positive(width_m) && width_m <= 0.02, "in (0, 0.02]");
  BT_CHECK_FIELD(s, depth_m, NonNegative(depth_m) && depth_m <= 0.01, "in [0, 0.01]");
  BT_CHECK_FIELD(s, angle_rad, Finite(angle_rad), "finite");
  BT_CHECK_FIELD(s, ball_index, ball_index >= 0, ">= 0");
  const int prof = static_cast<int>(profile);
  if (prof < 0 || prof > 2) Reject(s, "profile", prof, "smooth, rectangular or extended");
  BT_CHECK_FIELD(s, ramp_fraction, ramp_fraction > 0 && ramp_fraction <= 0.5, "in (0, 0.5]");
}

void OperatingParameters::Validate() const {
  const char* s = "OperatingParameters";
  BT_CHECK_FIELD(s, shaft_speed_hz, Positive(shaft_speed_hz) && shaft_speed_hz <= 1000,
                 "in (0, 1000]");
  const int prof = static_cast<int>(speed_profile);
  if (prof < 0 || prof > 2) Reject(s, "speed_profile", prof, "constant, ramp or time_series");
  BT_CHECK_FIELD(s, speed_ramp_s, NonNegative(speed_ramp_s), "finite and >= 0");
  if (speed_profile == SpeedProfile::kTimeSeries) {
    if (speed_series_time_s.size() < 2 || speed_series_time_s.size() != speed_series_hz.size()) {
      Reject(s, "speed_series_time_s.size()", speed_series_time_s.size(),
             ">= 2 and equal to speed_series_hz.size() for a time-series profile");
    }
    for (std::size_t i = 0; i < speed_series_time_s.size(); ++i) {
      if (!Finite(speed_series_time_s[i]) ||
          (i > 0 && !(speed_series_time_s[i] > speed_series_time_s[i - 1]))) {
        Reject(s, "speed_series_time_s", speed_series_time_s[i], "finite and strictly increasing");
      }
      if (!NonNegative(speed_series_hz[i]) || speed_series_hz[i] > 1000) {
        Reject(s, "speed_series_hz", speed_series_hz[i], "in [0, 1000]");
      }
    }
  }
  BT_CHECK_FIELD(s, radial_load_n, NonNegative(radial_load_n) && radial_load_n <= 1e6,
                 "in [0, 1e6]");
  BT_CHECK_FIELD(s, load_ramp_s, NonNegative(load_ramp_s), "finite and >= 0");
}

void EffectParameters::Validate() const {
  const char* s = "EffectParameters";
  BT_CHECK_FIELD(s, slip_std_fraction, NonNegative(slip_std_fraction) && slip_std_fraction <= 0.1,
                 "in [0, 0.1]");
  BT_CHECK_FIELD(s, unbalance_kg_m, NonNegative(unbalance_kg_m) && unbalance_kg_m <= 1,
                 "in [0, 1]");
  BT_CHECK_FIELD(s, misalignment_force_n, NonNegative(misalignment_force_n), "finite and >= 0");
  BT_CHECK_FIELD(s, speed_fluctuation_fraction,
                 NonNegative(speed_fluctuation_fraction) && speed_fluctuation_fraction < 1,
                 "in [0, 1)");
  BT_CHECK_FIELD(s, speed_fluctuation_hz, Positive(speed_fluctuation_hz), "finite and > 0");
  BT_CHECK_FIELD(s, load_modulation_index,
                 NonNegative(load_modulation_index) && load_modulation_index <= 1, "in [0, 1]");
  BT_CHECK_FIELD(s, contact_angle_shift_rad,
                 Finite(contact_angle_shift_rad) && std::abs(contact_angle_shift_rad) <= 0.7,
                 "finite with |value| <= 0.7");
  BT_CHECK_FIELD(s, line_frequency_hz, Positive(line_frequency_hz), "finite and > 0");
  for (double a : line_harmonic_amplitudes_g) {
    if (!NonNegative(a)) Reject(s, "line_harmonic_amplitudes_g", a, "finite and >= 0");
  }
}

void NoiseParameters::Validate() const {
  const char* s = "NoiseParameters";
  BT_CHECK_FIELD(s, gaussian_std_g, NonNegative(gaussian_std_g), "finite and >= 0");
  BT_CHECK_FIELD(s, bandlimited_psd_g2_per_hz, NonNegative(bandlimited_psd_g2_per_hz),
                 "finite and >= 0");
  BT_CHECK_FIELD(s, bandwidth_hz, Positive(bandwidth_hz), "finite and > 0");
}

void SensorParameters::Validate() const {
  const char* s = "SensorParameters";
  for (SensorDof d : {horizontal_dof, vertical_dof}) {
    const int v = static_cast<int>(d);
    if (v < 0 || v > 4) {
      Reject(s, d == horizontal_dof ? "horizontal_dof" : "vertical_dof", v,
             "shaft_x, shaft_y, pedestal_x, pedestal_y or resonator_y");
    }
  }
  BT_CHECK_FIELD(s, anti_alias_cutoff_fraction,
                 anti_alias_cutoff_fraction >= 0.3 && anti_alias_cutoff_fraction <= 0.48,
                 "in [0.3, 0.48]");
  BT_CHECK_FIELD(s, max_omega_step, Positive(max_omega_step) && max_omega_step <= 2.5,
                 "in (0, 2.5] (RK4 is unstable beyond about 2.8)");
  BT_CHECK_FIELD(s, gain, Positive(gain), "finite and > 0");
}

void TwinParameters::Validate() const {
  geometry.Validate();
  structure.Validate();
  contact.Validate();
  defect.Validate();
  operating.Validate();
  effects.Validate();
  noise.Validate();
  sensor.Validate();
  if (defect.location == DefectLocation::kBall && defect.ball_index >= geometry.num_balls) {
    Reject("DefectParameters", "ball_index", defect.ball_index, "< geometry.num_balls");
  }
  if (defect.width_m >= geometry.ball_diameter_m) {
    Reject("DefectParameters", "width_m", defect.width_m, "< geometry.ball_diameter_m");
  }
  const double r = geometry.ball_diameter_m *
                   std::cos(geometry.contact_angle_rad + effects.contact_angle_shift_rad) /
                   geometry.pitch_diameter_m;
  if (!(r > 0 && r < 1)) {
    Reject("EffectParameters", "contact_angle_shift_rad", effects.contact_angle_shift_rad,
           "such that 0 < d·cos(α + shift)/D < 1");
  }
}

TwinParameters DefaultTwinParameters(const std::string& bearing_id) {
  TwinParameters p;
  if (bearing_id == "6205") {
    p.operating.shaft_speed_hz = 1750.0 / 60;  // CWRU 2 hp; the seed paper's twin speed.
    p.operating.radial_load_n = 900;           // The seed paper's twin load.
  } else if (bearing_id == "6203") {
    p.operating.shaft_speed_hz = 1500.0 / 60;  // Paderborn N15.
    p.operating.radial_load_n = 1000;          // Paderborn F10.
  } else if (bearing_id == "uer204") {
    p.operating.shaft_speed_hz = 37.5;  // XJTU-SY condition 2 (Bearing2_5).
    p.operating.radial_load_n = 11000;
  } else {
    throw ConfigError("DefaultTwinParameters: bearing_id = '" + bearing_id +
                      "'; must be 6205, 6203 or uer204");
  }
  p.geometry = ingest::CatalogBearing(bearing_id);
  p.Validate();
  return p;
}

double HertzBallStiffness(const ingest::BearingGeometry& geometry, double groove_conformity) {
  geometry.Validate();
  if (!(groove_conformity > 0.5 && groove_conformity <= 0.6)) {
    Reject("HertzBallStiffness", "groove_conformity", groove_conformity, "in (0.5, 0.6]");
  }
  const double d = geometry.ball_diameter_m * 1e3;  // Harris's constant is for mm.
  const double gamma = d * std::cos(geometry.contact_angle_rad) / (geometry.pitch_diameter_m * 1e3);
  auto race = [&](bool inner) {
    const double r1 = 2 / d, r2 = 2 / d;
    const double r3 = inner ? (2 / d) * gamma / (1 - gamma) : -(2 / d) * gamma / (1 + gamma);
    const double r4 = -1 / (groove_conformity * d);
    const double sum = r1 + r2 + r3 + r4;
    const double f_rho = ((r1 - r2) + (r3 - r4)) / sum;
    // Ellipticity κ from F(ρ) = [(κ²+1)E(m) − 2K(m)] / [(κ²−1)E(m)], m = 1 − 1/κ², by
    // bisection: the right-hand side increases monotonically with κ.
    auto rhs = [](double kappa) {
      const double k = std::sqrt(1 - 1 / (kappa * kappa));
      const double e = std::comp_ellint_2(k), kk = std::comp_ellint_1(k);
      return ((kappa * kappa + 1) * e - 2 * kk) / ((kappa * kappa - 1) * e);
    };
    double lo = 1 + 1e-9, hi = 100;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (rhs(mid) < f_rho ? lo : hi) = mid;
    }
    const double kappa = 0.5 * (lo + hi);
    const double k = std::sqrt(1 - 1 / (kappa * kappa));
    const double e = std::comp_ellint_2(k), kk = std::comp_ellint_1(k);
    const double delta_star =
        (2 * kk / std::numbers::pi) * std::cbrt(std::numbers::pi / (2 * kappa * kappa * e));
    const double k_mm = 2.15e5 / std::sqrt(sum) / std::pow(delta_star, 1.5);  // N/mm^1.5.
    return k_mm * std::pow(1000.0, 1.5);
  };
  const double ki = race(true), ko = race(false);
  return std::pow(std::pow(ki, -2.0 / 3) + std::pow(ko, -2.0 / 3), -1.5);
}

double EffectiveBallStiffness(const TwinParameters& p) {
  return p.contact.ball_stiffness_n_per_m1_5 > 0
             ? p.contact.ball_stiffness_n_per_m1_5
             : HertzBallStiffness(p.geometry, p.contact.groove_conformity);
}

FaultOrders TwinFaultOrders(const TwinParameters& p) {
  const auto& g = p.geometry;
  const double r = g.ball_diameter_m *
                   std::cos(g.contact_angle_rad + p.effects.contact_angle_shift_rad) /
                   g.pitch_diameter_m;
  FaultOrders o;
  o.ftf = 0.5 * (1 - r);
  o.bpfo = g.num_balls * o.ftf;
  o.bpfi = 0.5 * g.num_balls * (1 + r);
  o.bsf_spin = g.pitch_diameter_m / (2 * g.ball_diameter_m) * (1 - r * r);
  return o;
}

}  // namespace bt::twin
