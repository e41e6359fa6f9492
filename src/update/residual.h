// The residual between a measured recording and the twin at the same operating condition
// (docs/update.md §1).
//
// Both signals are reduced to a Signature by one code path (measured and simulated alike); a
// Residual is the difference of two Signatures, as a vector of dimensionless terms grouped by
// what they describe. Every term is scale-free: frequencies relative to a fixed fraction of the
// line frequency, amplitudes as natural-log ratios of normalised levels, so that a recording
// with a different sensor gain gives the same residual.
#pragma once

#include <string>
#include <vector>

#include "ingest/recording.h"
#include "signal/fault_frequencies.h"
#include "signal/time_stats.h"

namespace bt::update {

/// Which fault family the envelope terms follow. kNone: no envelope line terms.
enum class Family { kNone, kBpfo, kBpfi, kBsf2x };
/// "none", "bpfo", "bpfi", "bsf_2x".
const char* FamilyName(Family f);
/// The family a declared fault leads to: outer → BPFO, inner → BPFI, ball → 2×BSF, else none.
Family FamilyForFault(ingest::FaultType fault);

struct SignatureOptions {
  int num_fault_harmonics = 5;  ///< Envelope harmonics 1..K of the fault fundamental.
  int num_shaft_orders = 4;     ///< Raw-spectrum shaft orders 1..K.
  /// Search half-width around an expected line, as a fraction of its frequency.
  double relative_half_width = 0.02;
  double min_snr = 4.0;  ///< A line is "detected" at bin/median-floor >= this.
  /// Electrical line candidates: harmonics 1..3 of 50 and of 60 Hz below 0.45·fs. A candidate
  /// within `line_guard_hz` of a shaft order or fault harmonic is left out (it would measure
  /// the mechanical line, e.g. 60 Hz beside 2×29.95 Hz on CWRU).
  int num_line_harmonics = 3;
  double line_guard_hz = 2.0;
  int num_energy_bands = 12;  ///< Equal-width bands over [0, fs/2].
  void Validate() const;
};

/// Where the lines of one recording are expected. For a measured record: the declared speed
/// and the kinematic fundamental at it; for the twin: its own speed and effective geometry.
struct SignatureContext {
  double shaft_speed_hz = 0.0;  ///< Centre of the shaft-order search.
  Family family = Family::kNone;
  double fault_fundamental_hz = 0.0;  ///< Centre of the envelope search (ignored for kNone).
  double sideband_spacing_hz = 0.0;   ///< f_r for BPFO/BPFI, FTF for 2×BSF.
  /// The demodulation band. Measured and twin use the same band (the measured record's),
  /// so that the envelope terms compare like with like.
  double band_low_hz = 0.0;
  double band_high_hz = 0.0;
  /// Line-frequency candidates (Hz); filled by MakeLineCandidates.
  std::vector<double> line_candidates_hz;
};

/// One spectral line. Amplitudes in the signal unit (raw spectrum) or its square (SES).
struct Line {
  double expected_hz = 0.0;
  double frequency_hz = 0.0;  ///< Sub-bin estimate; NaN when the window held no bin.
  double amplitude = 0.0;     ///< Scalloping-corrected.
  double floor = 0.0;         ///< Median bin amplitude around the line.
  double snr = 0.0;
  bool detected = false;
  /// max(amplitude, floor): the level used in log ratios (a missing line reads as its floor).
  double level() const;
};

struct Signature {
  double fs_hz = 0.0;
  double duration_s = 0.0;
  SignatureContext context;
  signal::TimeStats stats;
  std::vector<Line> shaft;  ///< Orders 1..K in the raw spectrum.
  std::vector<Line> line;   ///< context.line_candidates_hz in the raw spectrum.
  std::vector<Line> fault;  ///< Harmonics 1..K of the fundamental in the SES.
  std::vector<Line> lower_sideband, upper_sideband;  ///< k·f ∓ spacing in the SES.
  double band_power = 0.0;                   ///< Mean power of the signal in the demodulation band.
  std::vector<double> band_energy_fraction;  ///< Share of the power in each equal band.
  double spectral_centroid_hz = 0.0;         ///< Power-weighted mean frequency of the raw spectrum.
  double resonance_peak_hz = 0.0;  ///< Max of the 1/3-octave-smoothed spectrum in [500, 0.45 fs].
  /// The SES up to (K + 1)·fundamental (or 500 Hz), for the plots.
  std::vector<double> ses_frequency_hz, ses_amplitude;
};

/// Electrical line candidates for a record at fs_hz with lines at the given speed (see
/// SignatureOptions::line_guard_hz).
std::vector<double> MakeLineCandidates(double fs_hz, const SignatureContext& context,
                                       const SignatureOptions& options);

/// Measures the signature of `x`. The band must lie inside (0, fs/2). DataError for an empty or
/// non-finite signal; ConfigError for bad options.
Signature ComputeSignature(const std::vector<double>& x, double fs_hz,
                           const SignatureContext& context, const SignatureOptions& options);

/// The demodulation band a measured record is analysed in: the fast kurtogram's best band
/// among those at least (K + 1)·fundamental wide (signal::ComputeFaultEnvelope), or, without a
/// fault family, among bands at least fs/8 wide.
void ChooseBand(const std::vector<double>& x, double fs_hz, double fault_fundamental_hz,
                const SignatureOptions& options, double* low_hz, double* high_hz);

/// The residual term groups (docs/update.md §1.2).
enum class TermGroup {
  kFaultFrequency,  ///< (f_t − f_m)/σ_f (ResidualOptions::frequency_scale), envelope harmonics.
  kFaultLevel,      ///< ln(A_t/P_t) − ln(A_m/P_m), A = line level, P = band power.
  kFaultFloor,      ///< The same with the floor around each harmonic (smearing by slip).
  kSideband,        ///< ln levels of the k·f ∓ spacing sidebands over P.
  kShaftFrequency,  ///< Shaft orders, like kFaultFrequency.
  kShaftLevel,      ///< ln(a/σ_x) of the shaft orders (σ_x: the signal's standard deviation).
  kElectricalLine,  ///< ln(a/σ_x) at the line-frequency candidates.
  kBandEnergy,      ///< ln of each band's power share.
  kResonance,       ///< (c_t − c_m)/(resonance_scale·c_m), spectral centroid.
  kTimeStats,       ///< ln ratios of kurtosis and crest factor.
};
const char* TermGroupName(TermGroup g);
constexpr int kNumTermGroups = 10;

struct ResidualOptions {
  /// A frequency term is Δf/sqrt(σ_m² + σ_t²), σ = max(frequency_scale·f, frequency_bins/(T·snr))
  /// for a record of T seconds: the sub-bin estimate's scatter falls with the line's SNR, so a
  /// clean line weighs more than a weak one, and a perfect model leaves terms of order 1.
  double frequency_scale = 1e-4;
  double frequency_bins = 1.0;
  double resonance_scale = 0.05;  ///< A 5% centroid error counts 1.
  double term_cap = 10.0;         ///< Each term is clipped to ±cap (one outlier cannot dominate).
  /// A line the measured record shows but the twin does not: its frequency term is this.
  double missing_line_term = 3.0;
  void Validate() const;
};

struct Term {
  TermGroup group = TermGroup::kFaultFrequency;
  std::string name;  ///< e.g. "bpfo_2_freq", "shaft_1_level", "band_3".
  double value = 0.0;
};

/// The residual of a twin signature against a measured one. The set of terms depends only on
/// the measured signature (which lines it shows), so residuals of different twins against the
/// same measurement have the same length and can be compared by their sums of squares.
struct Residual {
  std::vector<Term> terms;
  double rss() const;
  /// sqrt(mean of squares): the combined, scale-free residual.
  double combined() const;
  /// The combined residual of one group (NaN when the group has no terms).
  double GroupRms(TermGroup g) const;
  /// Headline: 100·|f_t − f_m|/f_m of the fault fundamental (sub-bin); NaN when the measured
  /// fundamental is not detected or the twin's is not found.
  double fault_frequency_error_pct = 0.0;
  double twin_fault_hz = 0.0, measured_fault_hz = 0.0;
  /// Feature errors 100·(t − m)/m (signed).
  double rms_error_pct = 0.0, kurtosis_error_pct = 0.0, crest_error_pct = 0.0;
};

Residual ComputeResidual(const Signature& measured, const Signature& twin,
                         const ResidualOptions& options);

/// The mean of residuals of several twin replicates (other seeds) against one measurement:
/// term by term (they must have the same terms), the twin fault line as the mean of the
/// replicates that found it (the headline error is recomputed from it), and the mean signed
/// feature errors. DataError if the term lists differ.
Residual AverageResiduals(const std::vector<Residual>& replicates);

/// Concatenates residuals (several records); the headline and feature errors are averaged
/// (mean of |.| for the percentages), ignoring NaN.
Residual Concatenate(const std::vector<Residual>& parts);

}  // namespace bt::update
