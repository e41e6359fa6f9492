#include "twin/twin_parameters_json.h"

#include <limits>
#include <type_traits>

#include <algorithm>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"

namespace bt::twin {
namespace {

using nlohmann::json;

// One table per enum, so that both directions and the error text use the same names.
template <class E>
using EnumNames = std::vector<std::pair<E, const char*>>;

const EnumNames<DefectLocation> kLocations = {{DefectLocation::kNone, "none"},
                                              {DefectLocation::kOuterRace, "outer"},
                                              {DefectLocation::kInnerRace, "inner"},
                                              {DefectLocation::kBall, "ball"}};
const EnumNames<DefectProfile> kProfiles = {{DefectProfile::kSmooth, "smooth"},
                                            {DefectProfile::kRectangular, "rectangular"},
                                            {DefectProfile::kExtended, "extended"}};
const EnumNames<SpeedProfile> kSpeedProfiles = {{SpeedProfile::kConstant, "constant"},
                                                {SpeedProfile::kRamp, "ramp"},
                                                {SpeedProfile::kTimeSeries, "time_series"}};
const EnumNames<SensorDof> kDofs = {{SensorDof::kShaftX, "shaft_x"},
                                    {SensorDof::kShaftY, "shaft_y"},
                                    {SensorDof::kPedestalX, "pedestal_x"},
                                    {SensorDof::kPedestalY, "pedestal_y"},
                                    {SensorDof::kResonatorY, "resonator_y"}};

template <class E>
std::string Name(const EnumNames<E>& names, E e) {
  for (const auto& [v, n] : names) {
    if (v == e) return n;
  }
  throw ConfigError("TwinParameters JSON: enum value " + std::to_string(static_cast<int>(e)) +
                    " has no name");
}

template <class E>
E Parse(const EnumNames<E>& names, const json& j, const std::string& path) {
  const std::string s = j.get<std::string>();
  std::string known;
  for (const auto& [v, n] : names) {
    if (s == n) return v;
    known += (known.empty() ? "" : ", ") + std::string(n);
  }
  throw ConfigError("TwinParameters JSON: " + path + " = \"" + s + "\"; must be one of " + known);
}

// Every key of `j` must be in `keys` and every key in `keys` must be present.
void RequireExactKeys(const json& j, const std::vector<std::string>& keys,
                      const std::string& path) {
  if (!j.is_object()) throw ConfigError("TwinParameters JSON: " + path + " must be an object");
  for (const auto& [k, v] : j.items()) {
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
      throw ConfigError("TwinParameters JSON: unknown key " + path + "." + k);
    }
  }
  for (const auto& k : keys) {
    if (!j.contains(k)) throw ConfigError("TwinParameters JSON: missing key " + path + "." + k);
  }
}

template <class T>
void Read(const json& j, const char* key, T* out) {
  const json& v = j.at(key);
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    // get<int>() of 1e30 or 9.5 would convert silently (or with undefined behaviour).
    if (!v.is_number_integer() || v.get<long long>() < std::numeric_limits<T>::min() ||
        (v.is_number_unsigned()
             ? v.get<unsigned long long>() >
                   static_cast<unsigned long long>(std::numeric_limits<T>::max())
             : v.get<long long>() > static_cast<long long>(std::numeric_limits<T>::max())))
      throw ConfigError(std::string("TwinParameters JSON: key \"") + key + "\" = " + v.dump() +
                        "; must be an integer in range");
  }
  try {
    *out = v.get<T>();
  } catch (const json::exception& e) {
    throw ConfigError(std::string("TwinParameters JSON: key \"") + key + "\": " + e.what());
  }
}

}  // namespace

void to_json(json& j, const TwinParameters& p) {
  const auto& g = p.geometry;
  const auto& s = p.structure;
  const auto& c = p.contact;
  const auto& d = p.defect;
  const auto& o = p.operating;
  const auto& e = p.effects;
  const auto& n = p.noise;
  const auto& se = p.sensor;
  j = json{
      {"schema_version", kTwinParametersSchemaVersion},
      {"geometry",
       {{"id", g.id},
        {"ball_diameter_m", g.ball_diameter_m},
        {"pitch_diameter_m", g.pitch_diameter_m},
        {"num_balls", g.num_balls},
        {"contact_angle_rad", g.contact_angle_rad}}},
      {"structure",
       {{"shaft_mass_kg", s.shaft_mass_kg},
        {"shaft_stiffness_n_per_m", s.shaft_stiffness_n_per_m},
        {"shaft_damping_n_s_per_m", s.shaft_damping_n_s_per_m},
        {"pedestal_mass_kg", s.pedestal_mass_kg},
        {"pedestal_stiffness_n_per_m", s.pedestal_stiffness_n_per_m},
        {"pedestal_damping_n_s_per_m", s.pedestal_damping_n_s_per_m},
        {"resonator_mass_kg", s.resonator_mass_kg},
        {"resonator_frequency_hz", s.resonator_frequency_hz},
        {"resonator_damping_ratio", s.resonator_damping_ratio},
        {"gravity_m_per_s2", s.gravity_m_per_s2}}},
      {"contact",
       {{"ball_stiffness_n_per_m1_5", c.ball_stiffness_n_per_m1_5},
        {"groove_conformity", c.groove_conformity},
        {"radial_clearance_m", c.radial_clearance_m}}},
      {"defect",
       {{"location", Name(kLocations, d.location)},
        {"width_m", d.width_m},
        {"depth_m", d.depth_m},
        {"angle_rad", d.angle_rad},
        {"ball_index", d.ball_index},
        {"profile", Name(kProfiles, d.profile)},
        {"ramp_fraction", d.ramp_fraction}}},
      {"operating",
       {{"shaft_speed_hz", o.shaft_speed_hz},
        {"speed_profile", Name(kSpeedProfiles, o.speed_profile)},
        {"speed_ramp_s", o.speed_ramp_s},
        {"speed_series_time_s", o.speed_series_time_s},
        {"speed_series_hz", o.speed_series_hz},
        {"radial_load_n", o.radial_load_n},
        {"bearing_carries_load", o.bearing_carries_load},
        {"load_ramp_s", o.load_ramp_s}}},
      {"effects",
       {{"slip_std_fraction", e.slip_std_fraction},
        {"unbalance_kg_m", e.unbalance_kg_m},
        {"misalignment_force_n", e.misalignment_force_n},
        {"speed_fluctuation_fraction", e.speed_fluctuation_fraction},
        {"speed_fluctuation_hz", e.speed_fluctuation_hz},
        {"load_modulation_index", e.load_modulation_index},
        {"contact_angle_shift_rad", e.contact_angle_shift_rad},
        {"line_frequency_hz", e.line_frequency_hz},
        {"line_harmonic_amplitudes_g", e.line_harmonic_amplitudes_g}}},
      {"noise",
       {{"gaussian_std_g", n.gaussian_std_g},
        {"bandlimited_psd_g2_per_hz", n.bandlimited_psd_g2_per_hz},
        {"bandwidth_hz", n.bandwidth_hz}}},
      {"sensor",
       {{"horizontal_dof", Name(kDofs, se.horizontal_dof)},
        {"vertical_dof", Name(kDofs, se.vertical_dof)},
        {"anti_alias_cutoff_fraction", se.anti_alias_cutoff_fraction},
        {"max_omega_step", se.max_omega_step},
        {"gain", se.gain}}},
  };
}

void from_json(const json& j, TwinParameters& out) {
  TwinParameters p;
  try {
    RequireExactKeys(j,
                     {"schema_version", "geometry", "structure", "contact", "defect", "operating",
                      "effects", "noise", "sensor"},
                     "$");
    const int version = j.at("schema_version").get<int>();
    if (version != kTwinParametersSchemaVersion) {
      throw ConfigError("TwinParameters JSON: schema_version = " + std::to_string(version) +
                        "; must be " + std::to_string(kTwinParametersSchemaVersion));
    }
    const json& g = j.at("geometry");
    RequireExactKeys(
        g, {"id", "ball_diameter_m", "pitch_diameter_m", "num_balls", "contact_angle_rad"},
        "$.geometry");
    Read(g, "id", &p.geometry.id);
    Read(g, "ball_diameter_m", &p.geometry.ball_diameter_m);
    Read(g, "pitch_diameter_m", &p.geometry.pitch_diameter_m);
    Read(g, "num_balls", &p.geometry.num_balls);
    Read(g, "contact_angle_rad", &p.geometry.contact_angle_rad);

    const json& s = j.at("structure");
    RequireExactKeys(
        s,
        {"shaft_mass_kg", "shaft_stiffness_n_per_m", "shaft_damping_n_s_per_m", "pedestal_mass_kg",
         "pedestal_stiffness_n_per_m", "pedestal_damping_n_s_per_m", "resonator_mass_kg",
         "resonator_frequency_hz", "resonator_damping_ratio", "gravity_m_per_s2"},
        "$.structure");
    auto& st = p.structure;
    Read(s, "shaft_mass_kg", &st.shaft_mass_kg);
    Read(s, "shaft_stiffness_n_per_m", &st.shaft_stiffness_n_per_m);
    Read(s, "shaft_damping_n_s_per_m", &st.shaft_damping_n_s_per_m);
    Read(s, "pedestal_mass_kg", &st.pedestal_mass_kg);
    Read(s, "pedestal_stiffness_n_per_m", &st.pedestal_stiffness_n_per_m);
    Read(s, "pedestal_damping_n_s_per_m", &st.pedestal_damping_n_s_per_m);
    Read(s, "resonator_mass_kg", &st.resonator_mass_kg);
    Read(s, "resonator_frequency_hz", &st.resonator_frequency_hz);
    Read(s, "resonator_damping_ratio", &st.resonator_damping_ratio);
    Read(s, "gravity_m_per_s2", &st.gravity_m_per_s2);

    const json& c = j.at("contact");
    RequireExactKeys(c, {"ball_stiffness_n_per_m1_5", "groove_conformity", "radial_clearance_m"},
                     "$.contact");
    Read(c, "ball_stiffness_n_per_m1_5", &p.contact.ball_stiffness_n_per_m1_5);
    Read(c, "groove_conformity", &p.contact.groove_conformity);
    Read(c, "radial_clearance_m", &p.contact.radial_clearance_m);

    const json& d = j.at("defect");
    RequireExactKeys(
        d,
        {"location", "width_m", "depth_m", "angle_rad", "ball_index", "profile", "ramp_fraction"},
        "$.defect");
    p.defect.location = Parse(kLocations, d.at("location"), "$.defect.location");
    Read(d, "width_m", &p.defect.width_m);
    Read(d, "depth_m", &p.defect.depth_m);
    Read(d, "angle_rad", &p.defect.angle_rad);
    Read(d, "ball_index", &p.defect.ball_index);
    p.defect.profile = Parse(kProfiles, d.at("profile"), "$.defect.profile");
    Read(d, "ramp_fraction", &p.defect.ramp_fraction);

    const json& o = j.at("operating");
    // "bearing_carries_load" may be absent (files written before issue 11: false).
    std::vector<std::string> operating_keys = {
        "shaft_speed_hz",  "speed_profile", "speed_ramp_s", "speed_series_time_s",
        "speed_series_hz", "radial_load_n", "load_ramp_s"};
    if (o.is_object() && o.contains("bearing_carries_load"))
      operating_keys.push_back("bearing_carries_load");
    RequireExactKeys(o, operating_keys, "$.operating");
    Read(o, "shaft_speed_hz", &p.operating.shaft_speed_hz);
    p.operating.speed_profile =
        Parse(kSpeedProfiles, o.at("speed_profile"), "$.operating.speed_profile");
    Read(o, "speed_ramp_s", &p.operating.speed_ramp_s);
    Read(o, "speed_series_time_s", &p.operating.speed_series_time_s);
    Read(o, "speed_series_hz", &p.operating.speed_series_hz);
    Read(o, "radial_load_n", &p.operating.radial_load_n);
    Read(o, "load_ramp_s", &p.operating.load_ramp_s);
    if (o.contains("bearing_carries_load"))
      Read(o, "bearing_carries_load", &p.operating.bearing_carries_load);

    const json& e = j.at("effects");
    RequireExactKeys(e,
                     {"slip_std_fraction", "unbalance_kg_m", "misalignment_force_n",
                      "speed_fluctuation_fraction", "speed_fluctuation_hz", "load_modulation_index",
                      "contact_angle_shift_rad", "line_frequency_hz", "line_harmonic_amplitudes_g"},
                     "$.effects");
    auto& ef = p.effects;
    Read(e, "slip_std_fraction", &ef.slip_std_fraction);
    Read(e, "unbalance_kg_m", &ef.unbalance_kg_m);
    Read(e, "misalignment_force_n", &ef.misalignment_force_n);
    Read(e, "speed_fluctuation_fraction", &ef.speed_fluctuation_fraction);
    Read(e, "speed_fluctuation_hz", &ef.speed_fluctuation_hz);
    Read(e, "load_modulation_index", &ef.load_modulation_index);
    Read(e, "contact_angle_shift_rad", &ef.contact_angle_shift_rad);
    Read(e, "line_frequency_hz", &ef.line_frequency_hz);
    Read(e, "line_harmonic_amplitudes_g", &ef.line_harmonic_amplitudes_g);

    const json& n = j.at("noise");
    RequireExactKeys(n, {"gaussian_std_g", "bandlimited_psd_g2_per_hz", "bandwidth_hz"}, "$.noise");
    Read(n, "gaussian_std_g", &p.noise.gaussian_std_g);
    Read(n, "bandlimited_psd_g2_per_hz", &p.noise.bandlimited_psd_g2_per_hz);
    Read(n, "bandwidth_hz", &p.noise.bandwidth_hz);

    // "gain" came later: files written before it (gain 1) stay readable.
    json se = j.at("sensor");
    if (se.is_object() && se.contains("gain")) {
      Read(se, "gain", &p.sensor.gain);
      se.erase("gain");
    }
    RequireExactKeys(
        se, {"horizontal_dof", "vertical_dof", "anti_alias_cutoff_fraction", "max_omega_step"},
        "$.sensor");
    p.sensor.horizontal_dof = Parse(kDofs, se.at("horizontal_dof"), "$.sensor.horizontal_dof");
    p.sensor.vertical_dof = Parse(kDofs, se.at("vertical_dof"), "$.sensor.vertical_dof");
    Read(se, "anti_alias_cutoff_fraction", &p.sensor.anti_alias_cutoff_fraction);
    Read(se, "max_omega_step", &p.sensor.max_omega_step);
  } catch (const nlohmann::json::exception& ex) {
    // Wrong JSON types: report as bad configuration, not as an internal error.
    throw ConfigError(std::string("TwinParameters JSON: ") + ex.what());
  }
  p.Validate();
  out = std::move(p);
}

}  // namespace bt::twin
