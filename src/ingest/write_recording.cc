#include "ingest/write_recording.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/atomic_file.h"
#include "common/error.h"
#include "ingest/internal/mat_file.h"
#include "ingest/internal/readers.h"

namespace bt::ingest {

namespace fs = std::filesystem;

namespace {

// Shortest text that reads back to the same double.
void AppendNumber(std::string* out, double v) {
  char buf[32];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  BT_DEMAND(ec == std::errc());
  out->append(buf, p);
}

void CheckShape(const Recording& r, const fs::path& path, const char* format) {
  if (r.channels.empty())
    throw DataError("cannot write '" + path.string() + "' as " + format + ": no channels");
  for (const auto& c : r.channels) {
    if (c.samples.size() != r.num_samples())
      throw DataError("cannot write '" + path.string() + "' as " + format + ": channel '" + c.name +
                      "' has " + std::to_string(c.samples.size()) + " samples, channel '" +
                      r.channels.front().name + "' has " + std::to_string(r.num_samples()));
    for (double v : c.samples)
      if (!std::isfinite(v))
        throw DataError("cannot write '" + path.string() + "': channel '" + c.name +
                        "' holds NaN or Inf");
  }
  if (r.num_samples() == 0) throw DataError("cannot write '" + path.string() + "': no samples");
}

const Channel& Named(const Recording& r, const fs::path& path, const char* format,
                     const std::string& name) {
  for (const auto& c : r.channels)
    if (c.name == name) return c;
  throw DataError("cannot write '" + path.string() + "' as " + format + ": no channel '" + name +
                  "'");
}

std::string TextTable(const std::vector<const std::vector<double>*>& columns, char sep,
                      const std::string& header) {
  std::string out = header;
  const std::size_t rows = columns.front()->size();
  out.reserve(header.size() + rows * columns.size() * 24);
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c) out += sep;
      AppendNumber(&out, (*columns[c])[i]);
    }
    out += '\n';
  }
  return out;
}

void WriteXjtu(const fs::path& path, const Recording& r) {
  const auto& h = Named(r, path, "xjtu", "horizontal");
  const auto& v = Named(r, path, "xjtu", "vertical");
  WriteFileAtomic(path, TextTable({&h.samples, &v.samples}, ',',
                                  "Horizontal_vibration_signals,Vertical_vibration_signals\n"));
}

void WriteFemto(const fs::path& path, const Recording& r) {
  if (!(r.sample_rate_hz > 0))
    throw DataError("cannot write '" + path.string() +
                    "' as femto: sample_rate_hz must be > 0 for the clock columns");
  const auto& h = Named(r, path, "femto", "horizontal");
  const auto& v = Named(r, path, "femto", "vertical");
  std::string out;
  out.reserve(h.samples.size() * 56);
  for (std::size_t i = 0; i < h.samples.size(); ++i) {
    // Clock of sample i, seconds since midnight, split like the originals.
    const double t = std::fmod(r.time_s + static_cast<double>(i) / r.sample_rate_hz, 86400.0);
    const double whole = std::floor(t);
    const long s = static_cast<long>(whole);
    char clock[48];
    std::snprintf(clock, sizeof clock, "%ld,%ld,%ld,", s / 3600, (s / 60) % 60, s % 60);
    out += clock;
    AppendNumber(&out, (t - whole) * 1e6);
    out += ',';
    AppendNumber(&out, h.samples[i]);
    out += ',';
    AppendNumber(&out, v.samples[i]);
    out += '\n';
  }
  WriteFileAtomic(path, out);
}

void WriteIms(const fs::path& path, const Recording& r) {
  if (r.channels.size() != 4 && r.channels.size() != 8)
    throw DataError("cannot write '" + path.string() + "' as ims: " +
                    std::to_string(r.channels.size()) + " channels; IMS files hold 4 or 8");
  std::vector<const std::vector<double>*> cols;
  for (const auto& c : r.channels) cols.push_back(&c.samples);
  WriteFileAtomic(path, TextTable(cols, '\t', ""));
}

void WriteCwru(const fs::path& path, const Recording& r) {
  for (const auto& c : r.channels)
    if (c.name != "DE" && c.name != "FE" && c.name != "BA")
      throw DataError("cannot write '" + path.string() + "' as cwru: channel '" + c.name +
                      "'; CWRU channels are DE, FE, BA");
  const long number = internal::TrailingNumber(path.stem().string()).value_or(0);
  char prefix[32];
  std::snprintf(prefix, sizeof prefix, "X%03ld", number);
  if (!path.parent_path().empty()) fs::create_directories(path.parent_path());
  const fs::path tmp = TempPathFor(path);
  try {
    {
      const auto mat = internal::MatFile::Create(tmp);
      for (const auto& c : r.channels) {
        std::size_t dims[2] = {c.samples.size(), 1};
        const std::string name = std::string(prefix) + "_" + c.name + "_time";
        internal::MatVarPtr var(Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                                              const_cast<double*>(c.samples.data()),
                                              MAT_F_DONT_COPY_DATA));
        if (!var)
          throw IoError("cannot create variable '" + name + "' for '" + path.string() + "'");
        mat.Write(var.get());
      }
      double rpm = r.condition.shaft_speed_hz * 60.0;
      std::size_t dims[2] = {1, 1};
      const std::string name = std::string(prefix) + "RPM";
      internal::MatVarPtr var(Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &rpm,
                                            MAT_F_DONT_COPY_DATA));
      if (!var) throw IoError("cannot create variable '" + name + "' for '" + path.string() + "'");
      mat.Write(var.get());
    }  // Closes the file before the rename.
    CommitTempFile(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace

void WriteRecording(const fs::path& path, const Recording& recording, Format format) {
  CheckShape(recording, path, FormatName(format));
  switch (format) {
    case Format::kXjtu:
      return WriteXjtu(path, recording);
    case Format::kFemto:
      return WriteFemto(path, recording);
    case Format::kIms:
      return WriteIms(path, recording);
    case Format::kCwru:
      return WriteCwru(path, recording);
    case Format::kPaderborn:
      throw ConfigError(
          "WriteRecording: format paderborn is not supported; use xjtu, femto, ims or cwru");
  }
  BT_DEMAND(false);
}

}  // namespace bt::ingest
