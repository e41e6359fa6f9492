#include "fleet/fleet.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <thread>

#include "common/atomic_file.h"
#include "common/progress.h"
#include "common/provenance.h"
#include "fleet/internal/mpi.h"
#include "fleet/internal/outcome.h"

namespace bt::fleet {
namespace {

namespace fs = std::filesystem;
using internal::CsvCell;
using internal::RowOutcome;
using nlohmann::json;

json InputsJson(const std::vector<InputChecksum>& inputs) {
  json a = json::array();
  for (const auto& in : inputs) a.push_back({{"path", in.path}, {"sha256", in.sha256}});
  return a;
}

std::optional<json> ReadStamp(const fs::path& row_dir) {
  std::ifstream in(row_dir / kStampFile, std::ios::binary);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

// Up to date: a stamp for the same row cells and options, every output it lists present with
// its checksum, and the inputs unchanged. Any doubt means "no".
bool UpToDate(const Row& row, const RowJob& job, const fs::path& row_dir) {
  try {
    const auto stamp = ReadStamp(row_dir);
    if (!stamp) return false;
    if (stamp->at("row") != json(row.cells) || stamp->at("options") != job.options_key)
      return false;
    for (const auto& f : stamp->at("files")) {
      const fs::path p = row_dir / f.at("name").get<std::string>();
      if (!fs::is_regular_file(p) || Sha256File(p) != f.at("sha256").get<std::string>())
        return false;
    }
    const std::vector<InputChecksum> now =
        job.inputs ? internal::ChecksumInputs(job.inputs(row)) : std::vector<InputChecksum>{};
    return stamp->at("inputs") == InputsJson(now);
  } catch (const std::exception&) {
    return false;
  }
}

// Removes what a killed earlier run may have left: atomic-write temporaries (".NAME.tmp.*").
void RemoveStaleTemporaries(const fs::path& row_dir) {
  std::error_code ec;
  if (!fs::is_directory(row_dir, ec)) return;
  std::vector<fs::path> stale;
  for (const auto& e : fs::recursive_directory_iterator(row_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos)
      stale.push_back(e.path());
  }
  for (const auto& p : stale) fs::remove(p, ec);
}

// Writes a finished row: the stamp goes first, then every file atomically, then the new stamp,
// so that a kill at any point leaves the row "not done".
void CommitRow(const Row& row, const RowOutcome& o, const RowJob& job, const fs::path& row_dir) {
  std::error_code ec;
  fs::remove(row_dir / kStampFile, ec);
  if (!o.ok) return;
  RemoveStaleTemporaries(row_dir);
  json files = json::array();
  for (const auto& [name, bytes] : o.files) {
    WriteFileAtomic(row_dir / name, bytes);
    files.push_back({{"name", name}, {"sha256", Sha256Hex(bytes)}});
  }
  const json stamp = {{"stamp_version", 1},
                      {"id", row.id},
                      {"row", row.cells},
                      {"options", job.options_key},
                      {"inputs", InputsJson(o.inputs)},
                      {"files", files},
                      {"headline", o.headline},
                      {"version", ToolVersion()},
                      {"git_commit", GitCommit()}};
  WriteFileAtomic(row_dir / kStampFile, stamp.dump(1) + "\n");
}

std::string CsvValue(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return CsvCell(v.get<std::string>());
  return CsvCell(v.dump());
}

std::string Duration(double s) {
  char buf[64];
  if (s < 90)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400)
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

struct Failure {
  std::string error;
  int exit_code = 0;
};

// One summary entry per row, in row order; finished rows' figures come from their stamps, so a
// resumed run's summary holds the rows it skipped too.
json SummaryEntry(const Row& row, RowStatus status, const std::map<std::size_t, Failure>& failures,
                  std::size_t i, const fs::path& out_dir) {
  json e = {{"id", row.id},          {"where", row.where}, {"status", RowStatusName(status)},
            {"exit_code", 0},        {"error", ""},        {"headline", json::object()},
            {"files", json::array()}};
  if (status == RowStatus::kInvalid) {
    e["error"] = row.error;
    e["exit_code"] = static_cast<int>(ExitCode::kData);
  } else if (status == RowStatus::kFailed) {
    e["error"] = failures.at(i).error;
    e["exit_code"] = failures.at(i).exit_code;
  } else if (const auto stamp = ReadStamp(out_dir / row.id)) {
    e["headline"] = stamp->at("headline");
    for (const auto& f : stamp->at("files"))
      e["files"].push_back(row.id + "/" + f.at("name").get<std::string>());
  }
  return e;
}

void WriteSummaries(const std::vector<Row>& rows, const FleetSummary& s,
                    const std::map<std::size_t, Failure>& failures, const RowJob& job,
                    const FleetOptions& options, int jobs, int ranks) {
  std::map<std::string, long> counts = {{"ok", 0}, {"skipped", 0}, {"failed", 0}, {"invalid", 0}};
  for (RowStatus st : s.status) ++counts[RowStatusName(st)];
  WriteFileAtomic(options.out_dir / "summary.csv", [&](std::ostream& out) {
    out << "id,status,exit_code,error";
    for (const auto& c : job.headline_columns) out << "," << c;
    out << "\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const json e = SummaryEntry(rows[i], s.status[i], failures, i, options.out_dir);
      out << CsvCell(rows[i].id) << "," << e["status"].get<std::string>() << ","
          << e["exit_code"].get<int>() << "," << CsvCell(e["error"].get<std::string>());
      for (const auto& c : job.headline_columns)
        out << "," << CsvValue(e["headline"].value(c, json()));
      out << "\n";
    }
  });
  json source = {{"path", options.source.string()}, {"sha256", ""}};
  if (!options.source.empty()) source["sha256"] = Sha256File(options.source);
  const json provenance = {{"tool", "bearingtwin"},
                           {"version", ToolVersion()},
                           {"git_commit", GitCommit()},
                           {"command_line", options.command_line},
                           {"layout", {{"jobs", jobs}, {"mpi_ranks", ranks}}}};
  WriteFileAtomic(options.out_dir / "summary.json", [&](std::ostream& out) {
    out << "{\n\"schema_version\": 1,\n\"command\": " << json(job.tool).dump()
        << ",\n\"source\": " << source.dump() << ",\n\"counts\": " << json(counts).dump()
        << ",\n\"exit_code\": " << static_cast<int>(s.exit_code) << ",\n\"runs\": [";
    for (std::size_t i = 0; i < rows.size(); ++i)
      out << (i ? ",\n" : "\n")
          << SummaryEntry(rows[i], s.status[i], failures, i, options.out_dir).dump();
    out << "\n],\n\"provenance\": " << provenance.dump(1) << "\n}\n";
  });
}

}  // namespace

std::string Row::Cell(const std::string& column) const {
  const auto it = cells.find(column);
  return it == cells.end() ? std::string() : it->second;
}

const char* RowStatusName(RowStatus status) {
  switch (status) {
    case RowStatus::kOk:
      return "ok";
    case RowStatus::kSkipped:
      return "skipped";
    case RowStatus::kFailed:
      return "failed";
    case RowStatus::kInvalid:
      return "invalid";
  }
  return "?";
}

void FleetOptions::Validate() const {
  if (out_dir.empty()) throw ConfigError("FleetOptions::out_dir = ''; give --out-dir DIR");
  if (jobs < 0)
    throw ConfigError("FleetOptions::jobs = " + std::to_string(jobs) + "; must be >= 0");
}

bool LaunchedByMpirun() { return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr; }

FleetSummary RunFleet(const RowSource& make_rows, const RowJob& job, const FleetOptions& options) {
  options.Validate();
  const bool mpi = LaunchedByMpirun();
  internal::MpiWorld world;
  if (mpi) {
    world = internal::MpiStart();
    if (world.rank != 0) {
      internal::MpiServe(job);
      FleetSummary worker;
      worker.coordinator = false;
      return worker;
    }
  }
  std::vector<Row> rows;
  try {
    rows = make_rows();
    std::error_code ec;
    fs::create_directories(options.out_dir, ec);
    if (!fs::is_directory(options.out_dir))
      throw IoError("cannot create the output folder '" + options.out_dir.string() + "'");
  } catch (...) {
    if (world.size > 1) internal::MpiStopWorkers();
    throw;
  }
  const Progress progress(options.quiet);
  FleetSummary summary;
  summary.status.assign(rows.size(), RowStatus::kOk);
  std::vector<std::size_t> todo;
  long skipped = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].error.empty()) {
      summary.status[i] = RowStatus::kInvalid;
      std::fprintf(stderr, "%s: error: %s\n", job.tool.c_str(), rows[i].error.c_str());
    } else if (!options.force && UpToDate(rows[i], job, options.out_dir / rows[i].id)) {
      summary.status[i] = RowStatus::kSkipped;
      ++skipped;
    } else {
      todo.push_back(i);
    }
  }
  if (skipped > 0)
    progress.Report(job.tool + ": " + std::to_string(skipped) + " of " +
                    std::to_string(rows.size()) +
                    " rows up to date, skipped (--force redoes them)");
  // Rows run at once in this process. Under mpirun with several ranks, rank 0 only hands out
  // and writes unless --jobs asks it to run rows too; a lone rank runs one at a time.
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = options.jobs > 0 ? options.jobs
                   : !mpi           ? static_cast<int>(cores)
                   : world.size > 1 ? 0
                                    : 1;

  std::map<std::size_t, Failure> failures;
  const auto start = std::chrono::steady_clock::now();
  std::size_t finished = 0;
  const auto commit = [&](const RowOutcome& o) {
    const Row& row = rows[o.index];
    CommitRow(row, o, job, options.out_dir / row.id);
    if (!o.ok) {
      summary.status[o.index] = RowStatus::kFailed;
      failures[o.index] = {o.error, o.exit_code};
    }
    ++finished;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double eta =
        elapsed / static_cast<double>(finished) * static_cast<double>(todo.size() - finished);
    progress.Report(
        job.tool + ": [" + std::to_string(finished) + "/" + std::to_string(todo.size()) + "] " +
        row.id + (o.ok ? " ok" : " FAILED") + " in " + Duration(o.seconds) +
        (finished < todo.size() ? ", ETA " + Duration(eta) : ", done in " + Duration(elapsed)) +
        (o.ok ? "" : ": " + o.error));
  };
  {
    internal::Dispenser dispenser(todo);
    const int local =
        static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(jobs), todo.size()));
    internal::LocalPool pool(
        local, [&] { return dispenser.Next(); },
        [&](std::size_t i) { return internal::ExecuteRow(rows[i], i, job); });
    if (world.size > 1) {
      internal::MpiCoordinate(rows, dispenser, pool, todo.size(), commit);
    } else {
      while (finished < todo.size())
        if (auto o = pool.Pop(200)) commit(*o);
    }
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (summary.status[i] == RowStatus::kInvalid) {
      summary.exit_code = ExitCode::kData;
      break;
    }
    if (summary.status[i] == RowStatus::kFailed) {
      summary.exit_code = static_cast<ExitCode>(failures[i].exit_code);
      break;
    }
  }
  WriteSummaries(rows, summary, failures, job, options, jobs, world.size);
  return summary;
}

}  // namespace bt::fleet
