#include "fleet/grid.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/provenance.h"
#include "fleet/internal/outcome.h"
#include "ingest/write_recording.h"
#include "twin/simulate_command.h"
#include "twin/twin_parameters_json.h"

namespace bt::fleet {
namespace {

namespace fs = std::filesystem;
using internal::CsvCell;
using nlohmann::json;

constexpr std::size_t kMaxCombinations = 1'000'000;

bool IsString(const std::string& axis) { return axis == "bearing" || axis == "fault"; }

void CheckValue(const std::string& axis, const json& v, const std::string& where) {
  bool good = false;
  if (IsString(axis))
    good = v.is_string();
  else if (axis == "effects")
    good = v.is_object();
  else if (axis == "seed")
    good = v.is_number_unsigned();
  else
    good = v.is_number() && std::isfinite(v.get<double>());
  if (!good)
    throw DataError(where + ": " + v.dump() + " is not " +
                    (IsString(axis)      ? "a string"
                     : axis == "effects" ? "an object of effect fields"
                     : axis == "seed"    ? "an integer >= 0"
                                         : "a number"));
}

double Rms(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v * v;
  return x.empty() ? 0.0 : std::sqrt(s / static_cast<double>(x.size()));
}

std::string Label(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// One combination: its record, in the grid's format, and its parameter sidecar.
json WriteRecord(const Row& row, const fs::path& dir, const std::string& single) {
  const auto value = [&](const char* axis) {
    return json::parse(row.Cell(axis).empty() ? "null" : row.Cell(axis));
  };
  twin::SimulateCommand cmd;
  if (!row.Cell("bearing").empty()) cmd.bearing = value("bearing").get<std::string>();
  if (!row.Cell("rpm").empty()) cmd.rpm = value("rpm").get<double>();
  if (!row.Cell("load_n").empty()) cmd.load_n = value("load_n").get<double>();
  if (!row.Cell("fault").empty()) cmd.fault = value("fault").get<std::string>();
  if (!row.Cell("defect_width_mm").empty())
    cmd.defect_width_mm = value("defect_width_mm").get<double>();
  if (!row.Cell("seed").empty()) cmd.sim.seed = value("seed").get<std::uint64_t>();
  if (!row.Cell("duration_s").empty()) cmd.sim.duration_s = value("duration_s").get<double>();
  if (!row.Cell("fs_hz").empty()) cmd.sim.fs_hz = value("fs_hz").get<double>();
  cmd.out_csv = dir / (row.id + ".csv");
  twin::TwinParameters p = twin::ResolveParameters(cmd);
  if (!row.Cell("effects").empty()) {
    json pj = p;
    pj["effects"].merge_patch(value("effects"));
    try {
      p = pj.get<twin::TwinParameters>();  // Strict: unknown effect fields are refused.
    } catch (const ConfigError& e) {
      throw ConfigError(row.where + ": effects: " + e.what());
    }
  }
  const twin::SimulationResult r = twin::SimulateWithStats(p, cmd.sim);
  const ingest::Recording& rec = r.recording;
  fs::path file;
  if (row.Cell("format") == "\"cwru\"") {
    ingest::Recording mat = rec;
    mat.channels = {rec.channels[rec.ChannelIndex("vertical")]};
    mat.channels[0].name = "DE";  // The CWRU layout names channels by position.
    file = dir / (row.id + ".mat");
    ingest::WriteRecording(file, mat, ingest::Format::kCwru);
  } else {
    file = cmd.out_csv;
    ingest::WriteRecording(file, rec, ingest::Format::kXjtu);
  }
  json labels = json::object();
  for (const auto& [axis, text] : row.cells) labels[axis] = json::parse(text);
  const Provenance prov;
  const json side = {{"labels", labels},
                     {"parameters", p},
                     {"sim_options",
                      {{"duration_s", cmd.sim.duration_s},
                       {"fs_hz", cmd.sim.fs_hz},
                       {"seed", cmd.sim.seed},
                       {"discard_s", cmd.sim.discard_s}}},
                     {"provenance",
                      {{"tool", prov.tool},
                       {"version", prov.version},
                       {"git_commit", prov.git_commit},
                       {"command_line", single},
                       {"seed", cmd.sim.seed}}}};
  WriteFileAtomic(dir / (row.id + ".params.json"), side.dump(2) + "\n");
  return json{{"samples", rec.channels.front().samples.size()},
              {"rms_horizontal_g", Rms(rec.channels[rec.ChannelIndex("horizontal")].samples)},
              {"rms_vertical_g", Rms(rec.channels[rec.ChannelIndex("vertical")].samples)}};
}

// DIR/index.csv: one line per record written, for training scripts (pandas.read_csv).
void WriteIndex(const std::vector<Row>& rows, const FleetSummary& s, const fs::path& out_dir) {
  WriteFileAtomic(out_dir / "index.csv", [&](std::ostream& out) {
    out << "id,file,format";
    for (const auto& axis : GridAxes()) out << "," << axis;
    out << ",params_json\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (s.status[i] != RowStatus::kOk && s.status[i] != RowStatus::kSkipped) continue;
      const Row& row = rows[i];
      std::ifstream in(out_dir / row.id / (row.id + ".params.json"), std::ios::binary);
      const json side = json::parse(in);
      const std::string format = json::parse(row.Cell("format")).get<std::string>();
      out << row.id << "," << row.id << "/" << row.id << (format == "cwru" ? ".mat" : ".csv") << ","
          << format;
      for (const auto& axis : GridAxes())
        out << "," << CsvCell(row.Cell(axis).empty() ? "" : Label(json::parse(row.Cell(axis))));
      const json params = {{"parameters", side.at("parameters")},
                           {"sim_options", side.at("sim_options")}};
      out << "," << CsvCell(params.dump()) << "\n";
    }
  });
}

}  // namespace

const std::vector<std::string>& GridAxes() {
  static const std::vector<std::string> axes = {
      "bearing", "rpm",  "load_n",     "fault", "defect_width_mm",
      "effects", "seed", "duration_s", "fs_hz"};
  return axes;
}

Grid ReadGrid(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError("cannot read grid '" + path.string() + "'");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw DataError(path.string() + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw DataError(path.string() + ": the grid must be a JSON object of axes");
  Grid g;
  std::vector<std::pair<std::string, std::vector<json>>> axes;
  for (const auto& [key, value] : j.items()) {
    const std::string where = path.string() + ": key '" + key + "'";
    if (key == "format") {
      if (!value.is_string() || (value != "xjtu" && value != "cwru"))
        throw DataError(where + ": must be \"xjtu\" or \"cwru\"");
      g.format = value.get<std::string>();
      continue;
    }
    if (std::find(GridAxes().begin(), GridAxes().end(), key) == GridAxes().end())
      throw DataError(where +
                      ": unknown axis (axes: bearing, rpm, load_n, fault, defect_width_mm, "
                      "effects, seed, duration_s, fs_hz; and format)");
  }
  std::size_t total = 1;
  for (const auto& axis : GridAxes()) {
    if (!j.contains(axis)) continue;
    const json& v = j.at(axis);
    std::vector<json> values =
        v.is_array() ? std::vector<json>(v.begin(), v.end()) : std::vector<json>{v};
    const std::string where = path.string() + ": key '" + axis + "'";
    if (values.empty()) throw DataError(where + ": empty list of values");
    for (std::size_t k = 0; k < values.size(); ++k)
      CheckValue(axis, values[k], where + " value " + std::to_string(k + 1));
    total *= values.size();
    if (total > kMaxCombinations)
      throw DataError(path.string() + ": more than " + std::to_string(kMaxCombinations) +
                      " combinations");
    axes.emplace_back(axis, std::move(values));
  }
  const int width = std::max(4, static_cast<int>(std::to_string(total).size()));
  for (std::size_t k = 0; k < total; ++k) {
    Row row;
    std::string number = std::to_string(k + 1);
    row.id = "r" + std::string(static_cast<std::size_t>(width) - number.size(), '0') + number;
    row.where = path.string() + " combination " + std::to_string(k + 1);
    row.cells["format"] = json(g.format).dump();  // Rows travel alone to MPI ranks.
    std::size_t rest = k;
    for (auto a = axes.rbegin(); a != axes.rend(); ++a) {  // The last axis varies fastest.
      row.cells[a->first] = a->second[rest % a->second.size()].dump();
      rest /= a->second.size();
    }
    g.rows.push_back(std::move(row));
  }
  return g;
}

int RunGrid(const GridCommand& command) {
  RowJob job;
  job.tool = "generate";
  job.headline_columns = {"samples", "rms_horizontal_g", "rms_vertical_g"};
  const std::string single =
      "generate --grid " + command.grid.string() + " --out " + command.fleet.out_dir.string();
  job.run = [single](const Row& row, const fs::path& dir) { return WriteRecord(row, dir, single); };
  FleetOptions fo = command.fleet;
  fo.source = command.grid;
  std::vector<Row> rows;
  const FleetSummary s = RunFleet(
      [&] {
        rows = ReadGrid(command.grid).rows;
        return rows;
      },
      job, fo);
  if (s.coordinator) WriteIndex(rows, s, fo.out_dir);
  return static_cast<int>(s.exit_code);
}

}  // namespace bt::fleet
