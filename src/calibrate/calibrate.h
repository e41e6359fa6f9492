// calibrate: from a run-to-failure measurement to a calibrated twin degradation curve.
//
//   run → feature trend (both channels) → health indicator + FPT → exponential law on the
//   indicator → twin map at the run's condition → defect-size trajectory d(t) → exponential
//   law on d(t) (the paper's parameter degradation curve).
//
// Every step and decision is described in docs/calibration.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "calibrate/feature_trend.h"
#include "calibrate/twin_map.h"
#include "common/progress.h"
#include "common/provenance.h"
#include "fit/fit_degradation.h"
#include "fit/fpt.h"
#include "identify/identify_structure.h"

namespace bt::calibrate {

struct CalibrateOptions {
  /// Health-indicator channel; "" = the channel whose RMS rises most (median of the last 10%
  /// of snapshots over the median of the first 20%).
  std::string channel;
  long min_snapshots = 8;          ///< Fewer → DataError.
  int min_degradation_points = 4;  ///< Snapshots needed after the FPT for the fits.
  /// A trend whose last-10% RMS is less than this factor above its first-20% RMS is "flat".
  double min_rise_factor = 1.2;
  TrendOptions trend;
  fit::FptOptions fpt = fit::PersistentFptOptions();  ///< FPT with the persistence check.
  /// Law on the indicator (RMS in m/s², the paper's unit). Growth-law acceptance (positive
  /// rate, R² floor; docs/fit.md §7): a law that fails it is never exported as usable.
  fit::FitOptions indicator_fit = fit::GrowthLawOptions();
  fit::FitOptions defect_fit = fit::GrowthLawOptions();  ///< Law on the defect width d(t).
  /// Structure identification on the most excited snapshot after the FPT, before the twin
  /// map (docs/identify.md). line_spacing_hz and min_band_hz at 0 are set from the fault line
  /// f: spacing f, band 4·f.
  identify::StructureOptions structure;
  bool identify_structure = true;
  TwinMapOptions twin_map;
  InversionWeights weights;
  std::uint64_t seed = 1;  ///< Twin-map noise; recorded in the provenance.
  void Validate() const;
};

struct DefectPoint {
  long index = 0;
  double time_s = 0;
  double width_m = 0;
  double depth_m = 0;
  double distance = 0;
  bool saturated = false;
  bool used_in_fit = false;
};

struct Calibration {
  RunSource run;
  FeatureTrend trend;
  std::string indicator_channel;
  std::vector<double> indicator_g;  ///< RMS of the indicator channel per snapshot [g].
  fit::FptResult fpt;
  double fpt_time_s = 0;
  double healthy_rms_g = 0;
  fit::DegradationFit indicator_law;  ///< A(t − t_FPT) in m/s².
  /// The structure identified from `structure_snapshot` (absent when not attempted or the
  /// snapshot was too short); applied to the twin map when `structure_applied`.
  std::optional<identify::IdentifiedStructure> structure;
  std::string structure_snapshot;
  bool structure_applied = false;
  TwinMap map;
  std::vector<DefectPoint> defect;  ///< One per snapshot.
  fit::DegradationFit defect_law;   ///< d(t − t_FPT) in m.
  double defect_r_squared = 0;      ///< Of the law against d(t), over the fitted points.
  Provenance provenance;
  std::vector<std::string> notes;  ///< Assumptions, substitutions, warnings.
};

/// Runs the whole pipeline. DataError for unusable input (too few snapshots, non-monotonic
/// time, a flat trend, no FPT); SolverError when a fit is unusable.
Calibration Calibrate(const RunSource& run, const CalibrateOptions& options,
                      const Progress& progress);

/// The defect width the fitted curve gives at run time t_s [m].
double DefectWidthAt(const Calibration& c, double t_s);

}  // namespace bt::calibrate
