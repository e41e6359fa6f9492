// The twin map: condition indicators of the twin as a function of defect size, at a run's
// operating condition, and its inverse (measured indicators → defect size). docs/calibration.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "calibrate/feature_trend.h"
#include "common/progress.h"
#include "twin/twin_parameters.h"

namespace bt::calibrate {

/// The growth path along which a defect is assumed to grow: its circumferential width B runs
/// over a geometric grid, and its true depth is `depth_m`, so that the depth a ball feels is
/// min(depth_m, d/2 − √((d/2)² − (B/2)²)): shallow for a small spall, capped by the ball for a
/// large one.
struct GrowthPath {
  double min_width_m = 0.05e-3;
  double max_width_m = 6.0e-3;  ///< Widths >= 0.95·ball diameter are skipped.
  int num_sizes = 20;           ///< Grid points besides the healthy one (width 0).
  double depth_m = 1.0e-3;
  void Validate() const;
  /// 0 followed by `num_sizes` geometrically spaced widths.
  std::vector<double> Widths() const;
};

struct TwinMapOptions {
  GrowthPath path;
  /// The twin channel compared with the measured health-indicator channel: the twin's load
  /// line (its radial load acts along y), whichever axis the rig loads.
  std::string twin_channel = "vertical";
  /// Each grid point simulates at least this long, cut into windows of the measured snapshot
  /// length; indicators are averaged over the windows (in log space for RMS, peak, SNR).
  double min_simulated_s = 0.6;
  double settle_s = 0.08;  ///< Simulated, then discarded, before each grid point.
  std::uint64_t seed = 1;
  /// Grid points simulated at once (0: every core); the map is the same for every value.
  int jobs = 0;
  void Validate() const;
};

/// Averaged twin indicators at one defect size.
struct TwinMapPoint {
  double width_m = 0.0;
  double depth_m = 0.0;  ///< Depth felt (after the ball-drop cap).
  double rms_g = 0.0;
  double kurtosis = 0.0;
  double peak_g = 0.0;
  double fault_line_snr = 0.0;  ///< NaN when the window cannot resolve the line.
};

struct TwinMap {
  std::vector<TwinMapPoint> points;  ///< points[0] is healthy.
  twin::TwinParameters base;         ///< Run condition, calibrated noise, no defect.
  std::string twin_channel;
  std::string fault_family;
  double sample_rate_hz = 0;
  long window_samples = 0;
  int windows = 0;
  double healthy_deterministic_rms_g = 0;  ///< Twin without noise, no defect.
  double noise_std_g = 0;                  ///< Calibrated Gaussian noise.
  double growth_depth_m = 0;               ///< GrowthPath::depth_m the map was built with.
  std::vector<std::string> notes;
};

/// The twin parameter set used for a bearing: its own ("6205", "6203", "uer204"), else "6205".
std::string ParameterSetId(const std::string& bearing_id);

/// Twin parameters for a run: the catalog bearing's parameter set (6205, 6203, uer204), or
/// for any other bearing the default structure with the run's geometry (K_b from Harris);
/// speed and load from the run; the failed element's defect location. No noise.
twin::TwinParameters TwinParametersForRun(const RunSource& run, std::vector<std::string>* notes);

/// Where the defect of a fault family sits: bpfi → inner race, bsf_2x → ball, else outer race.
twin::DefectLocation DefectLocationFor(const std::string& fault_family);

/// Felt depth of a spall of width B for the path's true depth.
double FeltDepth(const ingest::BearingGeometry& g, double width_m, double depth_m);

/// Builds the map. `healthy_rms_g` is the measured healthy-stage RMS of the indicator channel;
/// the Gaussian noise is set so that the healthy twin matches it:
/// σ² = rms_h² − rms_twin,noiseless². Throws SolverError if a simulation fails.
TwinMap BuildTwinMap(twin::TwinParameters base, double fs_hz, long window_samples,
                     double healthy_rms_g, const std::string& fault_family,
                     const TwinMapOptions& options, const Progress& progress);

/// Weights of the multi-feature similarity (renormalised over the features available).
struct InversionWeights {
  double rms = 0.4;
  double peak = 0.2;
  double kurtosis = 0.2;
  double fault_line = 0.2;
  void Validate() const;
};

/// Spread of each indicator in the healthy stage (log RMS, log peak, log kurtosis, log SNR),
/// used to scale the distance; floored so that one quiet feature cannot dominate.
struct FeatureScales {
  double log_rms = 0.05, log_peak = 0.1, log_kurtosis = 0.1, log_snr = 0.3;
};
FeatureScales HealthyScales(const std::vector<ChannelFeatures>& healthy);

struct Inversion {
  double width_m = 0.0;
  double depth_m = 0.0;
  double distance = 0.0;   ///< Weighted, scaled distance at the optimum.
  bool saturated = false;  ///< At the largest size of the map: the true size may be larger.
};

/// The defect size whose twin indicators are closest to `measured` (piecewise-linear
/// interpolation between grid points, searched on a fine grid).
Inversion InvertFeatures(const TwinMap& map, const ChannelFeatures& measured,
                         const FeatureScales& scales, const InversionWeights& weights);

}  // namespace bt::calibrate
