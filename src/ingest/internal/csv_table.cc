#include "ingest/internal/csv_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "common/error.h"
#include "ingest/internal/text_file.h"

namespace bt::ingest::internal {
namespace {

[[noreturn]] void Fail(const std::filesystem::path& file, std::size_t line, std::size_t field,
                       const std::string& what) {
  // Line 0 means the whole file (a limit on its size), not a line of it.
  std::string where = "'" + file.string() + "'";
  if (line > 0) where += " line " + std::to_string(line);
  if (field > 0) where += ", column " + std::to_string(field);
  throw DataError(where + ": " + what);
}

std::string Printable(std::string_view cell) {
  std::string out;
  for (char c : cell.substr(0, 40)) out += (static_cast<unsigned char>(c) < 0x20) ? '?' : c;
  if (cell.size() > 40) out += "...";
  return out;
}

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

// No row of a supported format comes near this (XJTU ~40 bytes, IMS ~100, a header ~60); a
// longer line is not a table row. Splitting such a line into fields would allocate 16 bytes per
// separator (a 1 GB line of commas asks for 16 GB), so it is refused first.
constexpr std::size_t kMaxLineBytes = std::size_t{1} << 16;

// Clinger's fast path, the one that fast_float (behind std::from_chars) also takes first: a
// decimal whose digits form an integer m <= 2^53 and whose power of ten e has |e| <= 22 is
// m·10^e (or m/10^-e) in one correctly rounded IEEE operation on two exact doubles, so the result
// equals std::from_chars' bit for bit. Most cells of the supported formats take this path and
// skip from_chars' general machinery. Anything else (more digits, inf/nan, a bare sign, a
// dangling exponent) returns nullptr and goes the from_chars way.
[[gnu::always_inline]] inline const char* ParseSimpleDecimal(const char* p, const char* end,
                                                             double* value) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                      1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  constexpr std::uint64_t kMaxExactMantissa = std::uint64_t{1} << 53;
  bool negative = false;
  if (p < end && (*p == '-' || *p == '+')) {
    negative = *p == '-';
    ++p;
  }
  std::uint64_t m = 0;
  int significant = 0;  // Digits of m after its leading zeros; 19 always fit in 64 bits.
  int exp10 = 0;
  bool any_digit = false;
  auto take = [&](char c) {
    m = m * 10 + static_cast<unsigned>(c - '0');
    if (m != 0) ++significant;
    any_digit = true;
    return significant <= 19;
  };
  for (; p < end && static_cast<unsigned>(*p - '0') < 10; ++p) {
    if (!take(*p)) return nullptr;
  }
  if (p < end && *p == '.') {
    for (++p; p < end && static_cast<unsigned>(*p - '0') < 10; ++p) {
      if (!take(*p)) return nullptr;
      --exp10;
    }
  }
  if (!any_digit) return nullptr;
  if (p < end && (*p == 'e' || *p == 'E')) {
    const char* q = p + 1;
    bool exp_negative = false;
    if (q < end && (*q == '-' || *q == '+')) {
      exp_negative = *q == '-';
      ++q;
    }
    int e = 0, exp_digits = 0;
    for (; q < end && static_cast<unsigned>(*q - '0') < 10; ++q) {
      if (++exp_digits > 4) return nullptr;
      e = e * 10 + (*q - '0');
    }
    if (exp_digits == 0) return nullptr;
    exp10 += exp_negative ? -e : e;
    p = q;
  }
  double v = 0.0;
  if (m != 0) {
    if (m > kMaxExactMantissa || exp10 < -22 || exp10 > 22) return nullptr;
    v = static_cast<double>(m);
    v = exp10 < 0 ? v / kPow10[-exp10] : v * kPow10[exp10];
  }
  *value = negative ? -v : v;
  return p;
}

// Cursor over one line; `sep` == 0 means whitespace-separated.
struct LineParser {
  const char* p;
  const char* end;
  char sep;

  void SkipBlanks() {
    while (p < end && IsBlank(*p) && *p != sep) ++p;
  }
  // Parses one cell; on failure returns false with `cell` set to the offending text.
  [[gnu::always_inline]] bool Next(double* value, std::string_view* cell) {
    SkipBlanks();
    const char* start = p;
    // Fast path: a simple decimal followed by the end of its cell.
    if (const char* after = ParseSimpleDecimal(p, end, value)) {
      const char* q = after;
      if (sep != 0) {
        while (q < end && IsBlank(*q) && *q != sep) ++q;
      }
      if (q == end || (sep != 0 ? *q == sep : IsBlank(*q))) {
        *cell = std::string_view(start, after - start);
        p = q;
        return true;
      }
    }
    const char* cell_end = p;
    while (cell_end < end && (sep != 0 ? *cell_end != sep : !IsBlank(*cell_end))) ++cell_end;
    const char* trimmed = cell_end;
    while (trimmed > start && IsBlank(trimmed[-1])) --trimmed;
    p = cell_end;
    *cell = std::string_view(start, trimmed - start);
    const char* q = start;
    if (q < trimmed && *q == '+') ++q;  // from_chars does not take a leading '+'.
    if (q == trimmed) return false;
    const auto [ptr, ec] = std::from_chars(q, trimmed, *value);
    if (ptr != trimmed) return false;
    if (ec == std::errc::result_out_of_range) {
      *value = HUGE_VAL;  // Overflow; reported as not finite by the caller.
      return true;
    }
    return ec == std::errc();
  }
  // After a cell: true if another field follows (consumes the separator).
  bool MoreFields() {
    if (sep == 0) {
      SkipBlanks();
      return p < end;
    }
    if (p < end && *p == sep) {
      ++p;
      return true;
    }
    return false;
  }
};

char PickSeparator(std::string_view line, const CsvSpec& spec) {
  if (spec.whitespace) return 0;
  for (char c : spec.separators)
    if (line.find(c) != std::string_view::npos) return c;
  return spec.separators.empty() ? ',' : spec.separators.front();
}

std::string AllowedText(const std::vector<std::size_t>& allowed) {
  std::string s;
  for (std::size_t i = 0; i < allowed.size(); ++i)
    s += (i == 0 ? "" : (i + 1 == allowed.size() ? " or " : ", ")) + std::to_string(allowed[i]);
  return s;
}

}  // namespace

std::vector<std::string_view> SplitFields(std::string_view line, char separator) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = line.find(separator, start);
    fields.push_back(line.substr(start, pos == std::string_view::npos ? pos : pos - start));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  return fields;
}

CsvTable ParseCsv(std::string_view text, const std::filesystem::path& file, const CsvSpec& spec) {
  text = StripBom(text);
  CsvTable table;
  const char* p = text.data();
  const char* const end = text.data() + text.size();
  std::size_t line_no = 0;

  auto next_line = [&](std::string_view* line) -> bool {
    if (p >= end) return false;
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', end - p));
    const char* line_end = nl ? nl : end;
    *line = std::string_view(p, line_end - p);
    if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
    p = nl ? nl + 1 : end;
    ++line_no;
    if (line->size() > kMaxLineBytes)
      Fail(file, line_no, 0,
           "line is " + std::to_string(line->size()) + " bytes long, more than the " +
               std::to_string(kMaxLineBytes) + " bytes a row can have; is this a table?");
    return true;
  };
  auto rest_is_blank = [&]() {
    return std::all_of(p, end, [](char c) { return c == '\r' || c == '\n' || IsBlank(c); });
  };

  std::string_view line;
  if (spec.header) {
    if (!next_line(&line) || line.empty())
      Fail(file, 1, 0, "expected a header line, found an empty line");
  }
  // Every line is at most one row: counting them bounds the size before any allocation.
  const std::size_t max_lines = static_cast<std::size_t>(std::count(p, end, '\n')) + 1;
  const std::size_t first_data_line = line_no + 1;

  std::string_view first;
  const char* data_start = p;
  if (!next_line(&first) ||
      (first.find_first_not_of(" \t") == std::string_view::npos && rest_is_blank()))
    Fail(file, first_data_line, 0,
         spec.header ? "header only: the file has no data rows" : "the file has no data rows");
  p = data_start;
  --line_no;
  table.separator = PickSeparator(first, spec);
  if (spec.header) {
    // Split the header with the data's separator; the header itself decides only if no data.
    std::string_view header_line = StripBom(text);
    header_line = header_line.substr(0, header_line.find('\n'));
    if (!header_line.empty() && header_line.back() == '\r') header_line.remove_suffix(1);
    const char hsep = table.separator == 0 ? '\t' : table.separator;
    for (auto f : SplitFields(header_line, hsep)) table.header.emplace_back(f);
  }

  std::size_t ncols = 0;  // From the first data row.
  if (table.separator != 0) {
    ncols = SplitFields(first, table.separator).size();
  } else {
    LineParser lp{first.data(), first.data() + first.size(), 0};
    double v;
    std::string_view cell;
    do {
      lp.Next(&v, &cell);
      ++ncols;
    } while (lp.MoreFields());
  }
  if (!spec.allowed_columns.empty() &&
      std::find(spec.allowed_columns.begin(), spec.allowed_columns.end(), ncols) ==
          spec.allowed_columns.end()) {
    Fail(file, first_data_line, 0,
         "found " + std::to_string(ncols) + " columns, expected " +
             AllowedText(spec.allowed_columns));
  }
  if (max_lines > spec.max_rows + 1) {
    // Tolerate one trailing newline; anything beyond max_rows rows is refused outright.
    std::size_t rows = max_lines - (text.back() == '\n' ? 1 : 0);
    if (rows > spec.max_rows)
      Fail(file, 0, 0,
           "has " + std::to_string(rows) +
               " rows, more than ReadOptions::max_rows = " + std::to_string(spec.max_rows));
  }

  table.columns.assign(ncols, {});
  for (auto& c : table.columns) c.reserve(max_lines);

  while (next_line(&line)) {
    if (line.find_first_not_of(" \t") == std::string_view::npos) {
      if (rest_is_blank()) break;
      Fail(file, line_no, 0, "blank line inside the data");
    }
    LineParser lp{line.data(), line.data() + line.size(), table.separator};
    std::size_t col = 0;
    while (true) {
      double v;
      std::string_view cell;
      if (col >= ncols) {
        Fail(file, line_no, col + 1, "too many columns: expected " + std::to_string(ncols));
      }
      if (!lp.Next(&v, &cell)) {
        if (cell.empty()) Fail(file, line_no, col + 1, "empty cell");
        Fail(file, line_no, col + 1, "non-numeric value \"" + Printable(cell) + "\"");
      }
      if (!std::isfinite(v)) Fail(file, line_no, col + 1, "value is not finite (NaN or Inf)");
      table.columns[col].push_back(v);
      ++col;
      if (!lp.MoreFields()) break;
    }
    if (col != ncols)
      Fail(file, line_no, col,
           "found " + std::to_string(col) + " columns, expected " + std::to_string(ncols));
  }
  return table;
}

}  // namespace bt::ingest::internal
