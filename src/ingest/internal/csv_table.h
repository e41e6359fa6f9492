// The one CSV adapter behind the XJTU, FEMTO and IMS readers.
//
// Speed matters (a full XJTU run is ~6 GB of text), so the whole file is parsed from one buffer
// with std::from_chars and no per-value allocation. Errors name the file, the 1-based line and
// the 1-based field.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace bt::ingest::internal {

struct CsvSpec {
  /// Accepted separators; the first one found on the first data line is used for the file.
  /// Ignored when `whitespace` is set.
  std::string separators = ",";
  bool whitespace = false;                   ///< Fields separated by runs of blanks and tabs (IMS).
  bool header = false;                       ///< The first line names the columns.
  std::vector<std::size_t> allowed_columns;  ///< Empty = any count, fixed by the first row.
  std::size_t max_rows = 50'000'000;
};

struct CsvTable {
  std::vector<std::string> header;           ///< Empty unless CsvSpec::header.
  std::vector<std::vector<double>> columns;  ///< columns[c][row].
  char separator = ',';
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};

/// Parses `text` (the whole file; a UTF-8 BOM is skipped; LF or CRLF). DataError naming `file`
/// and the line for: no data rows, non-numeric cells, NaN/Inf, wrong column counts, blank lines
/// inside the data, more than max_rows rows.
CsvTable ParseCsv(std::string_view text, const std::filesystem::path& file, const CsvSpec& spec);

/// Splits one line into fields (for headers and first-line sniffing).
std::vector<std::string_view> SplitFields(std::string_view line, char separator);

}  // namespace bt::ingest::internal
