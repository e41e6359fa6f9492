// The one matio adapter behind the CWRU and Paderborn readers and the CWRU writer.
//
// matio handles are owned by unique_ptrs with custom deleters; every failure becomes a
// DataError naming the file and the variable. matio is built without HDF5 here, and MATLAB
// v7.3 files are HDF5, so they are recognised from their header and rejected with a clear
// message instead of matio's generic failure.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <matio.h>

namespace bt::ingest::internal {

struct MatVarDeleter {
  void operator()(matvar_t* v) const {
    if (v) Mat_VarFree(v);
  }
};
using MatVarPtr = std::unique_ptr<matvar_t, MatVarDeleter>;

class MatFile {
 public:
  /// Opens a MATLAB v5 file for reading. DataError for a missing, v4, v7.3/HDF5, non-MAT or
  /// truncated file.
  static MatFile OpenRead(const std::filesystem::path& file);
  /// Creates a MATLAB v5 file (for writers; the caller renames it into place).
  static MatFile Create(const std::filesystem::path& file);

  /// Names of the top-level variables, in file order.
  const std::vector<std::string>& variable_names() const { return names_; }
  bool Has(const std::string& name) const;
  /// Reads one variable fully. DataError naming it if absent or unreadable.
  MatVarPtr Read(const std::string& name) const;
  /// Writes a variable (uncompressed). IoError on failure.
  void Write(matvar_t* var) const;
  const std::filesystem::path& path() const { return path_; }

 private:
  struct MatCloser {
    void operator()(mat_t* m) const {
      if (m) Mat_Close(m);
    }
  };
  MatFile(std::filesystem::path path, mat_t* mat) : path_(std::move(path)), mat_(mat) {}

  std::filesystem::path path_;
  std::unique_ptr<mat_t, MatCloser> mat_;
  std::vector<std::string> names_;
};

/// The samples of a real numeric vector variable (n×1 or 1×n; double, single or integer) as
/// doubles. DataError naming `file` and `what` (the variable path, e.g. "X105_DE_time" or
/// "N15.Y(7).Data") for another class, complex data, a matrix, an empty array, more than
/// max_rows samples or a NaN/Inf sample.
std::vector<double> ToDoubleVector(const matvar_t* var, const std::filesystem::path& file,
                                   const std::string& what, std::size_t max_rows);
/// A real numeric scalar (1×1). DataError as above.
double ToScalar(const matvar_t* var, const std::filesystem::path& file, const std::string& what);
/// A char array as a string. DataError naming the variable if it is not a char array.
std::string ToString(const matvar_t* var, const std::filesystem::path& file,
                     const std::string& what);
/// "double", "struct", ... for messages.
const char* MatClassName(const matvar_t* var);
/// "3x1" for messages.
std::string MatDims(const matvar_t* var);

}  // namespace bt::ingest::internal
