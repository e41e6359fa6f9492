#include "signal/fault_bands.h"

#include <cmath>
#include <string>

#include "common/error.h"

namespace bt::signal {

const char* FaultFamilyName(FaultFamily family) {
  switch (family) {
    case FaultFamily::kFtf:
      return "ftf";
    case FaultFamily::kBpfo:
      return "bpfo";
    case FaultFamily::kBpfi:
      return "bpfi";
    case FaultFamily::kBsfSpin:
      return "bsf_spin";
    case FaultFamily::kBsf2x:
      return "bsf_2x";
  }
  return "unknown";
}

double FamilyFundamentalHz(const FaultFrequencies& f, FaultFamily family) {
  switch (family) {
    case FaultFamily::kFtf:
      return f.ftf_hz;
    case FaultFamily::kBpfo:
      return f.bpfo_hz;
    case FaultFamily::kBpfi:
      return f.bpfi_hz;
    case FaultFamily::kBsfSpin:
      return f.bsf_spin_hz;
    case FaultFamily::kBsf2x:
      return f.bsf_2x_hz;
  }
  return 0.0;
}

double FamilySidebandSpacingHz(const FaultFrequencies& f, FaultFamily family) {
  switch (family) {
    case FaultFamily::kBpfi:
      return f.shaft_speed_hz;
    case FaultFamily::kBsfSpin:
    case FaultFamily::kBsf2x:
      return f.ftf_hz;
    default:
      return 0.0;
  }
}

void FaultBandOptions::Validate() const {
  if (num_harmonics < 1 || num_harmonics > 100)
    throw ConfigError("FaultBandOptions::num_harmonics = " + std::to_string(num_harmonics) +
                      "; must be in [1, 100]");
  if (!(relative_half_width > 0 && relative_half_width < 0.5))
    throw ConfigError("FaultBandOptions::relative_half_width = " +
                      std::to_string(relative_half_width) + "; must be in (0, 0.5)");
  if (min_half_width_bins < 1)
    throw ConfigError("FaultBandOptions::min_half_width_bins = " +
                      std::to_string(min_half_width_bins) + "; must be >= 1");
  peak.Validate();
}

void DiagnosisOptions::Validate() const {
  bands.Validate();
  if (!(min_snr >= 1) || !std::isfinite(min_snr))
    throw ConfigError("DiagnosisOptions::min_snr = " + std::to_string(min_snr) + "; must be >= 1");
  if (min_detected_harmonics < 1 || min_detected_harmonics > bands.num_harmonics)
    throw ConfigError(
        "DiagnosisOptions::min_detected_harmonics = " + std::to_string(min_detected_harmonics) +
        "; must be in [1, bands.num_harmonics = " + std::to_string(bands.num_harmonics) + "]");
}

FaultBandMetrics MeasureFaultFamily(const AmplitudeSpectrum& spectrum, double fundamental_hz,
                                    const FaultBandOptions& options, double sideband_spacing_hz) {
  options.Validate();
  if (!(fundamental_hz > 0) || !std::isfinite(fundamental_hz))
    throw ConfigError("MeasureFaultFamily: fundamental_hz = " + std::to_string(fundamental_hz) +
                      "; must be finite and > 0");
  if (!(sideband_spacing_hz >= 0) || !std::isfinite(sideband_spacing_hz))
    throw ConfigError("MeasureFaultFamily: sideband_spacing_hz = " +
                      std::to_string(sideband_spacing_hz) + "; must be finite and >= 0");
  FaultBandMetrics m;
  m.fundamental_hz = fundamental_hz;
  m.sideband_spacing_hz = sideband_spacing_hz;
  const double min_hw = options.min_half_width_bins * spectrum.resolution_hz;
  for (int k = 1; k <= options.num_harmonics; ++k) {
    HarmonicMetrics h;
    h.order = k;
    h.expected_hz = k * fundamental_hz;
    const double hw = std::max(options.relative_half_width * h.expected_hz, min_hw);
    h.line = FindPeak(spectrum, h.expected_hz, hw, options.peak);
    if (sideband_spacing_hz > 0) {
      // Centred on the found line, when there is one: the sidebands follow the carrier's slip.
      const double c = h.line.found ? h.line.frequency_hz : h.expected_hz;
      const double sb_hw = std::max(options.relative_half_width * sideband_spacing_hz, min_hw);
      if (c - sideband_spacing_hz > 0)
        h.lower_sideband = FindPeak(spectrum, c - sideband_spacing_hz, sb_hw, options.peak);
      h.upper_sideband = FindPeak(spectrum, c + sideband_spacing_hz, sb_hw, options.peak);
    }
    m.harmonics.push_back(h);
  }
  return m;
}

Diagnosis DiagnoseFaultFamily(const AmplitudeSpectrum& spectrum, const FaultFrequencies& lines,
                              const DiagnosisOptions& options) {
  options.Validate();
  Diagnosis d;
  double best = -1.0;
  for (FaultFamily family :
       {FaultFamily::kBpfo, FaultFamily::kBpfi, FaultFamily::kBsf2x, FaultFamily::kFtf}) {
    FamilyScore fs;
    fs.family = family;
    fs.metrics = MeasureFaultFamily(spectrum, FamilyFundamentalHz(lines, family), options.bands,
                                    FamilySidebandSpacingHz(lines, family));
    bool fundamental = false;
    for (const HarmonicMetrics& h : fs.metrics.harmonics) {
      if (h.line.found && h.line.snr >= options.min_snr) {
        ++fs.detected_harmonics;
        fs.score += h.line.bin_amplitude;
        if (h.order == 1) fundamental = true;
      }
    }
    fs.candidate = fundamental && fs.detected_harmonics >= options.min_detected_harmonics;
    if (fs.candidate && fs.score > best) {
      best = fs.score;
      d.dominant = family;
    }
    d.families.push_back(std::move(fs));
  }
  return d;
}

}  // namespace bt::signal
