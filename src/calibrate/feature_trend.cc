#include "calibrate/feature_trend.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "common/error.h"
#include "common/provenance.h"
#include "signal/fault_bands.h"
#include "signal/fault_frequencies.h"
#include "signal/features.h"

namespace bt::calibrate {
namespace {

signal::FaultFamily FamilyByName(const std::string& name) {
  if (name == "bpfo") return signal::FaultFamily::kBpfo;
  if (name == "bpfi") return signal::FaultFamily::kBpfi;
  if (name == "bsf_2x") return signal::FaultFamily::kBsf2x;
  return signal::FaultFamily::kFtf;
}

}  // namespace

void RunSource::Validate() const {
  if (folder.empty()) throw ConfigError("RunSource::folder is empty; must name the run folder");
  bearing.Validate();
  if (!(condition.shaft_speed_hz > 0))
    throw ConfigError("RunSource::condition.shaft_speed_hz = " +
                      std::to_string(condition.shaft_speed_hz) + "; must be > 0 (give --rpm)");
  if (!(condition.radial_load_n >= 0))
    throw ConfigError("RunSource::condition.radial_load_n = " +
                      std::to_string(condition.radial_load_n) + "; must be >= 0");
}

void TrendOptions::Validate() const {
  if (!(band_low_fraction > 0 && band_low_fraction < band_high_fraction &&
        band_high_fraction < 0.5))
    throw ConfigError("TrendOptions: need 0 < band_low_fraction < band_high_fraction < 0.5");
  if (!(min_fault_periods > 0))
    throw ConfigError("TrendOptions::min_fault_periods = " + std::to_string(min_fault_periods) +
                      "; must be > 0");
}

const ChannelFeatures& SnapshotFeatures::Channel(const std::string& name) const {
  for (const auto& c : channels)
    if (c.channel == name) return c;
  throw DataError("snapshot '" + file + "' has no channel '" + name + "'");
}

std::string FaultFamilyFor(ingest::FaultType fault, std::string* note) {
  switch (fault) {
    case ingest::FaultType::kOuterRace:
      return "bpfo";
    case ingest::FaultType::kInnerRace:
      return "bpfi";
    case ingest::FaultType::kBall:
      return "bsf_2x";
    case ingest::FaultType::kCage:
      return "ftf";
    default:
      if (note)
        *note = std::string("failed element '") + ingest::FaultTypeName(fault) +
                "' has no single fault family; the BPFO (outer-race) line is tracked";
      return "bpfo";
  }
}

std::vector<ChannelFeatures> ComputeChannelFeatures(const ingest::Recording& rec,
                                                    const std::string& fault_family,
                                                    const TrendOptions& options) {
  signal::FeatureOptions fo;
  fo.min_fault_periods = options.min_fault_periods;
  // A fixed wide band instead of the kurtogram: one band for every snapshot of the run and for
  // the twin alike keeps the line amplitudes comparable, and costs 0.3 ms instead of ~30 ms a
  // snapshot (docs/calibration.md).
  fo.envelope.band_low_hz = options.band_low_fraction * rec.sample_rate_hz;
  fo.envelope.band_high_hz = options.band_high_fraction * rec.sample_rate_hz;
  // The lines come from the family rows of ExtractFeatures, so one code path serves the
  // `features` CLI, calibration and the twin map.
  const std::vector<signal::FeatureRow> rows = signal::ExtractFeatures(rec, fo);
  std::vector<ChannelFeatures> out;
  out.reserve(rows.size());
  for (const auto& r : rows) {
    const signal::FamilyLine& line = fault_family == "bpfi"     ? r.bpfi
                                     : fault_family == "bsf_2x" ? r.bsf
                                     : fault_family == "ftf"    ? r.ftf
                                                                : r.bpfo;
    ChannelFeatures c;
    c.channel = r.channel;
    c.rms_g = r.stats.rms;
    c.kurtosis = r.stats.kurtosis;
    c.peak_g = r.stats.peak;
    c.crest_factor = r.stats.crest_factor;
    c.fault_line_amp_g2 = line.peak_amp;
    c.fault_line_snr = line.snr;
    c.fault_line_hz = line.peak_hz;
    out.push_back(c);
  }
  return out;
}

FeatureTrend ExtractFeatureTrend(const RunSource& run, const TrendOptions& options,
                                 const Progress& progress) {
  run.Validate();
  options.Validate();
  FeatureTrend trend;
  trend.fault_family = FaultFamilyFor(run.fault);
  const signal::FaultFrequencies lines =
      signal::ComputeFaultFrequencies(run.bearing, run.condition.shaft_speed_hz);
  trend.fault_frequency_hz = signal::FamilyFundamentalHz(lines, FamilyByName(trend.fault_family));

  ingest::ReadOptions ro;
  ro.sample_rate_hz = run.sample_rate_hz;
  ro.max_rows = options.max_rows;
  ro.max_snapshots = options.max_snapshots;
  const std::vector<ingest::SnapshotRef> refs = ingest::MakeReader(run.format)->ListRun(run.folder);
  const long total = static_cast<long>(refs.size());
  std::set<std::string> warnings;
  std::vector<long> lengths;
  long done = 0;
  ingest::ForEachSnapshot(run.folder, run.format, ro,
                          [&](const ingest::SnapshotRef& ref, ingest::Recording&& rec) {
                            rec.bearing = run.bearing;
                            rec.condition = run.condition;
                            for (const auto& w : rec.warnings) warnings.insert(w);
                            SnapshotFeatures s;
                            s.index = ref.index;
                            s.time_s = ref.time_s;
                            s.file = ref.path.filename().string();
                            if (options.checksum_inputs) s.sha256 = Sha256File(ref.path);
                            s.num_samples = static_cast<long>(rec.num_samples());
                            if (trend.sample_rate_hz == 0)
                              trend.sample_rate_hz = rec.sample_rate_hz;
                            s.channels = ComputeChannelFeatures(rec, trend.fault_family, options);
                            lengths.push_back(s.num_samples);
                            trend.snapshots.push_back(std::move(s));
                            progress.Step("calibrate: snapshots read", ++done, total);
                          });
  if (trend.snapshots.empty()) throw DataError("'" + run.folder.string() + "': no snapshots found");
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  trend.snapshot_length = lengths[lengths.size() / 2];
  // Short-snapshot warnings repeat for every file; keep the first few and a count.
  int kept = 0;
  for (const auto& w : warnings) {
    if (kept++ < 3) trend.warnings.push_back(w);
  }
  if (warnings.size() > 3)
    trend.warnings.push_back("... and " + std::to_string(warnings.size() - 3) +
                             " more reader warnings");
  return trend;
}

}  // namespace bt::calibrate
