#include "ingest/internal/mat_file.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>

#include <zlib.h>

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

// ---------------------------------------------------------------------------------------------
// Structural pre-check of the MAT v5 element tree, before matio sees the file.
//
// matio sizes its allocations from the dimensions a file declares (a struct array's
// nelems x nfields, a numeric array's nelems x element size) before it knows whether the file
// holds that much, so a corrupt or hostile header makes it ask for gigabytes or exabytes
// (found by fuzz/fuzz_cwru_mat and fuzz_paderborn_mat). Here every miMATRIX is walked and
// its declared element count is compared with the bytes that are really there; compressed
// variables are inflated first, up to kMaxInflatedBytes.

constexpr std::uint32_t kMiInt32 = 5, kMiUint32 = 6, kMiMatrix = 14, kMiCompressed = 15;
constexpr int kMaxNesting = 32;
/// A compressed variable may not inflate to more than this (1 GiB; the largest real file,
/// Paderborn, inflates to ~7 MB).
constexpr std::size_t kMaxInflatedBytes = std::size_t{1} << 30;

std::size_t MiTypeSize(std::uint32_t type) {
  switch (type) {
    case 1:
    case 2:
    case 16:
      return 1;  // miINT8, miUINT8, miUTF8
    case 3:
    case 4:
    case 17:
      return 2;  // miINT16, miUINT16, miUTF16
    case 5:
    case 6:
    case 7:
    case 18:
      return 4;  // miINT32, miUINT32, miSINGLE, miUTF32
    case 9:
    case 12:
    case 13:
      return 8;  // miDOUBLE, miINT64, miUINT64
    default:
      return 0;
  }
}

struct MatElement {
  std::uint32_t type = 0;
  std::uint64_t nbytes = 0;
  const unsigned char* data = nullptr;
};

std::uint64_t LeftOf(const unsigned char* p, const unsigned char* end) {
  return static_cast<std::uint64_t>(end - p);
}

class MatTreeCheck {
 public:
  explicit MatTreeCheck(const std::filesystem::path& file) : file_(file) {}

  // Checks one top-level element (tag included) held in [p, end).
  void TopLevel(const unsigned char* p, const unsigned char* end, int element) {
    MatElement e;
    const std::string where = "data element " + std::to_string(element);
    if (!Next(&p, end, &e)) Fail(where, "has a tag that does not fit the file");
    if (e.type == kMiCompressed) {
      const std::string inflated = Inflate(e, where);
      const auto* q = reinterpret_cast<const unsigned char*>(inflated.data());
      MatElement inner;
      if (!Next(&q, q + inflated.size(), &inner)) Fail(where, "inflates to a truncated element");
      if (inner.type == kMiMatrix) Matrix(inner, "", 0);
    } else if (e.type == kMiMatrix) {
      Matrix(e, "", 0);
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& where, const std::string& what) const {
    throw DataError(Quote(file_) + ": " + where + " " + what);
  }

  // Reads the tag at *p (normal or small-element form); false if it does not fit in [*p, end).
  static bool Next(const unsigned char** p, const unsigned char* end, MatElement* e) {
    if (end - *p < 8) return false;
    const std::uint32_t w0 = Le32(*p);
    std::uint64_t total;
    if ((w0 >> 16) != 0) {  // Small data element: type and size share the first word.
      e->type = w0 & 0xFFFF;
      e->nbytes = w0 >> 16;
      e->data = *p + 4;
      if (e->nbytes > 4) return false;
      total = 8;
    } else {
      e->type = w0;
      e->nbytes = Le32(*p + 4);
      e->data = *p + 8;
      if (e->nbytes > static_cast<std::uint64_t>(end - e->data)) return false;
      total = 8 + e->nbytes;
      if (e->type != kMiCompressed) total = (total + 7) / 8 * 8;
    }
    *p += std::min<std::uint64_t>(total, static_cast<std::uint64_t>(end - *p));
    return true;
  }

  std::string Inflate(const MatElement& e, const std::string& where) const {
    z_stream z{};
    if (inflateInit(&z) != Z_OK) Fail(where, "cannot be decompressed (zlib init failed)");
    z.next_in = const_cast<Bytef*>(e.data);
    z.avail_in =
        static_cast<uInt>(std::min<std::uint64_t>(e.nbytes, std::numeric_limits<uInt>::max()));
    std::string out;
    int rc = Z_OK;
    while (rc == Z_OK) {
      if (out.size() >= kMaxInflatedBytes) {
        inflateEnd(&z);
        Fail(where, "inflates to more than " + std::to_string(kMaxInflatedBytes) + " bytes");
      }
      const std::size_t old = out.size();
      out.resize(std::min(kMaxInflatedBytes, std::max<std::size_t>(4096, old * 2)));
      z.next_out = reinterpret_cast<Bytef*>(out.data() + old);
      z.avail_out = static_cast<uInt>(out.size() - old);
      rc = inflate(&z, Z_NO_FLUSH);
      out.resize(out.size() - z.avail_out);
      if (rc == Z_BUF_ERROR) break;  // No progress: the stream ended early (truncated).
    }
    inflateEnd(&z);
    if (rc != Z_STREAM_END && rc != Z_BUF_ERROR)
      Fail(where,
           "holds corrupt compressed data (zlib: " + std::string(z.msg ? z.msg : "error") + ")");
    return out;
  }

  // A miMATRIX whose content is e.data[0, e.nbytes); `name` is its path for messages.
  void Matrix(const MatElement& e, const std::string& path, int depth) {
    if (depth > kMaxNesting) Fail("variable '" + path + "'", "is nested more than 32 levels deep");
    if (e.nbytes == 0) return;  // An empty matrix (e.g. an empty cell element).
    const unsigned char* p = e.data;
    const unsigned char* const end = e.data + e.nbytes;
    const std::string where_top = path.empty() ? "a variable" : "variable '" + path + "'";
    MatElement flags, dims, name;
    if (!Next(&p, end, &flags) || flags.type != kMiUint32 || flags.nbytes != 8)
      Fail(where_top, "has no array flags");
    const unsigned mx_class = flags.data[0];
    const bool complex = (flags.data[1] & 0x08) != 0;
    if (!Next(&p, end, &dims) || dims.type != kMiInt32 || dims.nbytes < 8 || dims.nbytes % 4 != 0)
      Fail(where_top, "has no valid dimensions");
    if (!Next(&p, end, &name)) Fail(where_top, "has no name");
    std::string var = path;
    if (var.empty()) {
      var.assign(reinterpret_cast<const char*>(name.data), name.nbytes);
      var = var.substr(0, var.find('\0'));
    }
    const std::string where = "variable '" + var + "'";
    if (mx_class == 5) {
      // Sparse: dims are the logical size, not storage. matio sizes ir/data from nzmax (the
      // second word of the flags); every sub-element must also fit its parent.
      const std::uint32_t nzmax = Le32(flags.data + 4);
      if (nzmax > LeftOf(p, end) / 4)
        Fail(where, "declares nzmax = " + std::to_string(nzmax) + " but holds only " +
                        std::to_string(LeftOf(p, end)) + " bytes");
      for (MatElement part; p < end;)
        if (!Next(&p, end, &part)) Fail(where, "has a sub-element that does not fit the variable");
      return;
    }
    // Element count, refusing negative dimensions and overflow.
    std::uint64_t nelems = 1;
    std::string shape;
    for (std::uint64_t i = 0; i < dims.nbytes / 4; ++i) {
      const auto d = static_cast<std::int32_t>(Le32(dims.data + 4 * i));
      shape += (i ? "x" : "") + std::to_string(d);
      if (d < 0) Fail(where, "has a negative dimension (" + shape + ")");
      if (d != 0 && nelems > (std::uint64_t{1} << 62) / static_cast<std::uint64_t>(d))
        Fail(where, "declares an absurd size (" + shape + "...)");
      nelems *= static_cast<std::uint64_t>(d);
    }
    const auto left = [&] { return static_cast<std::uint64_t>(end - p); };
    auto too_big = [&](const std::string& what) {
      Fail(where, "declares " + shape + " = " + std::to_string(nelems) +
                      " elements but holds only " + what + " (corrupt header or truncated file)");
    };
    if (mx_class == 4 || (mx_class >= 6 && mx_class <= 15)) {  // char and numeric
      for (int part = 0; part < (complex ? 2 : 1); ++part) {
        if (nelems == 0 && p == end) return;  // An empty array may omit its data elements.
        MatElement data;
        // Even an empty array's data element must fit: matio reads what the tag declares.
        if (!Next(&p, end, &data)) Fail(where, "has a data element that does not fit the variable");
        const std::size_t size = MiTypeSize(data.type);
        if (size == 0) Fail(where, "has data of unknown MAT type " + std::to_string(data.type));
        if (nelems > data.nbytes / size) too_big(std::to_string(data.nbytes) + " bytes of data");
      }
      return;
    }
    // matio reads a function handle (class 16) like a cell: an array of nelems pointers, then
    // each element (fuzz_cwru_mat: a 2^30-element handle made it malloc 8 GiB). Opaque objects
    // (17) and the empty class (0) it skips; any other class is not a MATLAB class.
    const bool cell_like = mx_class == 1 || mx_class == 16;
    if (mx_class == 0 || mx_class == 17) return;
    if (!cell_like && mx_class != 2 && mx_class != 3)
      Fail(where, "has unknown MATLAB array class " + std::to_string(mx_class));
    std::vector<std::string> fields;
    if (mx_class == 3) {  // Object: class name first.
      MatElement class_name;
      if (!Next(&p, end, &class_name)) Fail(where, "has no class name");
    }
    if (!cell_like) {
      MatElement len_el, names_el;
      if (!Next(&p, end, &len_el) || len_el.type != kMiInt32 || len_el.nbytes != 4)
        Fail(where, "has no field name length");
      const std::uint32_t len = Le32(len_el.data);
      if (!Next(&p, end, &names_el)) Fail(where, "has no field names");
      const std::uint64_t nfields = len == 0 ? 0 : names_el.nbytes / len;
      if (nelems == 0 || nfields == 0) return;
      if (nfields > left() / 8) too_big(std::to_string(left()) + " bytes for its fields");
      for (std::uint64_t f = 0; f < nfields; ++f) {
        std::string n(reinterpret_cast<const char*>(names_el.data + f * len), len);
        fields.push_back(n.substr(0, n.find('\0')));
      }
    }
    const std::uint64_t per = cell_like ? 1 : fields.size();
    if (nelems > left() / 8 / per)
      too_big(std::to_string(left()) + " bytes for its " + (cell_like ? "cells" : "fields"));
    for (std::uint64_t i = 0; i < nelems; ++i) {
      for (std::uint64_t f = 0; f < per; ++f) {
        const std::string child = var + (nelems > 1 ? "(" + std::to_string(i + 1) + ")" : "") +
                                  (cell_like ? "{" + std::to_string(i + 1) + "}" : "." + fields[f]);
        MatElement c;
        if (!Next(&p, end, &c) || c.type != kMiMatrix)
          Fail("variable '" + child + "'", "is missing or truncated");
        Matrix(c, child, depth + 1);
      }
    }
  }

  const std::filesystem::path& file_;
};

// Checks the 128-byte header and walks the top-level data elements, so that a truncated file
// is reported as such (matio would read a short array or fail with an unrelated message), and
// checks each variable's tree with MatTreeCheck.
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
    throw DataError(Quote(file) +
                    " is a MATLAB v7.3 (HDF5) file, which this build cannot read; "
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
    if (type == kMiCompressed || type == kMiMatrix) {
      // Bounded by the file size, which the check above has just established.
      std::string bytes(static_cast<std::size_t>(8 + nbytes), '\0');
      in.seekg(static_cast<std::streamoff>(offset));
      in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
      MatTreeCheck(file).TopLevel(b, b + bytes.size(), element);
    }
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
    case MAT_C_EMPTY:
      return "empty";
    case MAT_C_CELL:
      return "cell";
    case MAT_C_STRUCT:
      return "struct";
    case MAT_C_OBJECT:
      return "object";
    case MAT_C_CHAR:
      return "char";
    case MAT_C_SPARSE:
      return "sparse";
    case MAT_C_DOUBLE:
      return "double";
    case MAT_C_SINGLE:
      return "single";
    case MAT_C_INT8:
      return "int8";
    case MAT_C_UINT8:
      return "uint8";
    case MAT_C_INT16:
      return "int16";
    case MAT_C_UINT16:
      return "uint16";
    case MAT_C_INT32:
      return "int32";
    case MAT_C_UINT32:
      return "uint32";
    case MAT_C_INT64:
      return "int64";
    case MAT_C_UINT64:
      return "uint64";
    default:
      return "unknown";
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
  mat_t* mat =
      Mat_CreateVer(file.c_str(), "MATLAB 5.0 MAT-file, written by bearingtwin", MAT_FT_MAT5);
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
    throw DataError(where + " has " + std::to_string(n) +
                    " samples, more than ReadOptions::max_rows = " + std::to_string(max_rows));
  if (var->data == nullptr) throw DataError(where + " has no data (truncated file?)");
  std::vector<double> out;
  switch (var->class_type) {
    case MAT_C_DOUBLE:
      Convert<double>(var->data, n, &out);
      break;
    case MAT_C_SINGLE:
      Convert<float>(var->data, n, &out);
      break;
    case MAT_C_INT8:
      Convert<std::int8_t>(var->data, n, &out);
      break;
    case MAT_C_UINT8:
      Convert<std::uint8_t>(var->data, n, &out);
      break;
    case MAT_C_INT16:
      Convert<std::int16_t>(var->data, n, &out);
      break;
    case MAT_C_UINT16:
      Convert<std::uint16_t>(var->data, n, &out);
      break;
    case MAT_C_INT32:
      Convert<std::int32_t>(var->data, n, &out);
      break;
    case MAT_C_UINT32:
      Convert<std::uint32_t>(var->data, n, &out);
      break;
    case MAT_C_INT64:
      Convert<std::int64_t>(var->data, n, &out);
      break;
    case MAT_C_UINT64:
      Convert<std::uint64_t>(var->data, n, &out);
      break;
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

std::string ToString(const matvar_t* var, const std::filesystem::path& file,
                     const std::string& what) {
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
