// size: a defect width from one measured record, through the structure-identified twin
// (docs/size.md).
//
//   record → structure identification (resonance, damping, noise floor) → twin grid over
//   defect widths at the record's condition → size-sensitive features in the identified band,
//   per segment → PCHIP in log width → width whose twin features are nearest; 95% interval
//   by a bootstrap over the measured segments and the twin's segments.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/progress.h"
#include "common/provenance.h"
#include "identify/identify_structure.h"
#include "ingest/recording.h"
#include "twin/twin_parameters.h"

namespace bt::calibrate {

struct SizeOptions {
  /// line_spacing_hz and min_band_hz left at 0 are set from the fault's fundamental f:
  /// spacing f, band at least (num_harmonics + 1)·f = 4·f wide (the one band rule of signal).
  identify::StructureOptions structure;
  double min_width_m = 0.1e-3;  ///< Width grid (geometric).
  double max_width_m = 2.0e-3;
  int num_widths = 7;
  /// True depth of the growth path; the depth a ball feels is capped by its drop (FeltDepth).
  double depth_m = 1.0e-3;
  double simulated_s = 0.5;  ///< Per replicate and width, after settle_s.
  double settle_s = 0.05;
  int replicates = 2;           ///< Twin runs per width (other seeds: noise and slip).
  double segment_periods = 12;  ///< Segment length in fault periods (>= 4 for the SES line).
  int bootstrap = 200;          ///< Resamples behind the 95% interval.
  std::uint64_t seed = 1;
  /// Twin runs at once (0: every core); the result is the same for every value.
  int jobs = 0;
  void Validate() const;
};

/// Medians over segments of the features the inversion matches.
struct SizeFeatures {
  double band_rms_g = 0.0;  ///< RMS in the identified band.
  double band_kurtosis = 0.0;  ///< kurt2 = ⟨|z|⁴⟩/⟨|z|²⟩² − 2 of the band signal (0 = Gaussian).
  double fault_line_snr = 0.0;  ///< SES line of the fault family (k = 1), bin / median floor.
  double kurtosis = 0.0;        ///< Pearson kurtosis of the whole signal (reported, not matched).
  std::vector<double> band_energy_share;  ///< Power in [0, fs/6), [fs/6, fs/3), [fs/3, fs/2).
};

struct SizeGridPoint {
  double width_m = 0.0;
  double felt_depth_m = 0.0;
  SizeFeatures twin;
};

struct SizeResult {
  std::string fault;         ///< "outer", "inner", "ball".
  std::string fault_family;  ///< "bpfo", "bpfi", "bsf_2x".
  double fault_frequency_hz = 0;
  double defect_width_m = 0;
  double lower95_m = 0, upper95_m = 0;
  bool saturated = false;  ///< At an end of the width grid: the truth may lie beyond.
  identify::IdentifiedStructure structure;
  /// The gain that would make the twin at the estimate match the measured band level (1 =
  /// the twin's level is the measurement's): a check on the twin, not used in the inversion.
  double level_match_gain = 0;
  SizeFeatures measured, twin_at_estimate;
  std::vector<SizeGridPoint> grid;
  int segments = 0;
  twin::TwinParameters twin;  ///< Identified structure and load, defect at the estimate.
  std::vector<std::string> notes;
};

/// Sizes the defect of `fault` (outer, inner race or ball) in the channel x sampled at fs.
/// `base` holds the bearing, speed and load (no defect, no noise). DataError when the record
/// is too short for two segments; SolverError when a simulation fails.
SizeResult EstimateDefectSize(const std::vector<double>& x, double fs_hz, twin::TwinParameters base,
                              ingest::FaultType fault, const SizeOptions& options,
                              const Progress& progress);

struct SizeJob {
  // Either a catalog record...
  std::string dataset, record_id;
  std::optional<std::filesystem::path> data_root;
  // ...or a file.
  std::filesystem::path file;
  std::string format;  ///< cwru | xjtu | femto | ims | paderborn.
  std::string bearing;
  double rpm = 0;                    ///< 0 = the file's own RPM (CWRU); DataError if it has none.
  std::optional<double> load_n;      ///< Absent = the record's, else the parameter set's (noted).
  std::string fault;                 ///< outer | inner | ball; "" = the catalog's.
  std::string channel;               ///< "" = the catalog's (CWRU: DE), else the first.
  std::filesystem::path json_out;    ///< "" = no file.
  std::filesystem::path report_dir;  ///< "" = no report; else report.md, report.html, SVG plots.
  bool quiet = false;
  bool print_summary = true;  ///< The result lines on stdout (off in fleet runs).
  std::string command_line;
  SizeOptions options;
};

/// Resolves and reads the record, sizes it, writes the JSON atomically (if asked) and prints
/// a summary on stdout.
SizeResult RunSizeJob(const SizeJob& job);

/// The size JSON (schema_version "bearingtwin.size/1"; docs/size.md).
nlohmann::json SizeToJson(const SizeResult& r, const Provenance& provenance);

/// report.md, report.html and size_response.svg in `dir` (each file atomically): the estimate,
/// the identified structure, and the twin's size response against the measured features.
void WriteSizeReport(const SizeResult& r, const Provenance& provenance,
                     const std::filesystem::path& dir);

}  // namespace bt::calibrate
