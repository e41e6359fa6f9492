#include "ingest/read_recording.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>

#include "common/error.h"
#include "ingest/internal/csv_table.h"
#include "ingest/internal/mat_file.h"
#include "ingest/internal/readers.h"
#include "ingest/internal/text_file.h"

namespace bt::ingest {

namespace fs = std::filesystem;

const char* FormatName(Format format) {
  switch (format) {
    case Format::kXjtu:
      return "xjtu";
    case Format::kFemto:
      return "femto";
    case Format::kCwru:
      return "cwru";
    case Format::kIms:
      return "ims";
    case Format::kPaderborn:
      return "paderborn";
  }
  return "unknown";
}

Format ParseFormat(const std::string& name) {
  for (Format f : {Format::kXjtu, Format::kFemto, Format::kCwru, Format::kIms, Format::kPaderborn})
    if (name == FormatName(f)) return f;
  throw ConfigError("unknown format '" + name +
                    "'; expected one of xjtu, femto, cwru, ims, paderborn");
}

void ReadOptions::Validate() const {
  if (!(sample_rate_hz >= 0) || !std::isfinite(sample_rate_hz))
    throw ConfigError("ReadOptions::sample_rate_hz = " + std::to_string(sample_rate_hz) +
                      "; must be >= 0 (0 = the format's rate)");
  if (max_rows < 1)
    throw ConfigError("ReadOptions::max_rows = " + std::to_string(max_rows) + "; must be >= 1");
  if (max_snapshots < 1)
    throw ConfigError("ReadOptions::max_snapshots = " + std::to_string(max_snapshots) +
                      "; must be >= 1");
}

std::vector<SnapshotRef> Reader::ListRun(const fs::path& dir) const {
  // One-off record formats have no snapshot numbers: list the .mat files in name order.
  auto refs =
      internal::ListNumberedSnapshots(dir, "*.mat", [](const fs::path& p) -> std::optional<long> {
        if (p.extension() != ".mat") return std::nullopt;
        return -1;  // Numbered below, after sorting by name.
      });
  std::sort(refs.begin(), refs.end(), [](const SnapshotRef& a, const SnapshotRef& b) {
    return a.path.filename() < b.path.filename();
  });
  for (std::size_t i = 0; i < refs.size(); ++i) refs[i].index = static_cast<long>(i) + 1;
  return refs;
}

std::unique_ptr<Reader> MakeReader(Format format) {
  switch (format) {
    case Format::kXjtu:
      return internal::MakeXjtuReader();
    case Format::kFemto:
      return internal::MakeFemtoReader();
    case Format::kCwru:
      return internal::MakeCwruReader();
    case Format::kIms:
      return internal::MakeImsReader();
    case Format::kPaderborn:
      return internal::MakePaderbornReader();
  }
  BT_DEMAND(false);
}

Recording ReadRecording(const fs::path& file, Format format, const ReadOptions& options) {
  return MakeReader(format)->Read(file, options);
}

namespace {

bool IsImsTimestamp(const std::string& name) {
  // YYYY.MM.DD.HH.MM.SS
  if (name.size() != 19) return false;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const bool dot = (i == 4 || i == 7 || i == 10 || i == 13 || i == 16);
    if (dot ? name[i] != '.' : !std::isdigit(static_cast<unsigned char>(name[i]))) return false;
  }
  return true;
}

bool IsPaderbornStem(const std::string& s) {
  // N15_M07_F10_KA01_1
  return s.size() >= 16 && s[0] == 'N' && s[3] == '_' && s[4] == 'M' && s[7] == '_' &&
         s[8] == 'F' && s[11] == '_' && s[12] == 'K';
}

std::size_t CountNumericFields(const std::string& line, char sep) {
  std::size_t n = 0;
  for (auto f : internal::SplitFields(line, sep)) {
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    double v;
    if (f.empty() || std::from_chars(f.data(), f.data() + f.size(), v).ec != std::errc()) return 0;
    ++n;
  }
  return n;
}

}  // namespace

Format GuessFormat(const fs::path& file) {
  const std::string name = file.filename().string();
  const std::string stem = file.stem().string();
  const std::string ext = file.extension().string();
  const std::string where = "cannot tell the format of '" + file.string() + "'";
  if (IsImsTimestamp(name)) return Format::kIms;
  if (ext == ".mat") {
    if (IsPaderbornStem(stem)) return Format::kPaderborn;
    const auto mat = internal::MatFile::OpenRead(file);
    for (const auto& v : mat.variable_names()) {
      const auto n = v.size();
      if (v.size() > 8 && v[0] == 'X' &&
          (v.compare(n - 8, 8, "_DE_time") == 0 || v.compare(n - 8, 8, "_FE_time") == 0 ||
           v.compare(n - 8, 8, "_BA_time") == 0))
        return Format::kCwru;
    }
    if (mat.variable_names().size() == 1 && mat.Has(stem)) return Format::kPaderborn;
    throw DataError(where +
                    ": a .mat file with neither CWRU variables (X<nnn>_DE_time) nor a "
                    "Paderborn struct named after the file; pass the format explicitly");
  }
  if (ext == ".csv" && stem.rfind("acc_", 0) == 0) return Format::kFemto;
  const std::string first = internal::ReadFirstLine(file);
  std::string lower = first;
  for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower.rfind("horizontal_vibration_signals", 0) == 0) return Format::kXjtu;
  if (CountNumericFields(first, ',') == 6 || CountNumericFields(first, ';') == 6)
    return Format::kFemto;
  const std::size_t tabs = CountNumericFields(first, '\t');
  if (tabs == 4 || tabs == 8) return Format::kIms;
  throw DataError(where + " from its name or its line 1 (\"" + first.substr(0, 60) +
                  "\"); pass the format explicitly");
}

void ForEachSnapshot(const fs::path& folder, Format format, const ReadOptions& options,
                     const std::function<void(const SnapshotRef&, Recording&&)>& visit) {
  options.Validate();
  const auto reader = MakeReader(format);
  const std::vector<SnapshotRef> refs = reader->ListRun(folder);
  if (refs.size() > options.max_snapshots)
    throw DataError("run folder '" + folder.string() + "' holds " + std::to_string(refs.size()) +
                    " snapshot files, more than ReadOptions::max_snapshots = " +
                    std::to_string(options.max_snapshots));
  for (const SnapshotRef& ref : refs) {
    Recording recording = reader->Read(ref.path, options);
    recording.time_s = ref.time_s;
    visit(ref, std::move(recording));
  }
}

}  // namespace bt::ingest
