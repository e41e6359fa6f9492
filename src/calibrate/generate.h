// Twin data: full-life runs written snapshot by snapshot in a dataset's own format, either from a
// calibrated curve (`generate`) or from a known law (synthetic runs for demos, tests and
// benchmarks). docs/calibration.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "calibrate/calibrate.h"
#include "common/progress.h"
#include "ingest/read_recording.h"
#include "twin/twin_parameters.h"

namespace bt::calibrate {

/// What to simulate for each snapshot of a run.
struct RunPlan {
  twin::TwinParameters base;       ///< Condition and noise; no defect.
  std::string fault_family;        ///< FaultFamilyFor() name: where the defect sits.
  double growth_depth_m = 1.0e-3;  ///< GrowthPath::depth_m.
  double sample_rate_hz = 25600;
  long snapshot_length = 32768;
  double settle_s = 0.08;
  ingest::Format format = ingest::Format::kXjtu;
  /// The file channel that carries the twin's load-line axis (its "vertical"); the other file
  /// channel carries the twin's other axis. XJTU-SY loads horizontally: "horizontal".
  std::string load_line_channel = "horizontal";
  std::vector<long> indices;     ///< Snapshot numbers (file names).
  std::vector<double> times_s;   ///< Run-relative start times.
  std::vector<double> widths_m;  ///< Defect width per snapshot (0 = healthy).
  void Validate() const;
};

/// The file name of snapshot `index` in `format` ("12.csv", "acc_00012.csv").
std::string SnapshotFileName(ingest::Format format, long index);

/// Simulates and writes every snapshot of `plan` into `out_dir` (atomically, one file each),
/// using up to `threads` worker threads. Snapshot k uses seed `seed` mixed with its index, so
/// the output does not depend on the thread count. `visit` (optional) sees each recording as
/// written, in snapshot order.
void WriteTwinRun(const RunPlan& plan, const std::filesystem::path& out_dir, std::uint64_t seed,
                  int threads, const Progress& progress,
                  const std::function<void(std::size_t k, const ingest::Recording&)>& visit = {});

struct GenerateOptions {
  std::filesystem::path out_dir;
  std::uint64_t seed = 1;
  int threads = 2;
  void Validate() const;
};

struct TrendComparison {
  std::string channel;                ///< The indicator channel.
  double rms_mean_abs_error_pct = 0;  ///< mean |RMS_twin − RMS_meas| / RMS_meas over snapshots.
  double rms_degradation_error_pct = 0;  ///< The same from the FPT on.
  double kurtosis_mean_abs_error = 0;
  double kurtosis_twin_mean = 0, kurtosis_measured_mean = 0;
  std::vector<double> time_s, rms_twin_g, rms_measured_g, kurtosis_twin, kurtosis_measured, width_m;
};

/// Writes the full-life twin run of a calibration (one snapshot per measured time, the source's
/// rate, length and format) and compares its indicator trend with the measured one. Also writes
/// `generate_report.json` and `generate_report.md` into out_dir.
TrendComparison Generate(const Calibration& calibration, const GenerateOptions& options,
                         const Progress& progress, const std::string& command_line = "");

/// A run-to-failure run with a known law, for demos, tests and benchmarks: no defect before
/// `onset_s`, then width w(t) = initial_width_m·exp(rate_per_s·(t − onset_s)).
struct SyntheticRun {
  std::string bearing_id = "uer204";
  double shaft_speed_hz = 37.5;
  double radial_load_n = 11000;
  ingest::FaultType fault = ingest::FaultType::kOuterRace;
  ingest::Format format = ingest::Format::kXjtu;
  double sample_rate_hz = 25600;
  long snapshot_length = 32768;
  long num_snapshots = 339;
  double interval_s = 60;
  double onset_s = 120 * 60;
  double initial_width_m = 0.3e-3;
  double rate_per_s = 2.0e-4;
  double max_width_m = 6.0e-3;  ///< Growth stops here.
  double noise_std_g = 0.5;
  double growth_depth_m = 1.0e-3;
  /// Effects in the generated data that a calibration of it is not told about (tests of
  /// `calibrate --close-loop`); none by default.
  twin::EffectParameters effects;
  std::uint64_t seed = 7;
  void Validate() const;
  double WidthAt(double t_s) const;
};

/// Writes the synthetic run into `out_dir` and returns the RunSource that reads it back.
RunSource WriteSyntheticRun(const SyntheticRun& spec, const std::filesystem::path& out_dir,
                            int threads, const Progress& progress);

}  // namespace bt::calibrate
