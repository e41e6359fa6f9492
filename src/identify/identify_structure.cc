#include "identify/identify_structure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <string>

#include "common/error.h"
#include "signal/kurtogram.h"
#include "signal/spectrum.h"

namespace bt::identify {
namespace {

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The resonance is searched up to here: real and twin records are anti-aliased from about
// 0.42–0.45·fs on (SensorParameters::anti_alias_cutoff_fraction = 0.42).
constexpr double kSearchTopFraction = 0.45;

double MedianOf(std::vector<double> v) {
  BT_DEMAND(!v.empty());
  const auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Centred moving average over 2·half + 1 bins (shrinking at the ends).
std::vector<double> Smooth(const std::vector<double>& y, long half) {
  if (half <= 0) return y;
  const long n = static_cast<long>(y.size());
  std::vector<double> prefix(n + 1, 0.0), out(n);
  for (long i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + y[i];
  for (long i = 0; i < n; ++i) {
    const long a = std::max(0L, i - half), b = std::min(n, i + half + 1);
    out[i] = (prefix[b] - prefix[a]) / (b - a);
  }
  return out;
}

// Band power of a one-sided PSD over [low, high].
double BandPower(const PowerSpectrum& s, double low_hz, double high_hz) {
  const double df = s.frequency_hz.size() > 1 ? s.frequency_hz[1] : 0.0;
  double p = 0;
  for (std::size_t k = 0; k < s.psd.size(); ++k)
    if (s.frequency_hz[k] >= low_hz && s.frequency_hz[k] < high_hz) p += s.psd[k] * df;
  return p;
}

}  // namespace

void StructureOptions::Validate() const {
  auto bad = [](const char* f, double v, const char* rule) {
    throw ConfigError(std::string("StructureOptions::") + f + " = " + Num(v) + "; must be " + rule);
  };
  if (psd_segment_samples < 64) bad("psd_segment_samples", psd_segment_samples, ">= 64");
  if (!(line_spacing_hz >= 0) || !std::isfinite(line_spacing_hz))
    bad("line_spacing_hz", line_spacing_hz, "finite and >= 0");
  if (!(min_band_hz >= 0) || !std::isfinite(min_band_hz))
    bad("min_band_hz", min_band_hz, "finite and >= 0");
  if (!(min_peak_to_floor >= 1)) bad("min_peak_to_floor", min_peak_to_floor, ">= 1");
  if (!(min_damping_ratio > 0)) bad("min_damping_ratio", min_damping_ratio, "> 0");
  if (!(max_damping_ratio > min_damping_ratio && max_damping_ratio < 1))
    bad("max_damping_ratio", max_damping_ratio, "in (min_damping_ratio, 1)");
}

PowerSpectrum WelchPsd(std::span<const double> x, double fs_hz, long segment_samples) {
  long n = 1;
  while (2 * n <= std::min<long>(segment_samples, static_cast<long>(x.size()))) n *= 2;
  if (n < 64)
    throw DataError("WelchPsd: the record has " + std::to_string(x.size()) +
                    " samples; at least 64 are needed");
  PowerSpectrum out;
  out.segment_samples = n;
  const long hop = n / 2;
  // Periodic Hann: Σw² = 3N/8; one-sided PSD = c·|X|²/(fs·Σw²), c = 2 but at DC and Nyquist.
  const double norm = fs_hz * 3.0 * n / 8.0;
  int segments = 0;
  std::vector<double> seg(n);
  for (long a = 0; a + n <= static_cast<long>(x.size()); a += hop) {
    double mean = 0;
    for (long i = 0; i < n; ++i) mean += x[a + i];
    mean /= n;
    for (long i = 0; i < n; ++i) seg[i] = x[a + i] - mean;
    const signal::AmplitudeSpectrum s =
        signal::ComputeAmplitudeSpectrum(seg, fs_hz, signal::Window::kHann);
    if (out.psd.empty()) {
      out.psd.assign(s.size(), 0.0);
      out.frequency_hz = s.frequency_hz;
    }
    for (std::size_t k = 0; k < s.size(); ++k) {
      const double c = (k == 0 || k + 1 == s.size()) ? 1.0 : 2.0;
      out.psd[k] += c * std::norm(s.dft[k]) / norm;
    }
    ++segments;
  }
  for (double& v : out.psd) v /= segments;
  return out;
}

std::vector<double> BandEnergyShares(std::span<const double> x, double fs_hz,
                                     const std::vector<double>& edges_hz) {
  const PowerSpectrum s = WelchPsd(x, fs_hz, 2048);
  const double total = BandPower(s, 0.0, std::numeric_limits<double>::infinity());
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < edges_hz.size(); ++i)
    out.push_back(total > 0 ? BandPower(s, edges_hz[i], edges_hz[i + 1]) / total : 0.0);
  return out;
}

IdentifiedStructure IdentifyStructure(std::span<const double> x, double fs_hz,
                                      const StructureOptions& options) {
  options.Validate();
  if (!(fs_hz > 0) || !std::isfinite(fs_hz))
    throw ConfigError("IdentifyStructure: fs_hz = " + Num(fs_hz) + "; must be finite and > 0");
  IdentifiedStructure out;
  out.sample_rate_hz = fs_hz;

  // 1. The power spectrum, smoothed over twice the fault-line spacing, and its white floor.
  const PowerSpectrum ps = WelchPsd(x, fs_hz, options.psd_segment_samples);
  const double df = fs_hz / ps.segment_samples;
  const double floor = MedianOf(ps.psd);
  out.noise_std_g = std::sqrt(floor * 0.5 * fs_hz);
  const double total = BandPower(ps, 0.0, std::numeric_limits<double>::infinity());
  const long half = static_cast<long>(std::lround(options.line_spacing_hz / df));
  const std::vector<double> smooth = Smooth(ps.psd, half);

  // 2. The resonance: where the impulses ring. The smoothed spectrum is weighted by the
  // spectral kurtosis of the binary kurtogram level whose bands are the narrowest at least
  // twice the line spacing wide, so that modes driven smoothly (shaft orders, the twin's
  // contact modes) drop out and the band the impacts excite remains; its highest point
  // between min_band_hz and the anti-alias edge (0.45·fs) is the starting point of the fit.
  signal::KurtogramOptions ko;
  ko.min_bandwidth_hz = std::min(options.min_band_hz, 0.25 * fs_hz);
  const signal::Kurtogram kg = signal::FastKurtogram(x, fs_hz, ko);
  const signal::KurtogramRow* sk = &kg.rows.front();
  for (const auto& row : kg.rows)
    if (row.level == std::floor(row.level) && row.bandwidth_hz >= 2 * options.line_spacing_hz)
      sk = &row;
  auto sk_at = [&](double f_hz) {
    const std::size_t b =
        std::min(sk->kurtosis.size() - 1, static_cast<std::size_t>(f_hz / sk->bandwidth_hz));
    return sk->kurtosis[b];
  };
  const double search_lo = std::max(options.min_band_hz, 4 * df);
  const double search_hi = kSearchTopFraction * fs_hz;
  std::size_t k_peak = 0;
  double best_weight = -1;
  for (std::size_t k = 1; k + 1 < ps.psd.size(); ++k) {
    if (ps.frequency_hz[k] < search_lo || ps.frequency_hz[k] > search_hi) continue;
    const double weight = smooth[k] * sk_at(ps.frequency_hz[k]);
    if (weight > best_weight) {
      best_weight = weight;
      k_peak = k;
    }
  }
  if (k_peak == 0)
    throw DataError("IdentifyStructure: no spectral bin between " + Num(search_lo) + " and " +
                    Num(search_hi) + " Hz");
  const double f_peak = ps.frequency_hz[k_peak];
  // The SDOF fit sees the peak and its skirts: ±max(25% of the peak frequency, 3 smoothing
  // widths), inside the search range.
  const double reach = std::max(0.25 * f_peak, 6.0 * half * df);
  const double lo = std::max(search_lo, f_peak - reach);
  const double hi = std::min(search_hi, f_peak + reach);
  std::vector<std::size_t> bins;
  for (std::size_t k = 1; k + 1 < ps.psd.size(); ++k)
    if (ps.frequency_hz[k] >= lo && ps.frequency_hz[k] <= hi) bins.push_back(k);
  if (bins.size() < 8)
    throw DataError("IdentifyStructure: the search band " + Num(lo) + "–" + Num(hi) +
                    " Hz holds fewer than 8 spectral bins");
  // The model is evaluated over the search band plus the smoothing half-width either side.
  const std::size_t k_first =
      bins.front() > static_cast<std::size_t>(half) ? bins.front() - half : 0;
  const std::size_t k_last = std::min(ps.psd.size() - 1, bins.back() + half);
  std::vector<double> model(k_last - k_first + 1);
  double best_err = std::numeric_limits<double>::infinity();
  double last_amp = 0;
  auto fit = [&](double f0, double zeta, double tilt) {
    for (std::size_t k = k_first; k <= k_last; ++k) {
      const double r = ps.frequency_hz[k] / f0;
      model[k - k_first] = std::pow(ps.frequency_hz[k] / f_peak, tilt) /
                           ((1 - r * r) * (1 - r * r) + 4 * zeta * zeta * r * r);
    }
    const std::vector<double> sm = Smooth(model, half);
    double num = 0, den = 0;
    for (std::size_t k : bins) {
      const double m = sm[k - k_first];
      num += m * std::max(0.0, smooth[k] - floor);
      den += m * m;
    }
    const double amp = den > 0 ? num / den : 0.0;
    last_amp = amp;
    double err = 0;
    for (std::size_t k : bins) {
      const double e =
          std::log(amp * sm[k - k_first] + floor) - std::log(std::max(smooth[k], 1e-300));
      err += e * e;
    }
    return err;
  };
  // The excitation is not white: the impacts' force spectrum falls (or rises) across the
  // band. A power-law tilt f^β of the model, β in [−6, 2], keeps that slope from pulling the
  // fitted centre. Coarse pass over the band, then a fine pass around the best point.
  const int kF = 60, kZ = 30;
  const double lz0 = std::log(options.min_damping_ratio), lz1 = std::log(options.max_damping_ratio);
  double best_f = 0.5 * (lo + hi), best_z = options.min_damping_ratio, best_tilt = 0;
  auto search = [&](double f_lo, double f_hi, double z_lo, double z_hi, int tilt_lo, int tilt_hi) {
    for (int t = tilt_lo; t <= tilt_hi; ++t) {
      for (int i = 0; i <= kF; ++i) {
        const double f0 = f_lo + (f_hi - f_lo) * i / kF;
        for (int j = 0; j <= kZ; ++j) {
          const double z = std::exp(z_lo + (z_hi - z_lo) * j / kZ);
          const double err = fit(f0, z, t);
          if (err < best_err) {
            best_err = err;
            best_f = f0;
            best_z = z;
            best_tilt = t;
          }
        }
      }
    }
  };
  search(lo, hi, lz0, lz1, -6, 2);
  const double step_f = (hi - lo) / kF, step_z = (lz1 - lz0) / kZ;
  search(std::max(lo, best_f - 2 * step_f), std::min(hi, best_f + 2 * step_f),
         std::max(lz0, std::log(best_z) - 2 * step_z), std::min(lz1, std::log(best_z) + 2 * step_z),
         static_cast<int>(best_tilt), static_cast<int>(best_tilt));
  out.resonance_hz = best_f;
  out.damping_ratio = best_z;
  out.half_power_low_hz = best_f * (1 - best_z);
  out.half_power_high_hz = best_f * (1 + best_z);
  // On the edge of the frequency range, or of the damping range (a ζ at its bound fits a
  // spectrum that has no resonance of credible width).
  out.resonance_at_search_edge = best_f - lo < step_f || hi - best_f < step_f ||
                                 best_z <= options.min_damping_ratio * (1 + 1e-9) ||
                                 best_z >= options.max_damping_ratio * (1 - 1e-9);
  fit(best_f, best_z, best_tilt);
  // |H(f0)|² = 1/(2ζ)²; the tilt is 1 near f_peak.
  out.peak_to_floor =
      1 + last_amp * std::pow(best_f / f_peak, best_tilt) / (4 * best_z * best_z) / floor;
  out.identified = out.peak_to_floor >= options.min_peak_to_floor && !out.resonance_at_search_edge;

  // 3. The resonance band, where the size features are measured: ±2 half-power widths around
  // the resonance, at least min_band_hz wide (so that it holds the fault lines' SES), inside
  // (0, fs/2). The fast kurtogram's band is reported beside it.
  const double w = std::max(options.min_band_hz, 4 * best_z * best_f);
  out.band_low_hz = std::max(df, best_f - 0.5 * w);
  out.band_high_hz = std::min(0.5 * fs_hz - df, best_f + 0.5 * w);
  out.band_energy_share =
      total > 0 ? BandPower(ps, out.band_low_hz, out.band_high_hz) / total : 0.0;
  out.kurtogram_low_hz = kg.best_low_hz();
  out.kurtogram_high_hz = kg.best_high_hz();
  out.kurtogram_kurtosis = kg.best_kurtosis;
  return out;
}

double MatchBandGain(std::span<const double> twin, std::span<const double> measured, double fs_hz,
                     double low_hz, double high_hz, double noise_std) {
  if (!(high_hz > low_hz)) throw ConfigError("MatchBandGain: the band must have high_hz > low_hz");
  const double pt = BandPower(WelchPsd(twin, fs_hz, 2048), low_hz, high_hz);
  const double pm = BandPower(WelchPsd(measured, fs_hz, 2048), low_hz, high_hz);
  // White floor σ² spread over 0..fs/2.
  const double pn = noise_std * noise_std * (high_hz - low_hz) / (0.5 * fs_hz);
  if (!(pt > 0))
    throw DataError("MatchBandGain: the twin record holds no power in " + Num(low_hz) + "–" +
                    Num(high_hz) + " Hz");
  return std::sqrt(std::max(0.0, pm - pn) / pt);
}

void ApplyStructure(const IdentifiedStructure& s, twin::TwinParameters* p) {
  BT_DEMAND(p != nullptr);
  if (!(s.resonance_hz > 0 && s.resonance_hz < 0.5 * s.sample_rate_hz))
    throw ConfigError("ApplyStructure: identified resonance " + Num(s.resonance_hz) +
                      " Hz is not inside (0, fs/2)");
  // The measured resonance is the twin's pedestal–resonator mode, not the resonator alone:
  // with the pedestal on K_p, det[[K_p + K_r − m_p ω², −K_r], [−K_r, K_r − m_r ω²]] = 0 gives
  // K_r = m_r ω² (K_p − m_p ω²) / (K_p − (m_p + m_r) ω²); the mode's damping ratio maps by
  // the same mass ratio, ζ_r = ζ·sqrt(μ/m_r), μ = m_r m_p/(m_r + m_p) (docs/identify.md).
  const auto& st = p->structure;
  const double w2 = std::pow(2 * M_PI * s.resonance_hz, 2);
  const double mp = st.pedestal_mass_kg, mr = st.resonator_mass_kg,
               kp = st.pedestal_stiffness_n_per_m;
  const double den = kp - (mp + mr) * w2;
  const double kr = mr * w2 * (kp - mp * w2) / den;
  if (!(den < 0) || !(kr > 0))
    throw ConfigError("ApplyStructure: identified resonance " + Num(s.resonance_hz) +
                      " Hz lies below the pedestal mode; it cannot be the resonator's");
  p->structure.resonator_frequency_hz = std::sqrt(kr / mr) / (2 * M_PI);
  p->structure.resonator_damping_ratio = s.damping_ratio * std::sqrt(mp / (mp + mr));
  p->sensor.gain = s.gain;
  p->noise.gaussian_std_g = s.noise_std_g / s.gain;
  p->noise.bandlimited_psd_g2_per_hz = 0.0;
}

namespace {
constexpr const char* kKeys[] = {"resonance_hz",       "damping_ratio",    "half_power_low_hz",
                                 "half_power_high_hz", "band_low_hz",      "band_high_hz",
                                 "band_energy_share",  "kurtogram_low_hz", "kurtogram_high_hz",
                                 "kurtogram_kurtosis", "noise_std_g",      "gain",
                                 "sample_rate_hz",     "peak_to_floor"};
double* Field(IdentifiedStructure& s, int i) {
  double* f[] = {&s.resonance_hz,       &s.damping_ratio,    &s.half_power_low_hz,
                 &s.half_power_high_hz, &s.band_low_hz,      &s.band_high_hz,
                 &s.band_energy_share,  &s.kurtogram_low_hz, &s.kurtogram_high_hz,
                 &s.kurtogram_kurtosis, &s.noise_std_g,      &s.gain,
                 &s.sample_rate_hz,     &s.peak_to_floor};
  return f[i];
}
}  // namespace

nlohmann::json StructureToJson(const IdentifiedStructure& s) {
  nlohmann::json j;
  IdentifiedStructure c = s;
  for (int i = 0; i < static_cast<int>(std::size(kKeys)); ++i) j[kKeys[i]] = *Field(c, i);
  j["gain_method"] = s.gain_method;
  j["resonance_at_search_edge"] = s.resonance_at_search_edge;
  j["identified"] = s.identified;
  return j;
}

IdentifiedStructure StructureFromJson(const nlohmann::json& j, const std::string& source) {
  IdentifiedStructure s;
  const std::string where = "'" + source + "': structure.";
  if (!j.is_object()) throw DataError("'" + source + "': structure must be an object");
  for (int i = 0; i < static_cast<int>(std::size(kKeys)); ++i) {
    if (!j.contains(kKeys[i]) || !j.at(kKeys[i]).is_number())
      throw DataError(where + kKeys[i] + " is missing or not a number");
    *Field(s, i) = j.at(kKeys[i]).get<double>();
  }
  if (!j.contains("gain_method") || !j.at("gain_method").is_string())
    throw DataError(where + "gain_method is missing or not a string");
  s.gain_method = j.at("gain_method").get<std::string>();
  if (!j.contains("resonance_at_search_edge") || !j.at("resonance_at_search_edge").is_boolean())
    throw DataError(where + "resonance_at_search_edge is missing or not a boolean");
  s.resonance_at_search_edge = j.at("resonance_at_search_edge").get<bool>();
  if (!j.contains("identified") || !j.at("identified").is_boolean())
    throw DataError(where + "identified is missing or not a boolean");
  s.identified = j.at("identified").get<bool>();
  return s;
}

}  // namespace bt::identify
