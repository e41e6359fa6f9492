// The .mat readers (CWRU, Paderborn) on top of the one matio adapter.
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>

#include "common/error.h"
#include "ingest/catalog.h"
#include "ingest/internal/catalog_data.h"
#include "ingest/internal/mat_file.h"
#include "ingest/internal/readers.h"

namespace bt::ingest::internal {

namespace fs = std::filesystem;

namespace {

std::string Quote(const fs::path& p) { return "'" + p.string() + "'"; }

// ---------------------------------------------------------------------------------------------
// CWRU: X<nnn>_DE_time, X<nnn>_FE_time, X<nnn>_BA_time (n×1 double), X<nnn>RPM (1×1).

constexpr const char* kCwruChannels[] = {"DE", "FE", "BA"};

std::string CwruPrefix(long number) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "X%03ld", number);
  return buf;
}

// The record numbers that have at least one X<nnn>_<ch>_time variable.
std::map<long, std::vector<std::string>> CwruSets(const std::vector<std::string>& names) {
  std::map<long, std::vector<std::string>> sets;
  for (const auto& v : names) {
    if (v.size() < 10 || v[0] != 'X' || v.compare(v.size() - 5, 5, "_time") != 0) continue;
    const std::string ch = v.substr(v.size() - 7, 2);
    if (v[v.size() - 8] != '_' || (ch != "DE" && ch != "FE" && ch != "BA")) continue;
    if (auto n = WholeNumber(v.substr(1, v.size() - 9))) sets[*n].push_back(ch);
  }
  return sets;
}

const nlohmann::json* CwruRecord(std::optional<long> number) {
  if (!number) return nullptr;
  const auto& records = CatalogJson().at("datasets").at("cwru").at("records");
  const std::string key = std::to_string(*number);
  return records.contains(key) ? &records.at(key) : nullptr;
}

class CwruReader final : public Reader {
 public:
  Format format() const override { return Format::kCwru; }

  Recording Read(const fs::path& file, const ReadOptions& options) const override {
    options.Validate();
    const MatFile mat = MatFile::OpenRead(file);
    const auto file_number = TrailingNumber(file.stem().string());
    const auto sets = CwruSets(mat.variable_names());
    Recording r;
    r.source_file = file.string();
    std::string all;
    for (const auto& v : mat.variable_names()) all += (all.empty() ? "" : ", ") + v;
    long number = 0;
    // Select by the file's own number: 99.mat also holds X098 copies.
    if (file_number && sets.count(*file_number)) {
      number = *file_number;
    } else if (sets.size() == 1) {
      number = sets.begin()->first;
      if (file_number)
        r.warnings.push_back(Quote(file) + ": no " + CwruPrefix(*file_number) +
                             "_*_time variables; using the "
                             "only consistent set " +
                             CwruPrefix(number) + " (CWRU quirk, e.g. 174.mat)");
    } else if (sets.empty()) {
      throw DataError(Quote(file) +
                      ": no variable X<nnn>_DE_time, X<nnn>_FE_time or X<nnn>_BA_time "
                      "(variables: " +
                      all + ")");
    } else {
      throw DataError(Quote(file) + ": several variable sets (" + all +
                      ") and none named after the file" +
                      (file_number ? " (" + CwruPrefix(*file_number) + ")"
                                   : std::string(" (no number in the file name)")));
    }
    const std::string prefix = CwruPrefix(number);
    std::size_t length = 0;
    std::string first_var;
    for (const char* ch : kCwruChannels) {
      const std::string var = prefix + "_" + ch + "_time";
      if (!mat.Has(var)) continue;
      if (!options.channel.empty() && options.channel != ch) continue;
      const MatVarPtr v = mat.Read(var);
      Channel c;
      c.name = ch;
      c.unit = "g";
      c.samples = ToDoubleVector(v.get(), file, var, options.max_rows);
      if (length == 0) {
        length = c.samples.size();
        first_var = var;
      } else if (c.samples.size() != length) {
        throw DataError(Quote(file) + ": variable '" + var + "' has " +
                        std::to_string(c.samples.size()) + " samples but '" + first_var + "' has " +
                        std::to_string(length));
      }
      r.channels.push_back(std::move(c));
    }
    if (r.channels.empty())
      throw DataError(Quote(file) + ": no variable '" + prefix + "_" + options.channel +
                      "_time' (variables: " + all + ")");

    const nlohmann::json* rec = CwruRecord(file_number);
    if (const std::string rpm_var = prefix + "RPM"; mat.Has(rpm_var)) {
      const MatVarPtr v = mat.Read(rpm_var);
      const double rpm = ToScalar(v.get(), file, rpm_var);
      if (!(rpm > 0))
        throw DataError(Quote(file) + ": variable '" + rpm_var + "' = " + std::to_string(rpm) +
                        "; expected a speed > 0 rpm");
      r.condition.shaft_speed_hz = rpm / 60.0;
    } else if (rec) {
      const double rpm = rec->at("nominal_rpm").get<double>();
      r.condition.shaft_speed_hz = rpm / 60.0;
      r.warnings.push_back(Quote(file) + ": no variable '" + rpm_var +
                           "'; using the catalog's nominal " +
                           std::to_string(static_cast<long>(rpm)) + " rpm");
    } else {
      r.warnings.push_back(Quote(file) + ": no variable '" + rpm_var +
                           "' and record not in the catalog; "
                           "shaft speed unknown");
    }

    const std::string name = file.filename().string();
    if (options.sample_rate_hz > 0) {
      r.sample_rate_hz = options.sample_rate_hz;
    } else if (rec) {
      r.sample_rate_hz = rec->at("sample_rate_hz").get<double>();
    } else if (name.find("48k") != std::string::npos) {
      r.sample_rate_hz = 48000;
    } else if (name.find("12k") != std::string::npos) {
      r.sample_rate_hz = 12000;
    } else {
      throw DataError(Quote(file) + ": cannot tell the sample rate: record " +
                      (file_number ? std::to_string(*file_number) : std::string("(no number)")) +
                      " is not in the catalog and the name has no '12k' or '48k'; set "
                      "ReadOptions::sample_rate_hz");
    }
    if (rec) {
      r.bearing = CatalogBearing(rec->at("bearing").get<std::string>());
      r.fault = ParseFaultType(rec->at("fault").get<std::string>());
    }
    return r;
  }
};

// ---------------------------------------------------------------------------------------------
// Paderborn: <stem> = 1×1 struct {Info, X, Y, Description}; Y = 1×7 struct array
// {Name, Type, Data, Unit, Raster}. Channels are matched by Name.

constexpr double kPaderbornRateHz = 64000;
constexpr const char* kPaderbornChannels[] = {"vibration_1", "phase_current_1", "phase_current_2"};

std::size_t NumElements(const matvar_t* v) {
  std::size_t n = v->rank > 0 ? 1 : 0;
  for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
  return n;
}

std::string FieldNames(matvar_t* v) {
  std::string s;
  char* const* names = Mat_VarGetStructFieldnames(v);
  for (unsigned i = 0; names && i < Mat_VarGetNumberOfFields(v); ++i)
    s += (i ? ", " : "") + std::string(names[i]);
  return s;
}

matvar_t* Field(matvar_t* st, const char* field, std::size_t index, const fs::path& file,
                const std::string& what) {
  matvar_t* f = Mat_VarGetStructFieldByName(st, field, index);
  if (f == nullptr)
    throw DataError(Quote(file) + ": variable '" + what + "' has no field '" + field +
                    "' (fields: " + FieldNames(st) + ")");
  return f;
}

double Mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// "N15_M07_F10_KA01_1" -> the setting and code parts.
struct PaderbornName {
  double rpm = 0, force_n = 0;
  std::string code;
};
std::optional<PaderbornName> ParsePaderbornName(const std::string& stem) {
  if (stem.size() < 16 || stem[0] != 'N' || stem[3] != '_' || stem[8] != 'F' || stem[11] != '_')
    return std::nullopt;
  const auto speed = WholeNumber(stem.substr(1, 2));
  const auto force = WholeNumber(stem.substr(9, 2));
  const auto last = stem.rfind('_');
  if (!speed || !force || last <= 12) return std::nullopt;
  return PaderbornName{*speed * 100.0, *force * 100.0, stem.substr(12, last - 12)};
}

class PaderbornReader final : public Reader {
 public:
  Format format() const override { return Format::kPaderborn; }

  Recording Read(const fs::path& file, const ReadOptions& options) const override {
    options.Validate();
    const MatFile mat = MatFile::OpenRead(file);
    Recording r;
    r.source_file = file.string();
    std::string top_name = file.stem().string();
    if (!mat.Has(top_name)) {
      if (mat.variable_names().size() != 1)
        throw DataError(
            Quote(file) + ": no variable '" + top_name +
            "' named after the file; variables: " + std::to_string(mat.variable_names().size()));
      top_name = mat.variable_names().front();
      r.warnings.push_back(Quote(file) + ": the struct is named '" + top_name +
                           "', not after the file");
    }
    const MatVarPtr top = mat.Read(top_name);
    if (top->class_type != MAT_C_STRUCT || NumElements(top.get()) != 1)
      throw DataError(Quote(file) + ": variable '" + top_name + "' is a " +
                      MatClassName(top.get()) + " " + MatDims(top.get()) +
                      "; expected a 1x1 struct with fields Info, X, Y, Description");
    matvar_t* y = Field(top.get(), "Y", 0, file, top_name);
    const std::string y_name = top_name + ".Y";
    if (y->class_type != MAT_C_STRUCT)
      throw DataError(Quote(file) + ": variable '" + y_name + "' is a " + MatClassName(y) +
                      "; expected a struct array");
    std::map<std::string, std::size_t> by_name;
    std::string names;
    for (std::size_t i = 0; i < NumElements(y); ++i) {
      const std::string what = y_name + "(" + std::to_string(i + 1) + ").Name";
      const std::string n = ToString(Field(y, "Name", i, file, y_name), file, what);
      by_name.emplace(n, i);
      names += (names.empty() ? "" : ", ") + n;
    }
    auto data_of = [&](const std::string& channel) {
      const std::size_t i = by_name.at(channel);
      const std::string what = y_name + "(" + std::to_string(i + 1) + ").Data";
      return ToDoubleVector(Field(y, "Data", i, file, y_name), file, what, options.max_rows);
    };
    auto unit_of = [&](const std::string& channel) -> std::string {
      const std::size_t i = by_name.at(channel);
      matvar_t* u = Mat_VarGetStructFieldByName(y, "Unit", i);
      return u ? ToString(u, file, y_name + "(" + std::to_string(i + 1) + ").Unit") : "";
    };

    for (const char* ch : kPaderbornChannels) {
      if (!options.channel.empty() && options.channel != ch) continue;
      if (!by_name.count(ch))
        throw DataError(Quote(file) + ": variable '" + y_name + "' has no element with Name '" +
                        ch + "' (names: " + names + ")");
      Channel c;
      c.name = ch;
      c.samples = data_of(ch);
      c.unit = unit_of(ch);
      if (c.unit.empty()) {
        c.unit = c.name == "vibration_1" ? "g" : "A";
        r.warnings.push_back(Quote(file) + ": channel '" + c.name + "' has no Unit; assuming " +
                             c.unit);
      }
      r.channels.push_back(std::move(c));
    }
    if (r.channels.empty())
      throw DataError(Quote(file) + ": no channel '" + options.channel +
                      "'; channels: vibration_1, "
                      "phase_current_1, phase_current_2");
    // The 64 kHz channels can differ by a few samples; keep the common part.
    std::size_t shortest = r.channels.front().samples.size();
    for (const auto& c : r.channels) shortest = std::min(shortest, c.samples.size());
    for (auto& c : r.channels)
      if (c.samples.size() != shortest) {
        r.warnings.push_back(Quote(file) + ": channel '" + c.name + "' cut from " +
                             std::to_string(c.samples.size()) + " to " + std::to_string(shortest) +
                             " samples to match the other channels");
        c.samples.resize(shortest);
      }
    r.sample_rate_hz = options.sample_rate_hz > 0 ? options.sample_rate_hz : kPaderbornRateHz;

    const auto parsed = ParsePaderbornName(file.stem().string());
    // Mean measured speed and radial force (4 kHz channels) go into the operating condition.
    if (by_name.count("speed")) {
      const double mean = Mean(data_of("speed"));
      std::string unit = unit_of("speed");
      for (auto& ch : unit) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      r.condition.shaft_speed_hz =
          (unit == "hz" || unit == "1/s") ? mean : mean / 60.0;  // rpm by default.
    }
    if (!(r.condition.shaft_speed_hz > 0) && parsed) {
      r.condition.shaft_speed_hz = parsed->rpm / 60.0;
      r.warnings.push_back(Quote(file) +
                           ": no usable 'speed' channel; using the nominal speed of the file name");
    }
    if (by_name.count("force")) {
      std::string unit = unit_of("force");
      r.condition.radial_load_n = Mean(data_of("force")) * (unit == "kN" ? 1000.0 : 1.0);
    }
    if (!(r.condition.radial_load_n > 0) && parsed) {
      r.condition.radial_load_n = parsed->force_n;
      r.warnings.push_back(Quote(file) +
                           ": no usable 'force' channel; using the nominal force of the file name");
    }
    if (parsed) {
      const auto& codes = CatalogJson().at("datasets").at("paderborn").at("bearings");
      if (codes.contains(parsed->code)) {
        r.bearing = CatalogBearing(codes.at(parsed->code).at("bearing").get<std::string>());
        r.fault = ParseFaultType(codes.at(parsed->code).at("fault").get<std::string>());
      }
    }
    return r;
  }
};

}  // namespace

std::unique_ptr<Reader> MakeCwruReader() { return std::make_unique<CwruReader>(); }
std::unique_ptr<Reader> MakePaderbornReader() { return std::make_unique<PaderbornReader>(); }

}  // namespace bt::ingest::internal
