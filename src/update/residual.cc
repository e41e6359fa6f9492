#include "update/residual.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "signal/envelope.h"
#include "signal/features.h"
#include "signal/spectrum.h"

namespace bt::update {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Equivalent noise bandwidth of the periodic Hann window, in bins: Σ a_k² over a line's bins
// is 1.5·A² for a sinusoid of amplitude A.
constexpr double kHannEnbw = 1.5;

Line Measure(const signal::AmplitudeSpectrum& s, double expected_hz, double half_width_hz,
             double min_snr) {
  Line l;
  l.expected_hz = expected_hz;
  const double top = s.resolution_hz * static_cast<double>(s.size() - 2);
  if (!(expected_hz > 0) || expected_hz + half_width_hz >= top) {
    l.frequency_hz = kNaN;
    return l;
  }
  const signal::SpectralPeak p = signal::FindPeak(s, expected_hz, half_width_hz);
  if (!p.found) {
    l.frequency_hz = kNaN;
    return l;
  }
  l.frequency_hz = p.frequency_hz;
  l.amplitude = p.amplitude;
  l.floor = p.noise_floor;
  l.snr = p.snr;
  l.detected = std::isfinite(p.snr) && p.snr >= min_snr;
  return l;
}

double Clip(double v, double cap) {
  if (!std::isfinite(v)) return cap;
  return std::clamp(v, -cap, cap);
}

double SafeLog(double x) { return std::log(std::max(x, 1e-300)); }

// Power in [lo, hi) from a Hann amplitude spectrum.
double BandPower(const signal::AmplitudeSpectrum& s, double lo, double hi) {
  double p = 0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    const double f = s.frequency_hz[k];
    if (f >= lo && f < hi) p += s.amplitude[k] * s.amplitude[k];
  }
  return p / (2 * kHannEnbw);
}

double Pct(double t, double m) { return m != 0 ? 100.0 * (t - m) / m : kNaN; }

}  // namespace

const char* FamilyName(Family f) {
  switch (f) {
    case Family::kNone:
      return "none";
    case Family::kBpfo:
      return "bpfo";
    case Family::kBpfi:
      return "bpfi";
    case Family::kBsf2x:
      return "bsf_2x";
  }
  return "none";
}

Family FamilyForFault(ingest::FaultType fault) {
  switch (fault) {
    case ingest::FaultType::kOuterRace:
      return Family::kBpfo;
    case ingest::FaultType::kInnerRace:
      return Family::kBpfi;
    case ingest::FaultType::kBall:
      return Family::kBsf2x;
    default:
      return Family::kNone;
  }
}

const char* TermGroupName(TermGroup g) {
  switch (g) {
    case TermGroup::kFaultFrequency:
      return "fault_frequency";
    case TermGroup::kFaultLevel:
      return "fault_level";
    case TermGroup::kFaultFloor:
      return "fault_floor";
    case TermGroup::kSideband:
      return "sideband";
    case TermGroup::kShaftFrequency:
      return "shaft_frequency";
    case TermGroup::kShaftLevel:
      return "shaft_level";
    case TermGroup::kElectricalLine:
      return "electrical_line";
    case TermGroup::kBandEnergy:
      return "band_energy";
    case TermGroup::kResonance:
      return "resonance";
    case TermGroup::kTimeStats:
      return "time_stats";
  }
  return "?";
}

double Line::level() const {
  const double a = std::isfinite(amplitude) ? amplitude : 0.0;
  const double f = std::isfinite(floor) ? floor : 0.0;
  return std::max(a, f);
}

void SignatureOptions::Validate() const {
  auto reject = [](const char* field, double v, const char* rule) {
    std::ostringstream os;
    os << "SignatureOptions::" << field << " = " << v << "; must be " << rule;
    throw ConfigError(os.str());
  };
  if (num_fault_harmonics < 1 || num_fault_harmonics > 20)
    reject("num_fault_harmonics", num_fault_harmonics, "in [1, 20]");
  if (num_shaft_orders < 1 || num_shaft_orders > 20)
    reject("num_shaft_orders", num_shaft_orders, "in [1, 20]");
  if (!(relative_half_width > 0 && relative_half_width <= 0.1))
    reject("relative_half_width", relative_half_width, "in (0, 0.1]");
  if (!(min_snr >= 1)) reject("min_snr", min_snr, ">= 1");
  if (num_line_harmonics < 0 || num_line_harmonics > 10)
    reject("num_line_harmonics", num_line_harmonics, "in [0, 10]");
  if (!(line_guard_hz >= 0)) reject("line_guard_hz", line_guard_hz, ">= 0");
  if (num_energy_bands < 2 || num_energy_bands > 100)
    reject("num_energy_bands", num_energy_bands, "in [2, 100]");
}

void ResidualOptions::Validate() const {
  auto reject = [](const char* field, double v, const char* rule) {
    std::ostringstream os;
    os << "ResidualOptions::" << field << " = " << v << "; must be " << rule;
    throw ConfigError(os.str());
  };
  if (!(frequency_scale > 0)) reject("frequency_scale", frequency_scale, "> 0");
  if (!(frequency_bins > 0)) reject("frequency_bins", frequency_bins, "> 0");
  if (!(resonance_scale > 0)) reject("resonance_scale", resonance_scale, "> 0");
  if (!(term_cap > 0)) reject("term_cap", term_cap, "> 0");
  if (!(missing_line_term >= 0 && missing_line_term <= term_cap))
    reject("missing_line_term", missing_line_term, "in [0, term_cap]");
}

std::vector<double> MakeLineCandidates(double fs_hz, const SignatureContext& c,
                                       const SignatureOptions& o) {
  std::vector<double> out;
  for (double base : {50.0, 60.0}) {
    for (int h = 1; h <= o.num_line_harmonics; ++h) {
      const double f = base * h;
      if (f >= 0.45 * fs_hz) continue;
      bool clash = false;
      for (int k = 1; k <= 4 * o.num_shaft_orders && c.shaft_speed_hz > 0; ++k) {
        if (std::abs(f - k * c.shaft_speed_hz) < o.line_guard_hz + o.relative_half_width * f)
          clash = true;
      }
      if (std::find(out.begin(), out.end(), f) != out.end()) clash = true;
      if (!clash) out.push_back(f);
    }
  }
  return out;
}

void ChooseBand(const std::vector<double>& x, double fs_hz, double fault_fundamental_hz,
                const SignatureOptions& options, double* low_hz, double* high_hz) {
  signal::FeatureOptions fo;
  fo.bands.num_harmonics = options.num_fault_harmonics;
  double highest = fault_fundamental_hz;
  if (!(highest > 0)) {
    fo.envelope.kurtogram.min_bandwidth_hz = fs_hz / 8;
    fo.kurtogram_fits_harmonics = false;
    highest = 1.0;
  }
  const signal::EnvelopeSpectrum es = signal::ComputeFaultEnvelope(x, fs_hz, highest, fo);
  *low_hz = es.band_low_hz;
  *high_hz = es.band_high_hz;
}

Signature ComputeSignature(const std::vector<double>& x, double fs_hz,
                           const SignatureContext& context, const SignatureOptions& options) {
  options.Validate();
  if (!(context.band_low_hz >= 0 && context.band_high_hz > context.band_low_hz &&
        context.band_high_hz <= 0.5 * fs_hz)) {
    std::ostringstream os;
    os << "SignatureContext band = [" << context.band_low_hz << ", " << context.band_high_hz
       << "] Hz; must lie inside [0, fs/2 = " << 0.5 * fs_hz << "]";
    throw ConfigError(os.str());
  }
  Signature s;
  s.fs_hz = fs_hz;
  s.duration_s = static_cast<double>(x.size()) / fs_hz;
  s.context = context;
  s.stats = signal::ComputeTimeStats(x);

  // Raw spectrum of the mean-removed signal.
  std::vector<double> xc(x);
  for (double& v : xc) v -= s.stats.mean;
  const signal::AmplitudeSpectrum raw = signal::ComputeAmplitudeSpectrum(xc, fs_hz);
  const double hw = options.relative_half_width;
  for (int k = 1; k <= options.num_shaft_orders; ++k) {
    const double f = k * context.shaft_speed_hz;
    s.shaft.push_back(Measure(raw, f, hw * f, options.min_snr));
  }
  for (double f : context.line_candidates_hz) {
    // Electrical lines are fixed: a tight window (they do not follow speed).
    s.line.push_back(Measure(raw, f, std::max(0.5, 0.002 * f), options.min_snr));
  }
  const double total = BandPower(raw, 1.0, 0.5 * fs_hz + 1);
  const double width = 0.5 * fs_hz / options.num_energy_bands;
  for (int b = 0; b < options.num_energy_bands; ++b) {
    const double lo = std::max(1.0, b * width);
    const double hi = b + 1 == options.num_energy_bands ? 0.5 * fs_hz + 1 : (b + 1) * width;
    s.band_energy_fraction.push_back(total > 0 ? BandPower(raw, lo, hi) / total : 0.0);
  }
  double num = 0, den = 0;
  for (std::size_t k = 1; k < raw.size(); ++k) {
    const double p = raw.amplitude[k] * raw.amplitude[k];
    num += raw.frequency_hz[k] * p;
    den += p;
  }
  s.spectral_centroid_hz = den > 0 ? num / den : 0.0;
  {
    // Power in 100 Hz cells, smoothed over ±2 cells; the largest cell in [500, 0.45·fs].
    const double cell = 100.0;
    const int ncell = static_cast<int>(0.5 * fs_hz / cell);
    std::vector<double> pc(static_cast<std::size_t>(ncell) + 1, 0.0);
    for (std::size_t k = 1; k < raw.size(); ++k) {
      const int c = std::min(ncell, static_cast<int>(raw.frequency_hz[k] / cell));
      pc[static_cast<std::size_t>(c)] += raw.amplitude[k] * raw.amplitude[k];
    }
    double best = -1;
    for (int c = 5; c <= ncell; ++c) {
      if ((c + 0.5) * cell > 0.45 * fs_hz) break;
      double v = 0;
      for (int j = std::max(0, c - 2); j <= std::min(ncell, c + 2); ++j) v += pc[j];
      if (v > best) {
        best = v;
        s.resonance_peak_hz = (c + 0.5) * cell;
      }
    }
  }
  s.band_power = BandPower(raw, context.band_low_hz, context.band_high_hz);

  if (context.family != Family::kNone && context.fault_fundamental_hz > 0) {
    signal::EnvelopeOptions eo;
    eo.band_low_hz = context.band_low_hz;
    eo.band_high_hz = context.band_high_hz;
    const signal::EnvelopeSpectrum ses = signal::ComputeEnvelopeSpectrum(xc, fs_hz, eo);
    const double f0 = context.fault_fundamental_hz;
    for (int k = 1; k <= options.num_fault_harmonics; ++k) {
      const double f = k * f0;
      s.fault.push_back(Measure(ses, f, std::max(hw * f, 2 * ses.resolution_hz), options.min_snr));
      const double sp = context.sideband_spacing_hz;
      // Sidebands: a window of ±hw·spacing (at least 1.5 bins) around k·f ∓ spacing, moved by
      // the line's own offset from k·f so that they follow the measured line.
      const double off =
          std::isfinite(s.fault.back().frequency_hz) ? s.fault.back().frequency_hz - f : 0.0;
      const double sw = std::max(0.05 * sp, 1.5 * ses.resolution_hz);
      s.lower_sideband.push_back(Measure(ses, f - sp + off, sw, options.min_snr));
      s.upper_sideband.push_back(Measure(ses, f + sp + off, sw, options.min_snr));
    }
    const double top = std::max(500.0, (options.num_fault_harmonics + 1) * f0);
    for (std::size_t k = 0; k < ses.size() && ses.frequency_hz[k] <= top; ++k) {
      s.ses_frequency_hz.push_back(ses.frequency_hz[k]);
      s.ses_amplitude.push_back(ses.amplitude[k]);
    }
  }
  return s;
}

double Residual::rss() const {
  double r = 0;
  for (const Term& t : terms) r += t.value * t.value;
  return r;
}

double Residual::combined() const {
  return terms.empty() ? 0.0 : std::sqrt(rss() / static_cast<double>(terms.size()));
}

double Residual::GroupRms(TermGroup g) const {
  double r = 0;
  int n = 0;
  for (const Term& t : terms) {
    if (t.group != g) continue;
    r += t.value * t.value;
    ++n;
  }
  return n > 0 ? std::sqrt(r / n) : kNaN;
}

Residual ComputeResidual(const Signature& m, const Signature& t, const ResidualOptions& o) {
  o.Validate();
  Residual r;
  const double cap = o.term_cap;
  auto add = [&](TermGroup g, std::string name, double v) {
    r.terms.push_back(Term{g, std::move(name), Clip(v, cap)});
  };
  auto sigma = [&](const Line& l, double duration_s) {
    return std::max(o.frequency_scale * l.frequency_hz,
                    o.frequency_bins / (std::max(duration_s, 1e-9) * std::max(l.snr, 1.0)));
  };
  auto freq_term = [&](const Line& lm, const Line& lt) {
    if (!lt.detected || !std::isfinite(lt.frequency_hz)) return o.missing_line_term;
    const double sm = sigma(lm, m.duration_s), st = sigma(lt, t.duration_s);
    return (lt.frequency_hz - lm.frequency_hz) / std::sqrt(sm * sm + st * st);
  };
  const std::string fam = FamilyName(m.context.family);
  const std::size_t nf = std::min(m.fault.size(), t.fault.size());
  const double pm = m.band_power, pt = t.band_power;
  for (std::size_t k = 0; k < nf; ++k) {
    const std::string h = fam + "_" + std::to_string(k + 1);
    const Line &lm = m.fault[k], &lt = t.fault[k];
    if (lm.detected) add(TermGroup::kFaultFrequency, h + "_freq", freq_term(lm, lt));
    if (!std::isfinite(lm.frequency_hz)) continue;
    add(TermGroup::kFaultLevel, h + "_level", SafeLog(lt.level() / pt) - SafeLog(lm.level() / pm));
    add(TermGroup::kFaultFloor, h + "_floor", SafeLog(lt.floor / pt) - SafeLog(lm.floor / pm));
    if (m.context.sideband_spacing_hz > 0 && k < m.lower_sideband.size() &&
        k < t.lower_sideband.size()) {
      for (int side = 0; side < 2; ++side) {
        const Line& sm = side == 0 ? m.lower_sideband[k] : m.upper_sideband[k];
        const Line& st = side == 0 ? t.lower_sideband[k] : t.upper_sideband[k];
        if (!std::isfinite(sm.frequency_hz)) continue;
        add(TermGroup::kSideband, h + (side == 0 ? "_lsb" : "_usb"),
            SafeLog(st.level() / pt) - SafeLog(sm.level() / pm));
      }
    }
  }
  const double rm = m.stats.std_dev, rt = t.stats.std_dev;
  for (std::size_t k = 0; k < std::min(m.shaft.size(), t.shaft.size()); ++k) {
    const std::string h = "shaft_" + std::to_string(k + 1);
    const Line &lm = m.shaft[k], &lt = t.shaft[k];
    if (lm.detected) add(TermGroup::kShaftFrequency, h + "_freq", freq_term(lm, lt));
    if (!std::isfinite(lm.frequency_hz)) continue;
    add(TermGroup::kShaftLevel, h + "_level", SafeLog(lt.level() / rt) - SafeLog(lm.level() / rm));
  }
  for (std::size_t k = 0; k < std::min(m.line.size(), t.line.size()); ++k) {
    if (!std::isfinite(m.line[k].frequency_hz)) continue;
    std::ostringstream name;
    name << "line_" << m.line[k].expected_hz << "hz";
    add(TermGroup::kElectricalLine, name.str(),
        SafeLog(t.line[k].level() / rt) - SafeLog(m.line[k].level() / rm));
  }
  for (std::size_t b = 0;
       b < std::min(m.band_energy_fraction.size(), t.band_energy_fraction.size()); ++b) {
    const double em = std::max(m.band_energy_fraction[b], 1e-6);
    const double et = std::max(t.band_energy_fraction[b], 1e-6);
    add(TermGroup::kBandEnergy, "band_" + std::to_string(b), std::log(et / em));
  }
  add(TermGroup::kResonance, "centroid",
      (t.spectral_centroid_hz - m.spectral_centroid_hz) /
          (o.resonance_scale * std::max(m.spectral_centroid_hz, 1.0)));
  add(TermGroup::kTimeStats, "kurtosis", SafeLog(t.stats.kurtosis) - SafeLog(m.stats.kurtosis));
  add(TermGroup::kTimeStats, "crest",
      SafeLog(t.stats.crest_factor) - SafeLog(m.stats.crest_factor));

  r.fault_frequency_error_pct = kNaN;
  r.twin_fault_hz = kNaN;
  r.measured_fault_hz = kNaN;
  if (!m.fault.empty() && !t.fault.empty()) {
    r.measured_fault_hz = m.fault[0].frequency_hz;
    r.twin_fault_hz = t.fault[0].frequency_hz;
    if (m.fault[0].detected && t.fault[0].detected && std::isfinite(r.twin_fault_hz)) {
      r.fault_frequency_error_pct =
          100.0 * std::abs(r.twin_fault_hz - r.measured_fault_hz) / r.measured_fault_hz;
    }
  }
  r.rms_error_pct = Pct(t.stats.rms, m.stats.rms);
  r.kurtosis_error_pct = Pct(t.stats.kurtosis, m.stats.kurtosis);
  r.crest_error_pct = Pct(t.stats.crest_factor, m.stats.crest_factor);
  return r;
}

Residual AverageResiduals(const std::vector<Residual>& replicates) {
  BT_DEMAND(!replicates.empty());
  if (replicates.size() == 1) return replicates.front();
  Residual r = replicates.front();
  const double n = static_cast<double>(replicates.size());
  for (std::size_t k = 0; k < r.terms.size(); ++k) {
    double s = 0;
    for (const Residual& x : replicates) {
      if (x.terms.size() != r.terms.size() || x.terms[k].name != r.terms[k].name)
        throw DataError("AverageResiduals: twin replicates gave different residual terms");
      s += x.terms[k].value;
    }
    r.terms[k].value = s / n;
  }
  // The twin line: the mean over the replicates that detected it (those with a headline error)
  // when the measured fundamental was detected, else over those that found a peak at all.
  const bool measured_detected =
      std::any_of(replicates.begin(), replicates.end(),
                  [](const Residual& x) { return std::isfinite(x.fault_frequency_error_pct); });
  double f = 0;
  int found = 0;
  for (const Residual& x : replicates) {
    const bool use = measured_detected ? std::isfinite(x.fault_frequency_error_pct)
                                       : std::isfinite(x.twin_fault_hz);
    if (use) {
      f += x.twin_fault_hz;
      ++found;
    }
  }
  r.twin_fault_hz = found > 0 ? f / found : kNaN;
  r.fault_frequency_error_pct =
      measured_detected
          ? 100.0 * std::abs(r.twin_fault_hz - r.measured_fault_hz) / r.measured_fault_hz
          : kNaN;
  auto mean = [&](double Residual::*field) {
    double s = 0;
    for (const Residual& x : replicates) s += x.*field;
    return s / n;
  };
  r.rms_error_pct = mean(&Residual::rms_error_pct);
  r.kurtosis_error_pct = mean(&Residual::kurtosis_error_pct);
  r.crest_error_pct = mean(&Residual::crest_error_pct);
  return r;
}

Residual Concatenate(const std::vector<Residual>& parts) {
  Residual r;
  auto mean_abs = [&](double Residual::*field) {
    double s = 0;
    int n = 0;
    for (const Residual& p : parts) {
      if (std::isfinite(p.*field)) {
        s += std::abs(p.*field);
        ++n;
      }
    }
    return n > 0 ? s / n : kNaN;
  };
  for (const Residual& p : parts) r.terms.insert(r.terms.end(), p.terms.begin(), p.terms.end());
  r.fault_frequency_error_pct = mean_abs(&Residual::fault_frequency_error_pct);
  r.rms_error_pct = mean_abs(&Residual::rms_error_pct);
  r.kurtosis_error_pct = mean_abs(&Residual::kurtosis_error_pct);
  r.crest_error_pct = mean_abs(&Residual::crest_error_pct);
  r.twin_fault_hz = parts.size() == 1 ? parts[0].twin_fault_hz : kNaN;
  r.measured_fault_hz = parts.size() == 1 ? parts[0].measured_fault_hz : kNaN;
  return r;
}

}  // namespace bt::update
