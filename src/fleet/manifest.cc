#include "fleet/manifest.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/data_root.h"
#include "ingest/catalog.h"

namespace bt::fleet {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kColumns = {"id",      "dataset", "run",    "folder", "format",
                                           "bearing", "rpm",     "load_n", "fault"};

std::string Trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// One CSV line into cells; double-quoted cells may hold commas and "" for a quote.
std::vector<std::string> SplitCsvLine(const std::string& line, const std::string& where) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  if (quoted) throw DataError(where + ": a quoted cell is not closed");
  for (auto& c : cells) c = Trim(c);
  return cells;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool ParseNumber(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

// Ids become folder names: letters, digits, '.', '_', '-'; no leading dot (hidden, "..").
std::string IdProblem(const std::string& id) {
  if (id.empty()) return "the id is empty";
  if (id.size() > 100) return "the id is longer than 100 characters";
  if (id[0] == '.') return "the id '" + id + "' starts with a dot";
  for (char c : id)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-')
      return "the id '" + id + "' has a character other than letters, digits, '.', '_', '-'";
  if (id == "summary.csv" || id == "summary.json" || id == "index.csv")
    return "the id '" + id + "' is the name of a summary file";
  return "";
}

bool Readable(const fs::path& p, bool directory) {
  std::error_code ec;
  if (directory) {
    if (!fs::is_directory(p, ec)) return false;
    fs::directory_iterator it(p, ec);
    return !ec;
  }
  if (!fs::is_regular_file(p, ec)) return false;
  return static_cast<bool>(std::ifstream(p, std::ios::binary));
}

// The problem with one row's cells, "" when there is none. Fills the resolved folder.
std::string RowProblem(Row& row, const fs::path& manifest_dir, const ManifestOptions& o,
                       const std::optional<fs::path>& root) {
  const std::string dataset = row.Cell("dataset"), folder = row.Cell("folder");
  if (!dataset.empty() && !folder.empty()) return "give dataset,run or folder, not both";
  if (!dataset.empty()) {
    if (std::find(o.datasets.begin(), o.datasets.end(), dataset) == o.datasets.end())
      return "unknown dataset '" + dataset + "' (this command takes: " + Join(o.datasets) + ")";
    const std::string run = row.Cell("run");
    if (run.empty()) return "dataset '" + dataset + "' needs a run in the 'run' column";
    try {
      const fs::path r = root ? *root : fs::path(".");
      if (ingest::CatalogRunIds(dataset).empty())
        ingest::ResolveRecord(dataset, run, r);
      else
        ingest::ResolveRun(dataset, run, r);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  if (folder.empty()) return "give dataset and run, or folder";
  const fs::path p = fs::path(folder).is_absolute() ? fs::path(folder) : manifest_dir / folder;
  if (!Readable(p, o.folder_is_directory))
    return std::string(o.folder_is_directory ? "folder" : "file") + " '" + p.string() +
           "' cannot be read";
  row.cells["folder"] = p.lexically_normal().string();
  try {
    if (!row.Cell("format").empty()) ingest::ParseFormat(row.Cell("format"));
    if (row.Cell("bearing").empty()) return "a folder row needs a bearing (one of the catalog ids)";
    ingest::CatalogBearing(row.Cell("bearing"));
    if (!row.Cell("fault").empty()) ingest::ParseFaultType(row.Cell("fault"));
  } catch (const Error& e) {
    return e.what();
  }
  double v = 0;
  if (!ParseNumber(row.Cell("rpm"), v) || !(v > 0))
    return "rpm '" + row.Cell("rpm") + "' is not a number > 0";
  if (!row.Cell("load_n").empty() && (!ParseNumber(row.Cell("load_n"), v) || v < 0))
    return "load_n '" + row.Cell("load_n") + "' is not a number >= 0";
  return "";
}

void ListFiles(const fs::path& dir, std::vector<fs::path>& out) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
}

}  // namespace

std::vector<Row> ReadManifest(const fs::path& path, const ManifestOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError("cannot read manifest '" + path.string() + "'");
  const std::string file = path.string();
  const auto root = ResolveDataRoot(options.data_root);
  const fs::path manifest_dir = path.parent_path();
  std::vector<std::string> header;
  std::vector<Row> rows;
  std::map<std::string, long> first_line;
  std::string line;
  for (long n = 1; std::getline(in, line); ++n) {
    if (n == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty() || Trim(line)[0] == '#') continue;
    const std::string where = file + ":" + std::to_string(n);
    std::vector<std::string> cells = SplitCsvLine(line, where);
    if (header.empty()) {
      header = cells;
      for (const auto& c : header)
        if (std::find(kColumns.begin(), kColumns.end(), c) == kColumns.end())
          throw DataError(where + ": unknown column '" + c + "' (columns: " + Join(kColumns) + ")");
      const auto has = [&](const char* c) {
        return std::find(header.begin(), header.end(), c) != header.end();
      };
      if (!has("id") || !((has("dataset") && has("run")) || has("folder")))
        throw DataError(where +
                        ": the header needs the columns id,dataset,run or "
                        "id,folder,format,bearing,rpm,load_n,fault; it has " +
                        Join(header));
      if (std::set<std::string>(header.begin(), header.end()).size() != header.size())
        throw DataError(where + ": a column appears twice in the header");
      continue;
    }
    Row row;
    row.where = where;
    if (cells.size() > header.size()) {
      row.id = cells[0];
      row.error = where + ": " + std::to_string(cells.size()) + " cells, the header has " +
                  std::to_string(header.size());
      rows.push_back(row);
      continue;
    }
    for (std::size_t c = 0; c < cells.size(); ++c)
      if (!cells[c].empty()) row.cells[header[c]] = cells[c];
    row.id = row.Cell("id");
    row.cells.erase("id");
    std::string problem = IdProblem(row.id);
    if (problem.empty() && first_line.count(row.id))
      problem = "duplicate id '" + row.id + "' (first on line " +
                std::to_string(first_line[row.id]) + ")";
    if (problem.empty()) {
      first_line[row.id] = n;
      problem = RowProblem(row, manifest_dir, options, root);
    }
    if (!problem.empty()) row.error = where + ": " + problem;
    rows.push_back(row);
  }
  if (header.empty()) throw DataError(file + ": empty manifest (no header line)");
  if (rows.empty()) throw DataError(file + ": the manifest has a header but no rows");
  return rows;
}

RowInputs ManifestRowInputs(const Row& row, const std::optional<fs::path>& data_root) {
  RowInputs in;
  std::error_code ec;
  if (!row.Cell("dataset").empty()) {
    const auto root = ResolveDataRoot(data_root);
    if (!root) return in;
    const std::string dataset = row.Cell("dataset"), run = row.Cell("run");
    if (ingest::CatalogRunIds(dataset).empty()) {
      const ingest::RecordSpec spec = ingest::ResolveRecord(dataset, run, *root);
      if (fs::is_regular_file(spec.file, ec)) in = {spec.file.parent_path(), {spec.file}};
    } else {
      const ingest::RunSpec spec = ingest::ResolveRun(dataset, run, *root);
      if (fs::is_directory(spec.folder, ec)) {
        in.base = spec.folder;
        ListFiles(spec.folder, in.files);
      }
    }
    return in;
  }
  const fs::path folder = row.Cell("folder");
  if (fs::is_directory(folder, ec)) {
    in.base = folder;
    ListFiles(folder, in.files);
  } else {
    in = {folder.parent_path(), {folder}};
  }
  return in;
}

int RunManifestCommand(ManifestCommand c) {
  if (!c.job.inputs) {
    c.job.inputs = [root = c.manifest_options.data_root](const Row& row) {
      return ManifestRowInputs(row, root);
    };
  }
  c.fleet.source = c.manifest;
  const FleetSummary s =
      RunFleet([&] { return ReadManifest(c.manifest, c.manifest_options); }, c.job, c.fleet);
  return static_cast<int>(s.exit_code);
}

}  // namespace bt::fleet
