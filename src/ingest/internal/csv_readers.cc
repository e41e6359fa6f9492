// The text-format readers (XJTU-SY, FEMTO, IMS) on top of the one CSV adapter.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>

#include "common/error.h"
#include "ingest/catalog.h"
#include "ingest/internal/catalog_data.h"
#include "ingest/internal/csv_table.h"
#include "ingest/internal/readers.h"
#include "ingest/internal/text_file.h"

namespace bt::ingest::internal {

namespace fs = std::filesystem;

std::optional<long> WholeNumber(const std::string& stem) {
  if (stem.empty() || stem.size() > 12) return std::nullopt;
  long v = 0;
  const auto [p, ec] = std::from_chars(stem.data(), stem.data() + stem.size(), v);
  if (ec != std::errc() || p != stem.data() + stem.size() || stem[0] == '-') return std::nullopt;
  return v;
}

std::optional<long> TrailingNumber(const std::string& stem) {
  std::size_t i = stem.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(stem[i - 1]))) --i;
  if (i == stem.size()) return std::nullopt;
  return WholeNumber(stem.substr(i));
}

void SelectChannel(Recording* recording, const std::string& name) {
  if (name.empty()) return;
  const std::size_t k = recording->ChannelIndex(name);  // DataError naming the file if absent.
  Channel keep = std::move(recording->channels[k]);
  recording->channels.clear();
  recording->channels.push_back(std::move(keep));
}

std::size_t MaxTextBytes(std::size_t max_rows) {
  // 256 bytes per row is far above any real row (XJTU ~40, IMS ~70 bytes).
  constexpr std::size_t kBytesPerRow = 256;
  if (max_rows > (std::numeric_limits<std::size_t>::max() - (1u << 20)) / kBytesPerRow)
    return std::numeric_limits<std::size_t>::max();
  return max_rows * kBytesPerRow + (1u << 20);
}

std::vector<SnapshotRef> ListNumberedSnapshots(
    const fs::path& dir, const std::string& pattern_text,
    const std::function<std::optional<long>(const fs::path&)>& number_of) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw DataError("run folder '" + dir.string() + "' does not exist or is not a folder");
  std::vector<SnapshotRef> refs;
  std::map<long, fs::path> seen;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    const auto n = number_of(entry.path());
    if (!n) continue;
    if (*n >= 0) {
      auto [it, fresh] = seen.emplace(*n, entry.path());
      if (!fresh) {
        const auto a = std::min(it->second.filename(), entry.path().filename());
        const auto b = std::max(it->second.filename(), entry.path().filename());
        throw DataError("run folder '" + dir.string() + "': '" + a.string() + "' and '" +
                        b.string() + "' both give snapshot number " + std::to_string(*n));
      }
    }
    refs.push_back({entry.path(), *n, 0.0});
  }
  if (ec) throw DataError("cannot list run folder '" + dir.string() + "': " + ec.message());
  if (refs.empty())
    throw DataError("run folder '" + dir.string() + "' holds no snapshot files (" + pattern_text +
                    ")");
  std::sort(refs.begin(), refs.end(),
            [](const SnapshotRef& a, const SnapshotRef& b) { return a.index < b.index; });
  return refs;
}

namespace {

std::string Lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Quote(const fs::path& p) { return "'" + p.string() + "'"; }

CsvTable ReadTable(const fs::path& file, const ReadOptions& options, CsvSpec spec) {
  options.Validate();
  spec.max_rows = options.max_rows;
  const std::string text = ReadTextFile(file, MaxTextBytes(options.max_rows));
  return ParseCsv(text, file, spec);
}

Channel MakeChannel(const std::string& name, std::vector<double>&& samples) {
  Channel c;
  c.name = name;
  c.unit = "g";
  c.samples = std::move(samples);
  return c;
}

void WarnIfShort(Recording* r, const fs::path& file, std::size_t expected) {
  if (r->num_samples() != expected)
    r->warnings.push_back(Quote(file) + ": " + std::to_string(r->num_samples()) +
                          " rows, not the usual " + std::to_string(expected));
}

// ---------------------------------------------------------------------------------------------
// XJTU-SY: <condition>/<BearingX_Y>/<n>.csv with a header; snapshot n starts at 60·(n−1) s.

constexpr double kXjtuRateHz = 25600;
constexpr std::size_t kXjtuRows = 32768;
constexpr double kXjtuIntervalS = 60;

// "37.5Hz11kN" -> 37.5 Hz, 11000 N.
bool ParseXjtuCondition(const std::string& folder, OperatingCondition* out) {
  const auto hz = folder.find("Hz");
  const auto kn = folder.find("kN");
  if (hz == std::string::npos || kn == std::string::npos || kn < hz + 2) return false;
  double speed = 0, load = 0;
  const char* b = folder.data();
  if (std::from_chars(b, b + hz, speed).ptr != b + hz) return false;
  if (std::from_chars(b + hz + 2, b + kn, load).ptr != b + kn) return false;
  out->shaft_speed_hz = speed;
  out->radial_load_n = load * 1000.0;
  return true;
}

class XjtuReader final : public Reader {
 public:
  Format format() const override { return Format::kXjtu; }

  std::vector<SnapshotRef> ListRun(const fs::path& dir) const override {
    auto refs = ListNumberedSnapshots(dir, "<n>.csv", [](const fs::path& p) -> std::optional<long> {
      if (p.extension() != ".csv") return std::nullopt;
      return WholeNumber(p.stem().string());
    });
    for (auto& r : refs) r.time_s = kXjtuIntervalS * static_cast<double>(r.index - 1);
    return refs;
  }

  Recording Read(const fs::path& file, const ReadOptions& options) const override {
    CsvSpec spec;
    spec.separators = ",";
    spec.header = true;
    spec.allowed_columns = {2};
    CsvTable t = ReadTable(file, options, spec);
    static const char* kNames[] = {"horizontal_vibration_signals", "vertical_vibration_signals"};
    for (std::size_t c = 0; c < 2; ++c) {
      const std::string got = c < t.header.size() ? Lower(std::string(t.header[c])) : "";
      std::string trimmed = got;
      trimmed.erase(std::remove_if(trimmed.begin(), trimmed.end(),
                                   [](char ch) { return ch == ' ' || ch == '"'; }),
                    trimmed.end());
      if (trimmed != kNames[c])
        throw DataError(Quote(file) + " line 1, column " + std::to_string(c + 1) + ": header \"" +
                        (c < t.header.size() ? t.header[c] : std::string()) +
                        "\"; expected Horizontal_vibration_signals,Vertical_vibration_signals");
    }
    Recording r;
    r.source_file = file.string();
    r.sample_rate_hz = options.sample_rate_hz > 0 ? options.sample_rate_hz : kXjtuRateHz;
    r.channels.push_back(MakeChannel("horizontal", std::move(t.columns[0])));
    r.channels.push_back(MakeChannel("vertical", std::move(t.columns[1])));
    if (r.num_samples() < kXjtuRows)
      r.warnings.push_back(Quote(file) + ": short snapshot, " + std::to_string(r.num_samples()) +
                           " rows instead of " + std::to_string(kXjtuRows));
    else if (r.num_samples() > kXjtuRows)
      WarnIfShort(&r, file, kXjtuRows);
    if (auto n = WholeNumber(file.stem().string()); n && *n >= 1)
      r.time_s = kXjtuIntervalS * static_cast<double>(*n - 1);
    const fs::path abs = file.parent_path();
    if (ParseXjtuCondition(abs.parent_path().filename().string(), &r.condition))
      r.bearing = CatalogBearing("uer204");
    SelectChannel(&r, options.channel);
    return r;
  }
};

// ---------------------------------------------------------------------------------------------
// FEMTO: acc_%05d.csv, no header, hour,minute,second,µs,horizontal,vertical; ',' or ';'.

constexpr double kFemtoRateHz = 25600;
constexpr std::size_t kFemtoRows = 2560;
constexpr double kSecondsPerDay = 86400;

std::optional<long> FemtoNumber(const fs::path& p) {
  const std::string stem = p.stem().string();
  if (p.extension() != ".csv" || stem.rfind("acc_", 0) != 0) return std::nullopt;
  return WholeNumber(stem.substr(4));
}

// Seconds since midnight from the clock columns; DataError naming the line if out of range.
double FemtoClock(double h, double m, double s, double us, const fs::path& file, std::size_t line) {
  if (!(h >= 0 && h < 24 && m >= 0 && m < 60 && s >= 0 && s < 61 && us >= 0 && us < 1e6))
    throw DataError(Quote(file) + " line " + std::to_string(line) +
                    ": clock columns (hour, minute, second, microsecond) out of range");
  return h * 3600 + m * 60 + s + us * 1e-6;
}

void ApplyFemtoCatalog(const fs::path& file, Recording* r) {
  // Bearing<c>_<k> -> condition c of the catalog.
  const std::string folder = file.parent_path().filename().string();
  if (folder.rfind("Bearing", 0) != 0 || folder.size() < 8) return;
  const std::string condition(1, folder[7]);
  const auto& conditions = CatalogJson().at("datasets").at("femto").at("conditions");
  if (!conditions.contains(condition)) return;
  r->condition.shaft_speed_hz = conditions.at(condition).at("shaft_speed_hz").get<double>();
  r->condition.radial_load_n = conditions.at(condition).at("radial_load_n").get<double>();
  r->bearing = CatalogBearing("femto");
}

class FemtoReader final : public Reader {
 public:
  Format format() const override { return Format::kFemto; }

  std::vector<SnapshotRef> ListRun(const fs::path& dir) const override {
    auto refs = ListNumberedSnapshots(dir, "acc_%05d.csv", FemtoNumber);
    // Time from the first row of each file; the clock wraps at midnight in long runs.
    double previous = 0, day_offset = 0, first = 0;
    for (std::size_t i = 0; i < refs.size(); ++i) {
      const std::string line = ReadFirstLine(refs[i].path);
      const char sep =
          line.find(';') != std::string::npos && line.find(',') == std::string::npos ? ';' : ',';
      const auto fields = SplitFields(line, sep);
      double v[4];
      if (fields.size() != 6)
        throw DataError(Quote(refs[i].path) + " line 1: found " + std::to_string(fields.size()) +
                        " columns, expected 6");
      for (int k = 0; k < 4; ++k) {
        const auto f = fields[k];
        const auto res = std::from_chars(f.data(), f.data() + f.size(), v[k]);
        if (res.ec != std::errc() || res.ptr != f.data() + f.size())
          throw DataError(Quote(refs[i].path) + " line 1, column " + std::to_string(k + 1) +
                          ": non-numeric value \"" + std::string(f) + "\"");
      }
      const double clock = FemtoClock(v[0], v[1], v[2], v[3], refs[i].path, 1);
      if (i > 0 && clock + day_offset < previous) {
        // Midnight wrap-around moves the clock back by most of a day; a smaller step back means
        // the files are out of time order, which no ordering by file number can fix.
        const double back = previous - (clock + day_offset);
        if (back < 0.5 * kSecondsPerDay)
          throw DataError(Quote(refs[i].path) + " line 1: time goes backwards by " +
                          std::to_string(back) + " s from " + Quote(refs[i - 1].path) +
                          "; snapshot times must increase with the file number");
        day_offset += kSecondsPerDay;
      }
      previous = clock + day_offset;
      if (i == 0) first = previous;
      refs[i].time_s = previous - first;
    }
    return refs;
  }

  Recording Read(const fs::path& file, const ReadOptions& options) const override {
    CsvSpec spec;
    spec.separators = ",;";
    spec.allowed_columns = {6};
    CsvTable t = ReadTable(file, options, spec);
    Recording r;
    r.source_file = file.string();
    r.sample_rate_hz = options.sample_rate_hz > 0 ? options.sample_rate_hz : kFemtoRateHz;
    r.time_s =
        FemtoClock(t.columns[0][0], t.columns[1][0], t.columns[2][0], t.columns[3][0], file, 1);
    r.channels.push_back(MakeChannel("horizontal", std::move(t.columns[4])));
    r.channels.push_back(MakeChannel("vertical", std::move(t.columns[5])));
    WarnIfShort(&r, file, kFemtoRows);
    ApplyFemtoCatalog(file, &r);
    SelectChannel(&r, options.channel);
    return r;
  }
};

// ---------------------------------------------------------------------------------------------
// IMS: tab-separated, 4 or 8 columns, file named YYYY.MM.DD.HH.MM.SS.

constexpr double kImsRateHz = 20000;
constexpr std::size_t kImsRows = 20480;

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
long DaysFromCivil(long y, long m, long d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

// Seconds since 1970 from "YYYY.MM.DD.HH.MM.SS"; nullopt if the name is not one.
std::optional<double> ImsTimestamp(const std::string& name) {
  if (name.size() != 19) return std::nullopt;
  long part[6];
  const int start[6] = {0, 5, 8, 11, 14, 17};
  const int len[6] = {4, 2, 2, 2, 2, 2};
  for (int k = 0; k < 6; ++k) {
    if (k > 0 && name[start[k] - 1] != '.') return std::nullopt;
    const char* b = name.data() + start[k];
    const auto [p, ec] = std::from_chars(b, b + len[k], part[k]);
    if (ec != std::errc() || p != b + len[k]) return std::nullopt;
  }
  if (part[1] < 1 || part[1] > 12 || part[2] < 1 || part[2] > 31 || part[3] > 23 || part[4] > 59 ||
      part[5] > 60)
    return std::nullopt;
  return static_cast<double>(DaysFromCivil(part[0], part[1], part[2])) * kSecondsPerDay +
         part[3] * 3600.0 + part[4] * 60.0 + part[5];
}

class ImsReader final : public Reader {
 public:
  Format format() const override { return Format::kIms; }

  std::vector<SnapshotRef> ListRun(const fs::path& dir) const override {
    std::map<double, fs::path> by_time;
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      throw DataError("run folder '" + dir.string() + "' does not exist or is not a folder");
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (!entry.is_regular_file(ec)) continue;
      if (auto t = ImsTimestamp(entry.path().filename().string()))
        by_time.emplace(*t, entry.path());
    }
    if (by_time.empty())
      throw DataError("run folder '" + dir.string() +
                      "' holds no snapshot files (YYYY.MM.DD.HH.MM.SS)");
    std::vector<SnapshotRef> refs;
    const double first = by_time.begin()->first;
    long index = 0;
    for (const auto& [t, path] : by_time) refs.push_back({path, ++index, t - first});
    return refs;
  }

  Recording Read(const fs::path& file, const ReadOptions& options) const override {
    CsvSpec spec;
    spec.whitespace = true;
    spec.allowed_columns = {4, 8};
    CsvTable t = ReadTable(file, options, spec);
    Recording r;
    r.source_file = file.string();
    r.sample_rate_hz = options.sample_rate_hz > 0 ? options.sample_rate_hz : kImsRateHz;
    for (std::size_t c = 0; c < t.columns.size(); ++c)
      r.channels.push_back(MakeChannel("ch" + std::to_string(c + 1), std::move(t.columns[c])));
    // The readme states no unit; "g" is the convention of the public analyses.
    WarnIfShort(&r, file, kImsRows);
    r.bearing = CatalogBearing("za2115");
    r.condition.shaft_speed_hz =
        CatalogJson().at("datasets").at("ims").at("condition").at("shaft_speed_hz").get<double>();
    SelectChannel(&r, options.channel);
    return r;
  }
};

}  // namespace

std::unique_ptr<Reader> MakeXjtuReader() { return std::make_unique<XjtuReader>(); }
std::unique_ptr<Reader> MakeFemtoReader() { return std::make_unique<FemtoReader>(); }
std::unique_ptr<Reader> MakeImsReader() { return std::make_unique<ImsReader>(); }

}  // namespace bt::ingest::internal
