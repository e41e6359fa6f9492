#include "signal/features_job.h"

#include <nlohmann/json.hpp>

#include "common/data_root.h"
#include "common/error.h"
#include "ingest/catalog.h"
#include "ingest/read_recording.h"
#include "signal/feature_json.h"

namespace bt::signal {
namespace {

namespace fs = std::filesystem;

bool IsRunDataset(const std::string& d) { return d == "xjtu" || d == "femto" || d == "ims"; }

}  // namespace

void RunFeaturesJob(const FeaturesJob& job, std::ostream& out) {
  job.options.Validate();
  std::vector<FeatureRow> rows;
  auto add = [&](ingest::Recording& rec, const ingest::BearingGeometry& bearing, double speed_hz) {
    if (rec.bearing.num_balls == 0) rec.bearing = bearing;
    if (rec.condition.shaft_speed_hz <= 0) rec.condition.shaft_speed_hz = speed_hz;
    for (auto& r : ExtractFeatures(rec, job.options)) rows.push_back(std::move(r));
  };
  if (!job.dataset.empty()) {
    const auto root = ResolveDataRoot(job.data_root);
    if (!root)
      throw DataError("no data root: " + DataRootHelp() + "\n" +
                      ingest::MissingDataHelp(job.dataset));
    if (IsRunDataset(job.dataset)) {
      const ingest::RunSpec run = ingest::ResolveRun(job.dataset, job.record_id, *root);
      ingest::RequireRunData(run);
      ingest::ReadOptions ro;
      ro.sample_rate_hz = run.sample_rate_hz;
      ro.max_rows = job.max_rows;
      ro.max_snapshots = job.max_snapshots;
      ingest::ForEachSnapshot(run.folder, run.format, ro,
                              [&](const ingest::SnapshotRef&, ingest::Recording&& rec) {
                                add(rec, run.bearing, run.condition.shaft_speed_hz);
                              });
    } else {
      const ingest::RecordSpec spec = ingest::ResolveRecord(job.dataset, job.record_id, *root);
      ingest::RequireRecordData(spec);
      ingest::ReadOptions ro;
      ro.sample_rate_hz = spec.sample_rate_hz;
      ro.max_rows = job.max_rows;
      ingest::Recording rec = ingest::ReadRecording(spec.file, spec.format, ro);
      add(rec, spec.bearing, spec.condition.shaft_speed_hz);
    }
  } else {
    if (job.file.empty()) throw ConfigError("give --dataset NAME ID or --file PATH");
    const ingest::Format format =
        job.format.empty() ? ingest::GuessFormat(job.file) : ingest::ParseFormat(job.format);
    ingest::ReadOptions ro;
    ro.max_rows = job.max_rows;
    ingest::Recording rec = ingest::ReadRecording(job.file, format, ro);
    const ingest::BearingGeometry bearing =
        job.bearing.empty() ? ingest::BearingGeometry{} : ingest::CatalogBearing(job.bearing);
    add(rec, bearing, job.rpm / 60.0);
  }
  if (job.json) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& r : rows) a.push_back(ToJson(r));
    out << a.dump(2) << "\n";
    return;
  }
  const auto& cols = FeatureColumns();
  for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "\t" : "") << cols[i];
  out << "\n";
  for (const auto& r : rows) {
    const auto v = FeatureValues(r);
    for (std::size_t i = 0; i < v.size(); ++i) out << (i ? "\t" : "") << v[i];
    out << "\n";
  }
}

}  // namespace bt::signal
