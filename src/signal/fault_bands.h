// Fault-band metrics on an (envelope) spectrum and the choice of the dominant fault family
// (docs/signal.md §5).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "signal/fault_frequencies.h"
#include "signal/spectrum.h"

namespace bt::signal {

enum class FaultFamily { kFtf, kBpfo, kBpfi, kBsfSpin, kBsf2x };
/// "ftf", "bpfo", "bpfi", "bsf_spin", "bsf_2x".
const char* FaultFamilyName(FaultFamily family);
/// The family's fundamental in Hz.
double FamilyFundamentalHz(const FaultFrequencies& f, FaultFamily family);
/// Expected sideband spacing (Smith & Randall 2015, Table 1): f_r for BPFI, FTF for the ball
/// families, 0 (none) for BPFO and FTF.
double FamilySidebandSpacingHz(const FaultFrequencies& f, FaultFamily family);

struct FaultBandOptions {
  int num_harmonics = 3;  ///< Harmonics 1..K of the fundamental.
  /// Search half-width around k·f as a fraction of k·f (1–2% slip, Smith & Randall 2015).
  double relative_half_width = 0.02;
  int min_half_width_bins = 2;  ///< …but never narrower than this many bins.
  PeakOptions peak;             ///< Noise-floor window.
  void Validate() const;
};

struct HarmonicMetrics {
  int order = 1;             ///< k.
  double expected_hz = 0.0;  ///< k·fundamental.
  SpectralPeak line;
  SpectralPeak lower_sideband;  ///< Near k·f − spacing; found = false if no spacing.
  SpectralPeak upper_sideband;  ///< Near k·f + spacing.
};

struct FaultBandMetrics {
  double fundamental_hz = 0.0;
  double sideband_spacing_hz = 0.0;
  std::vector<HarmonicMetrics> harmonics;  ///< k = 1..num_harmonics.
};

/// Measures harmonics 1..K of `fundamental_hz` (and, if sideband_spacing_hz > 0, one sideband on
/// each side of each harmonic). Harmonics above the spectrum's range come back not found.
/// ConfigError for bad options or a fundamental that is not finite and > 0.
FaultBandMetrics MeasureFaultFamily(const AmplitudeSpectrum& spectrum, double fundamental_hz,
                                    const FaultBandOptions& options,
                                    double sideband_spacing_hz = 0.0);

struct DiagnosisOptions {
  FaultBandOptions bands;
  /// A harmonic counts as detected when its SNR (bin amplitude / median floor) reaches this.
  double min_snr = 4.0;
  /// A family is a candidate only if its fundamental and at least this many of its
  /// harmonics (fundamental included) are detected.
  int min_detected_harmonics = 2;
  void Validate() const;
};

struct FamilyScore {
  FaultFamily family = FaultFamily::kBpfo;
  int detected_harmonics = 0;
  bool candidate = false;
  double score = 0.0;  ///< Σ bin amplitudes of the detected harmonics.
  FaultBandMetrics metrics;
};

struct Diagnosis {
  std::optional<FaultFamily> dominant;  ///< nullopt = "none".
  std::vector<FamilyScore> families;    ///< BPFO, BPFI, 2×BSF, FTF, in that order.
  std::string DominantName() const { return dominant ? FaultFamilyName(*dominant) : "none"; }
};

/// The dominant family among BPFO, BPFI, 2×BSF and FTF: the candidate (see DiagnosisOptions)
/// with the largest score; "none" when no family is a candidate.
Diagnosis DiagnoseFaultFamily(const AmplitudeSpectrum& spectrum, const FaultFrequencies& lines,
                              const DiagnosisOptions& options = {});

}  // namespace bt::signal
