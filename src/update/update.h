// update: close the loop between the twin and a measurement (docs/update.md).
//
//   measured record(s) + declared twin → residual → rank the effects of the library by AIC on
//   the residual → add the best, refit its parameters (bounded, common random numbers) →
//   keep it only if the held-out residual falls by >= 5% → repeat; 95% intervals by profile
//   likelihood; "no improvement" or "not identifiable" when the data say so.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "common/progress.h"
#include "ingest/recording.h"
#include "twin/twin_parameters.h"
#include "update/effects.h"
#include "update/residual.h"

namespace bt::update {

struct UpdateOptions {
  SignatureOptions signature;
  ResidualOptions residual;
  double twin_duration_s = 1.0;  ///< Length of each twin simulation (after discard_s).
  double twin_discard_s = 0.2;   ///< Settling time simulated and dropped.
  /// Seed of every twin simulation (common random numbers: the same for every evaluation).
  std::uint64_t seed = 1;
  /// Twin simulations per evaluation, each with its own seed (the same set for every
  /// evaluation), whose residual terms are averaged. One realisation of the twin's noise and
  /// slip scatters the fit and raises the residual floor; R replicates cut that scatter by √R
  /// at R times the cost (docs/update.md §3.1). 1 reproduces a single-seed twin.
  int twin_replicates = 4;
  /// Replicates while ranking the candidates (the costliest part: every effect is searched).
  /// Ranking only orders them; the chosen effect is refitted and judged with twin_replicates.
  int ranking_replicates = 1;
  /// Parametric bootstrap of an accepted effect's parameters: this many pseudo-measured
  /// records are simulated from the updated twin with fresh seeds and refitted, each against a
  /// fresh single-seed twin, so that the intervals include the measured record's own
  /// realisation, which the profile likelihood cannot see (§3.5). 0: profile intervals only.
  int bootstrap_replicates = 8;
  int bootstrap_evaluations = 10;         ///< Simulations per bootstrap refit.
  std::string twin_channel = "vertical";  ///< Twin channel compared with the measured one.
  int max_steps = 4;                      ///< Effects added at most.
  /// Keep an effect only if it explains this fraction of the held-out residual sum of squares.
  double min_holdout_improvement = 0.05;
  double min_aic_drop = 2.0;  ///< ...and lowers the fit AIC by at least this.
  /// ...and, when > 0, takes at least this share of its fit gain (sum of squares) from the
  /// residual groups of its own signature (EffectSpec::explains): an effect that mostly soaks
  /// up terms no effect stands for is model mismatch, not that effect (docs/update.md §3.6).
  /// Off by default: at 0.5 it stopped slip on an independent model where nothing was hidden,
  /// but it also dropped the CWRU 234/235 update and two twin unbalance cases (§5.1b).
  double min_signature_share = 0.0;
  /// After the loop, a residual group whose RMS exceeds this many times the RMS that two
  /// twins of the final model leave between them (and 0.3) is reported as unexplained.
  double unexplained_factor = 3.0;
  int ranking_evaluations = 10;  ///< Simulations per candidate while ranking (1-D search).
  int refit_evaluations = 24;    ///< Simulations for the final refit of the chosen effect.
  int profile_evaluations = 6;   ///< Bisection steps per interval end.
  /// Two effects whose residual changes have cosine >= this and AICs within min_aic_drop are
  /// "not identifiable" apart.
  double identifiability_cosine = 0.98;
  std::vector<EffectKind> candidates = AllEffects();
  /// Twin simulations run at once (0: every core). The result is the same for every value:
  /// each simulation has its own slot and seed, never the thread's (docs/update.md §3.1).
  int jobs = 0;
  void Validate() const;
};

/// One measured record (or segment) with the twin declared for it.
struct Case {
  std::string label;            ///< e.g. "cwru/130 (first half)".
  std::vector<double> samples;  ///< The measured channel.
  double fs_hz = 0.0;
  twin::TwinParameters declared;  ///< Geometry, declared speed and load, defect, structure.
  Family family = Family::kNone;
  /// Where the record's speed and load came from, e.g. "speed: file; load: twin default".
  std::string condition_source;
};

struct UpdateProblem {
  std::vector<Case> fit;
  std::vector<Case> holdout;        ///< May be empty: then the loop cannot test transfer.
  std::string holdout_description;  ///< e.g. "second half of the same record".
};

/// The twin declared for a measured recording: DefaultTwinParameters of the recording's bearing
/// id when it is "6205", "6203" or "uer204" (else the 6205 structure with the recording's
/// geometry), its declared speed and load (load 0 keeps the default), and a defect at the
/// declared fault. `resonator_frequency_hz` > 0 overrides the structure's resonator.
twin::TwinParameters DeclaredTwin(const ingest::Recording& rec, ingest::FaultType fault,
                                  double resonator_frequency_hz = 0.0);

/// A Case from one channel of a recording, optionally a sample range [begin, end).
Case MakeCase(const ingest::Recording& rec, const std::string& channel, ingest::FaultType fault,
              const std::string& label, std::size_t begin = 0, std::size_t end = 0,
              double resonator_frequency_hz = 0.0);

/// One measured input: a recording (bearing, condition set), the channel, the declared fault.
struct MeasuredInput {
  ingest::Recording recording;
  std::string channel;
  ingest::FaultType fault = ingest::FaultType::kUnknown;
  std::string label;
  /// Where recording.condition came from (reported per record), e.g. "speed: file; load: --load".
  std::string condition_source;
};

/// Cases from inputs. Without held-out inputs, each fit record is split in halves: the first
/// half is fitted and the second half held out (and holdout_description says so).
UpdateProblem MakeProblem(const std::vector<MeasuredInput>& fit,
                          const std::vector<MeasuredInput>& holdout,
                          double resonator_frequency_hz = 0.0);

struct ParamEstimate {
  std::string name, unit;
  double value = 0.0;
  /// The reported 95% interval: the hull of the profile-likelihood interval and the
  /// bootstrap interval value ± t(0.975, n−1)·sd (docs/update.md §3.5).
  double lower95 = 0.0, upper95 = 0.0;
  double profile_lower95 = 0.0, profile_upper95 = 0.0;  ///< Conditional on the twin's seeds.
  double bootstrap_sd = 0.0;  ///< sd of the bootstrap refits; 0 when not run.
  int bootstrap_n = 0;        ///< Bootstrap refits behind bootstrap_sd.
  bool lower_at_bound = false, upper_at_bound = false;
  bool identifiable = true;  ///< False when the profile is flat to both bounds.
};

/// The error metrics reported before and after each step (docs/update.md §1.3).
struct Metrics {
  double fault_frequency_error_pct = 0.0;  ///< Mean over the cases.
  double combined = 0.0;                   ///< sqrt(mean square) of every term.
  double envelope = 0.0;                   ///< Fault-line frequency, level, floor and sidebands.
  double raw_lines = 0.0;                  ///< Shaft orders and electrical lines.
  double spectral_distance = 0.0;          ///< Band energies.
  double resonance = 0.0;                  ///< Centroid term.
  double rms_error_pct = 0.0, kurtosis_error_pct = 0.0, crest_error_pct = 0.0;
  double aic = 0.0;  ///< n·ln(RSS/n) + 2k.
  int num_terms = 0;
};

struct CandidateScore {
  EffectKind effect = EffectKind::kSpeedError;
  bool applicable = true;
  std::vector<double> values;
  double combined = 0.0;  ///< Fit residual after the ranking search.
  double aic = 0.0;
};

struct Step {
  EffectKind effect = EffectKind::kSpeedError;
  bool accepted = false;
  std::vector<ParamEstimate> params;
  Metrics fit_before, fit_after, holdout_before, holdout_after;
  std::vector<CandidateScore> ranking;    ///< Best first.
  std::vector<EffectKind> confused_with;  ///< Effects not identifiable apart from this one.
  std::string note;
};

/// The headline metric per record, before and after the whole update.
struct CaseError {
  std::string label;
  bool held_out = false;
  double measured_fault_hz = 0.0;
  double twin_before_hz = 0.0, twin_after_hz = 0.0;
  double error_before_pct = 0.0, error_after_pct = 0.0;  ///< NaN when a line is not detected.
  double combined_before = 0.0, combined_after = 0.0;
  /// The record's own operating condition, as the declared twin ran it, and its source.
  double shaft_speed_hz = 0.0, radial_load_n = 0.0;
  std::string condition_source;
};

/// What the update concluded. The enum is what code compares; the message is what the JSON
/// and the report print.
enum class VerdictKind {
  kImproved,         ///< At least one effect was added.
  kNoImprovement,    ///< No effect passed the acceptance checks.
  kNotIdentifiable,  ///< The best effect could not be told apart from another (or its profile).
  /// Nothing was added, yet residual groups stand far above the twin-vs-twin floor: a model
  /// mismatch that no effect of the library explains (UpdateResult::unexplained).
  kUnexplainedResidual,
};
/// "improved", "no improvement", "not identifiable", "unexplained residual".
const char* VerdictName(VerdictKind kind);

struct Verdict {
  VerdictKind kind = VerdictKind::kNoImprovement;
  /// "improved: a, b" | "no improvement" | "not identifiable: a vs b", with
  /// "; then <why the loop stopped>" after the added effects.
  std::string message;
};
std::ostream& operator<<(std::ostream& os, const Verdict& v);

struct UpdateResult {
  std::vector<Step> steps;  ///< Accepted steps, then the rejected final attempt if any.
  Verdict verdict;
  std::vector<EffectKind> added;
  /// Residual groups of the final model (held-out data, else fit data) far above the noise
  /// floor that no added effect explains, largest first (options.unexplained_factor).
  std::vector<TermGroup> unexplained;
  Metrics initial_fit, initial_holdout, final_fit, final_holdout;
  std::vector<CaseError> cases;  ///< Every fit and held-out record.
  std::string holdout_description;
  /// For the plots: the first fit case's measured SES and the twin's before and after.
  Signature measured, twin_before, twin_after;
  long simulations = 0;
  std::vector<std::string> notes;
};

/// Runs the attribution loop. ConfigError for bad options or an empty fit set; DataError for a
/// bad measured signal. Non-improvement and non-identifiability are results, not errors.
UpdateResult RunUpdate(const UpdateProblem& problem, const UpdateOptions& options,
                       const Progress& progress);

/// The twin of a case with the given effects applied (values in each spec's order).
twin::TwinParameters ApplyEffects(const twin::TwinParameters& declared,
                                  const std::vector<EffectKind>& effects,
                                  const std::vector<std::vector<double>>& values);

}  // namespace bt::update
