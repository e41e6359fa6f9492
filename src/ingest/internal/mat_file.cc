#include "ingest/internal/mat_file.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <mutex>

#include "common/error.h"

namespace bt::ingest::internal {
namespace {

std::string Quote(const std::filesystem::path& file) { return "'" + file.string() + "'"; }

// matio reports details through a log callback; keep the last message of this thread so that
// our DataError can quote it, and keep it off stderr.
thread_local std::string g_last_matio_message;

void LogToLastMessage(int /*level*/, char* message) {
  g_last_matio_message = message ? message : "";
}

void InstallMatioLog() {
  static std::once_flag once;
  std::call_once(once, [] { Mat_LogInitFunc("bearingtwin", &LogToLastMessage); });
}

std::string MatioDetail() {
  std::string m = g_last_matio_message;
  g_last_matio_message.clear();
  return m.empty() ? "" : " (matio: " + m + ")";
}

std::uint32_t Le32(const unsigned char* b) {
  return b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

// Checks the 128-byte header and walks the top-level data elements, so that a truncated file
// is reported as such (matio would read a short array or fail with an unrelated message).
void CheckHeaderAndLength(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DataError("cannot open " + Quote(file) + ": " + std::strerror(errno));
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw DataError("cannot stat " + Quote(file) + ": " + ec.message());
  if (size == 0) throw DataError(Quote(file) + " is empty (0 bytes)");
  unsigned char head[128] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  const std::size_t got = static_cast<std::size_t>(in.gcount());
  const std::string text(reinterpret_cast<const char*>(head), got);
  if (text.rfind("\x89HDF\r\n\x1a\n", 0) == 0 || text.find("MATLAB 7.3") != std::string::npos ||
      (got == 128 && head[124] == 0x00 && head[125] == 0x02))
    throw DataError(Quote(file) + " is a MATLAB v7.3 (HDF5) file, which this build cannot read; "
                    "re-save it in MATLAB with save(..., '-v7') or convert it with "
                    "scipy/h5py");
  if (got < 128 || text.rfind("MATLAB", 0) != 0)
    throw DataError(Quote(file) + " is not a MATLAB v5 .mat file (no 'MATLAB 5.0 MAT-file' header" +
                    (got < 128 ? std::string(", and shorter than the 128-byte header") : "") + ")");
  if (!(head[126] == 'I' && head[127] == 'M')) return;  // Big-endian: leave the walk to matio.
  std::uint64_t offset = 128;
  int element = 0;
  while (offset < size) {
    unsigned char tag[8];
    in.seekg(static_cast<std::streamoff>(offset));
    in.read(reinterpret_cast<char*>(tag), 8);
    ++element;
    if (in.gcount() < 8)
      throw DataError(Quote(file) + " is truncated: data element " + std::to_string(element) +
                      " at byte " + std::to_string(offset) + " has an incomplete tag");
    const std::uint32_t type = Le32(tag);
    const std::uint64_t nbytes = Le32(tag + 4);
    std::uint64_t next = offset + 8 + nbytes;
    if (type != 15) next = (next + 7) / 8 * 8;  // Uncompressed elements are 8-byte aligned.
    if (offset + 8 + nbytes > size)
      throw DataError(Quote(file) + " is truncated: data element " + std::to_string(element) +
                      " at byte " + std::to_string(offset) + " declares " + std::to_string(nbytes) +
                      " bytes but the file ends at byte " + std::to_string(size));
    offset = next;
  }
}

template <typename T>
void Convert(const void* data, std::size_t n, std::vector<double>* out) {
  const T* p = static_cast<const T*>(data);
  out->resize(n);
  for (std::size_t i = 0; i < n; ++i) (*out)[i] = static_cast<double>(p[i]);
}

std::size_t NumElements(const matvar_t* var) {
  std::size_t n = 1;
  for (int i = 0; i < var->rank; ++i) n *= var->dims[i];
  return var->rank > 0 ? n : 0;
}

}  // namespace

const char* MatClassName(const matvar_t* var) {
  switch (var->class_type) {
    case MAT_C_EMPTY: return "empty";
    case MAT_C_CELL: return "cell";
    case MAT_C_STRUCT: return "struct";
    case MAT_C_OBJECT: return "object";
    case MAT_C_CHAR: return "char";
    case MAT_C_SPARSE: return "sparse";
    case MAT_C_DOUBLE: return "double";
    case MAT_C_SINGLE: return "single";
    case MAT_C_INT8: return "int8";
    case MAT_C_UINT8: return "uint8";
    case MAT_C_INT16: return "int16";
    case MAT_C_UINT16: return "uint16";
    case MAT_C_INT32: return "int32";
    case MAT_C_UINT32: return "uint32";
    case MAT_C_INT64: return "int64";
    case MAT_C_UINT64: return "uint64";
    default: return "unknown";
  }
}

std::string MatDims(const matvar_t* var) {
  std::string s;
  for (int i = 0; i < var->rank; ++i) s += (i ? "x" : "") + std::to_string(var->dims[i]);
  return s.empty() ? "0x0" : s;
}

MatFile MatFile::OpenRead(const std::filesystem::path& file) {
  InstallMatioLog();
  if (!std::filesystem::exists(file)) throw DataError(Quote(file) + " does not exist");
  CheckHeaderAndLength(file);
  mat_t* mat = Mat_Open(file.c_str(), MAT_ACC_RDONLY);
  if (mat == nullptr) throw DataError("matio cannot open " + Quote(file) + MatioDetail());
  MatFile result(file, mat);
  if (Mat_GetVersion(mat) != MAT_FT_MAT5)
    throw DataError(Quote(file) + " is not a MATLAB v5 file (only v5/v7 files are supported)");
  while (true) {
    MatVarPtr info(Mat_VarReadNextInfo(mat));
    if (!info) break;
    result.names_.emplace_back(info->name ? info->name : "");
  }
  if (result.names_.empty())
    throw DataError(Quote(file) + " holds no readable variables" + MatioDetail());
  return result;
}

MatFile MatFile::Create(const std::filesystem::path& file) {
  InstallMatioLog();
  mat_t* mat = Mat_CreateVer(file.c_str(), "MATLAB 5.0 MAT-file, written by bearingtwin", MAT_FT_MAT5);
  if (mat == nullptr) throw IoError("cannot create " + Quote(file) + MatioDetail());
  return MatFile(file, mat);
}

bool MatFile::Has(const std::string& name) const {
  for (const auto& n : names_)
    if (n == name) return true;
  return false;
}

MatVarPtr MatFile::Read(const std::string& name) const {
  if (!Has(name)) {
    std::string have;
    for (const auto& n : names_) have += (have.empty() ? "" : ", ") + n;
    throw DataError(Quote(path_) + ": no variable '" + name + "' (variables: " + have + ")");
  }
  MatVarPtr var(Mat_VarRead(mat_.get(), name.c_str()));
  if (!var) throw DataError(Quote(path_) + ": cannot read variable '" + name + "'" + MatioDetail());
  return var;
}

void MatFile::Write(matvar_t* var) const {
  if (Mat_VarWrite(mat_.get(), var, MAT_COMPRESSION_NONE) != 0)
    throw IoError("cannot write variable '" + std::string(var->name ? var->name : "") + "' to " +
                  Quote(path_) + MatioDetail());
}

std::vector<double> ToDoubleVector(const matvar_t* var, const std::filesystem::path& file,
                                   const std::string& what, std::size_t max_rows) {
  const std::string where = Quote(file) + ": variable '" + what + "'";
  if (var == nullptr) throw DataError(where + " is missing");
  if (var->isComplex) throw DataError(where + " is complex; expected real samples");
  if (var->isLogical) throw DataError(where + " is logical; expected numeric samples");
  const std::size_t n = NumElements(var);
  if (var->rank != 2 || (var->dims[0] != 1 && var->dims[1] != 1))
    throw DataError(where + " has shape " + MatDims(var) + "; expected a vector (n x 1)");
  if (n == 0) throw DataError(where + " is empty (" + MatDims(var) + ")");
  if (n > max_rows)
    throw DataError(where + " has " + std::to_string(n) + " samples, more than ReadOptions::max_rows = " +
                    std::to_string(max_rows));
  if (var->data == nullptr) throw DataError(where + " has no data (truncated file?)");
  std::vector<double> out;
  switch (var->class_type) {
    case MAT_C_DOUBLE: Convert<double>(var->data, n, &out); break;
    case MAT_C_SINGLE: Convert<float>(var->data, n, &out); break;
    case MAT_C_INT8: Convert<std::int8_t>(var->data, n, &out); break;
    case MAT_C_UINT8: Convert<std::uint8_t>(var->data, n, &out); break;
    case MAT_C_INT16: Convert<std::int16_t>(var->data, n, &out); break;
    case MAT_C_UINT16: Convert<std::uint16_t>(var->data, n, &out); break;
    case MAT_C_INT32: Convert<std::int32_t>(var->data, n, &out); break;
    case MAT_C_UINT32: Convert<std::uint32_t>(var->data, n, &out); break;
    case MAT_C_INT64: Convert<std::int64_t>(var->data, n, &out); break;
    case MAT_C_UINT64: Convert<std::uint64_t>(var->data, n, &out); break;
    default:
      throw DataError(where + " is of class " + MatClassName(var) + "; expected numeric samples");
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(out[i]))
      throw DataError(where + " element " + std::to_string(i + 1) + " is not finite (NaN or Inf)");
  return out;
}

double ToScalar(const matvar_t* var, const std::filesystem::path& file, const std::string& what) {
  if (var != nullptr && NumElements(var) != 1)
    throw DataError(Quote(file) + ": variable '" + what + "' has shape " + MatDims(var) +
                    "; expected a scalar (1x1)");
  return ToDoubleVector(var, file, what, 1).front();
}

std::string ToString(const matvar_t* var, const std::filesystem::path& file, const std::string& what) {
  const std::string where = Quote(file) + ": variable '" + what + "'";
  if (var == nullptr) throw DataError(where + " is missing");
  if (var->class_type != MAT_C_CHAR)
    throw DataError(where + " is of class " + std::string(MatClassName(var)) + "; expected char");
  const std::size_t n = NumElements(var);
  if (n == 0 || var->data == nullptr) return "";
  if (var->data_size == 1 || var->data_type == MAT_T_UINT8 || var->data_type == MAT_T_UTF8 ||
      var->data_type == MAT_T_INT8)
    return std::string(static_cast<const char*>(var->data), n);
  std::string s;  // UTF-16 code units: keep ASCII, replace the rest.
  const auto* u = static_cast<const std::uint16_t*>(var->data);
  for (std::size_t i = 0; i < n; ++i) s += u[i] < 128 ? static_cast<char>(u[i]) : '?';
  return s;
}

}  // namespace bt::ingest::internal
