#include "ingest/catalog.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/data_root.h"
#include "common/error.h"
#include "ingest/internal/catalog_data.h"

namespace bt::ingest {
#ifdef BT_CATALOG_EMBEDDED
namespace internal {
extern const char kEmbeddedCatalog[];
}
#endif

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kMm = 1e-3;
constexpr double kInch = 0.0254;

#ifndef BT_CATALOG_EMBEDDED
// The catalog that catalog.cc was compiled beside: <checkout>/src/ingest/catalog.cc.
fs::path SourceCatalogPath() {
  return fs::path(__FILE__).parent_path().parent_path().parent_path() / "datasets" / "catalog.json";
}
#endif

std::string ReadCatalogFile(const fs::path& path, const std::string& how) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ConfigError("cannot read the dataset catalog '" + path.string() + "' (" + how + ")");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

json LoadCatalog() {
  std::string text, origin;
  if (const char* env = std::getenv("BEARINGTWIN_CATALOG"); env && *env) {
    origin = std::string("$BEARINGTWIN_CATALOG = ") + env;
    text = ReadCatalogFile(env, "named by $BEARINGTWIN_CATALOG");
  } else {
#ifdef BT_CATALOG_EMBEDDED
    origin = "embedded copy of datasets/catalog.json";
    text = internal::kEmbeddedCatalog;
#else
    origin = SourceCatalogPath().string();
    text = ReadCatalogFile(SourceCatalogPath(),
                           "the source checkout's copy; set $BEARINGTWIN_CATALOG "
                           "or build with src/ingest/catalog.cmake");
#endif
  }
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw ConfigError("dataset catalog (" + origin + ") is not valid JSON: " + e.what());
  }
}

std::string JoinKeys(const json& object) {
  std::string s;
  for (auto it = object.begin(); it != object.end(); ++it) s += (s.empty() ? "" : ", ") + it.key();
  return s;
}

std::string JoinPaths(const std::vector<fs::path>& paths) {
  std::string s;
  for (const auto& p : paths) s += "\n  " + p.string();
  return s;
}

const json& Dataset(const std::string& dataset) {
  const json& all = internal::CatalogJson().at("datasets");
  if (!all.contains(dataset))
    throw ConfigError("unknown dataset '" + dataset + "'; the catalog has " + JoinKeys(all));
  return all.at(dataset);
}

// Strips a "Bearing" prefix (any case): "Bearing2_5" -> "2_5".
std::string NormaliseBearingRunId(std::string id) {
  static const std::string kPrefix = "bearing";
  if (id.size() > kPrefix.size()) {
    std::string head = id.substr(0, kPrefix.size());
    for (auto& c : head) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (head == kPrefix) id = id.substr(kPrefix.size());
  }
  return id;
}

fs::path FirstExisting(const std::vector<fs::path>& candidates, bool want_dir) {
  std::error_code ec;
  for (const auto& c : candidates)
    if (want_dir ? fs::is_directory(c, ec) : fs::is_regular_file(c, ec)) return c;
  return candidates.empty() ? fs::path() : candidates.front();
}

std::vector<std::string> Strings(const json& array) {
  std::vector<std::string> out;
  for (const auto& v : array) out.push_back(v.get<std::string>());
  return out;
}

}  // namespace

namespace internal {
const json& CatalogJson() {
  static const json catalog = LoadCatalog();
  return catalog;
}
}  // namespace internal

namespace {
const std::map<std::string, BearingGeometry>& Bearings() {
  static const std::map<std::string, BearingGeometry> bearings = [] {
    std::map<std::string, BearingGeometry> m;
    const json& all = internal::CatalogJson().at("bearings");
    for (auto it = all.begin(); it != all.end(); ++it) {
      BearingGeometry g;
      g.id = it.key();
      g.ball_diameter_m = it->at("ball_diameter_mm").get<double>() * kMm;
      g.pitch_diameter_m = it->at("pitch_diameter_mm").get<double>() * kMm;
      g.num_balls = it->at("num_balls").get<int>();
      g.contact_angle_rad = it->at("contact_angle_deg").get<double>() * M_PI / 180.0;
      g.Validate();
      m.emplace(g.id, g);
    }
    return m;
  }();
  return bearings;
}
}  // namespace

const BearingGeometry& CatalogBearing(const std::string& id) {
  const auto& m = Bearings();
  auto it = m.find(id);
  if (it == m.end()) {
    std::string ids;
    for (const auto& [k, v] : m) ids += (ids.empty() ? "" : ", ") + k;
    throw ConfigError("unknown bearing '" + id + "'; the catalog has " + ids);
  }
  return it->second;
}

std::vector<std::string> CatalogBearingIds() {
  std::vector<std::string> ids;
  for (const auto& [k, v] : Bearings()) ids.push_back(k);
  return ids;
}

std::vector<std::string> CatalogDatasets() {
  std::vector<std::string> out;
  const json& all = internal::CatalogJson().at("datasets");
  for (auto it = all.begin(); it != all.end(); ++it) out.push_back(it.key());
  return out;
}

std::vector<std::string> CatalogRunIds(const std::string& dataset) {
  const json& d = Dataset(dataset);
  std::vector<std::string> out;
  if (!d.contains("runs")) return out;
  for (auto it = d.at("runs").begin(); it != d.at("runs").end(); ++it) out.push_back(it.key());
  return out;
}

std::vector<std::string> CatalogRecordIds(const std::string& dataset) {
  const json& d = Dataset(dataset);
  std::vector<std::string> out;
  if (d.contains("records"))
    for (auto it = d.at("records").begin(); it != d.at("records").end(); ++it)
      out.push_back(it.key());
  return out;
}

RunSpec ResolveRun(const std::string& dataset, const std::string& run_id,
                   const fs::path& data_root) {
  const json& d = Dataset(dataset);
  if (!d.contains("runs"))
    throw ConfigError("dataset '" + dataset +
                      "' has no run-to-failure runs (use ResolveRecord); "
                      "datasets with runs: xjtu, femto, ims");
  const json& runs = d.at("runs");
  std::string id = run_id;
  if (!runs.contains(id)) id = NormaliseBearingRunId(run_id);
  if (!runs.contains(id) && dataset == "ims") {
    for (auto it = runs.begin(); it != runs.end(); ++it)
      if (it->at("folder").get<std::string>() == run_id) id = it.key();
  }
  if (!runs.contains(id))
    throw ConfigError("unknown " + dataset + " run '" + run_id + "'; the catalog has " +
                      JoinKeys(runs));
  const json& run = runs.at(id);

  RunSpec spec;
  spec.dataset = dataset;
  spec.run_id = id;
  spec.format = ParseFormat(d.at("format").get<std::string>());
  spec.bearing = CatalogBearing(d.at("bearing").get<std::string>());
  spec.sample_rate_hz = d.at("sample_rate_hz").get<double>();
  spec.snapshot_interval_s = d.at("snapshot_interval_s").get<double>();
  spec.snapshot_length = d.at("snapshot_length").get<long>();
  spec.expected_snapshots = run.value("files", 0L);
  spec.failure_threshold_g = d.value("failure_threshold_g", 0.0);
  if (run.contains("failed_element"))
    spec.failed_element = ParseFaultType(run.at("failed_element").get<std::string>());
  const json& cond = run.contains("condition")
                         ? d.at("conditions").at(run.at("condition").get<std::string>())
                         : d.at("condition");
  spec.condition.shaft_speed_hz = cond.at("shaft_speed_hz").get<double>();
  spec.condition.radial_load_n = cond.at("radial_load_n").get<double>();

  for (const auto& top : Strings(d.at("folders"))) {
    const fs::path base = data_root / top;
    if (dataset == "xjtu") {
      spec.searched.push_back(base / run.at("condition").get<std::string>() /
                              run.at("folder").get<std::string>());
    } else if (dataset == "femto") {
      for (const auto& set : Strings(run.at("sets")))
        spec.searched.push_back(base / set / run.at("folder").get<std::string>());
    } else {
      spec.searched.push_back(base / run.at("folder").get<std::string>());
      if (run.contains("alt_folders"))
        for (const auto& alt : Strings(run.at("alt_folders"))) spec.searched.push_back(base / alt);
    }
  }
  spec.folder = FirstExisting(spec.searched, /*want_dir=*/true);
  return spec;
}

RecordSpec ResolveRecord(const std::string& dataset, const std::string& record_id,
                         const fs::path& data_root) {
  const json& d = Dataset(dataset);
  RecordSpec spec;
  spec.dataset = dataset;
  spec.format = ParseFormat(d.at("format").get<std::string>());
  std::string id = record_id;
  if (fs::path(id).extension() == ".mat") id = fs::path(id).stem().string();
  spec.record_id = id;
  const auto folders = Strings(d.at("folders"));
  if (dataset == "cwru") {
    const json& records = d.at("records");
    if (!records.contains(id))
      throw ConfigError("unknown cwru record '" + record_id + "'; the catalog has " +
                        JoinKeys(records));
    const json& r = records.at(id);
    spec.bearing = CatalogBearing(r.at("bearing").get<std::string>());
    spec.condition.shaft_speed_hz = r.at("nominal_rpm").get<double>() / 60.0;
    spec.fault = ParseFaultType(r.at("fault").get<std::string>());
    spec.fault_size_m = r.at("fault_size_in").get<double>() * kInch;
    spec.sample_rate_hz = r.at("sample_rate_hz").get<double>();
    spec.channel = r.at("channel").get<std::string>();
    for (const auto& top : folders) spec.searched.push_back(data_root / top / (id + ".mat"));
  } else if (dataset == "paderborn") {
    // N15_M07_F10_KA01_1: setting (11 characters), bearing code, repetition.
    const json& settings = d.at("settings");
    const json& codes = d.at("bearings");
    const auto last = id.rfind('_');
    const std::string setting = id.substr(0, std::min<std::size_t>(11, id.size()));
    const std::string code =
        (id.size() > 12 && last != std::string::npos && last > 12) ? id.substr(12, last - 12) : "";
    int rep = 0;
    if (last != std::string::npos && last + 1 < id.size()) rep = std::atoi(id.c_str() + last + 1);
    if (id.size() < 14 || id[11] != '_' || !settings.contains(setting) || !codes.contains(code) ||
        rep < 1 || rep > d.at("repetitions").get<int>())
      throw ConfigError("paderborn record '" + record_id +
                        "' is not <setting>_<code>_<1..20>; settings: " + JoinKeys(settings) +
                        "; codes: " + JoinKeys(codes));
    const json& s = settings.at(setting);
    const json& b = codes.at(code);
    spec.bearing = CatalogBearing(b.at("bearing").get<std::string>());
    spec.condition.shaft_speed_hz = s.at("rpm").get<double>() / 60.0;
    spec.condition.radial_load_n = s.at("radial_load_n").get<double>();
    spec.fault = ParseFaultType(b.at("fault").get<std::string>());
    spec.sample_rate_hz = d.at("sample_rate_hz").get<double>();
    spec.channel = d.at("channel").get<std::string>();
    for (const auto& top : folders) {
      spec.searched.push_back(data_root / top / code / (id + ".mat"));
      spec.searched.push_back(data_root / top / (id + ".mat"));
    }
  } else {
    throw ConfigError("dataset '" + dataset +
                      "' has no one-off records (use ResolveRun); "
                      "datasets with records: cwru, paderborn");
  }
  spec.file = FirstExisting(spec.searched, /*want_dir=*/false);
  return spec;
}

std::string MissingDataHelp(const std::string& dataset) {
  const json& d = Dataset(dataset);
  std::string folders;
  for (const auto& f : Strings(d.at("folders"))) folders += (folders.empty() ? "" : ", ") + f;
  const auto root = ResolveDataRoot();
  return d.at("name").get<std::string>() + " (" + dataset + ") is expected under the data root " +
         (root ? "'" + root->string() + "'" : std::string("(none found)")) +
         " in one of the folders " + folders + ", laid out as " +
         d.at("layout").get<std::string>() + ". " + DataRootHelp() +
         " Get the data from: " + d.at("publisher").get<std::string>() + "; " +
         d.at("download").get<std::string>() + ".";
}

void RequireRunData(const RunSpec& run) {
  std::error_code ec;
  if (fs::is_directory(run.folder, ec)) return;
  throw DataError("missing run folder for " + run.dataset + " run " + run.run_id +
                  "; looked at:" + JoinPaths(run.searched) + "\n" + MissingDataHelp(run.dataset));
}

void RequireRecordData(const RecordSpec& record) {
  std::error_code ec;
  if (fs::is_regular_file(record.file, ec)) return;
  throw DataError("missing file for " + record.dataset + " record " + record.record_id +
                  "; looked at:" + JoinPaths(record.searched) + "\n" +
                  MissingDataHelp(record.dataset));
}

}  // namespace bt::ingest
