// The CSV adapter's number parsing: its fast path must give exactly what std::from_chars gives
// (the reference it replaces), bit for bit, for every way the datasets write numbers.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "common/error.h"
#include "ingest/internal/csv_table.h"

namespace bt::ingest::internal {
namespace {

double FromChars(const std::string& s) {
  const char* b = s.data();
  if (!s.empty() && s[0] == '+') ++b;  // The adapter accepts a leading '+', as from_chars does not.
  double v = 0;
  const auto r = std::from_chars(b, s.data() + s.size(), v);
  EXPECT_EQ(r.ec, std::errc()) << s;
  EXPECT_EQ(r.ptr, s.data() + s.size()) << s;
  return v;
}

std::uint64_t Bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Parses `cells` as one column and checks each value against from_chars.
void ExpectSameAsFromChars(const std::vector<std::string>& cells, const CsvSpec& spec, char sep) {
  std::string text;
  for (const auto& c : cells) text += c + sep + "1\n";
  const CsvTable t = ParseCsv(text, "numbers.csv", spec);
  ASSERT_EQ(t.rows(), cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    EXPECT_EQ(Bits(t.columns[0][i]), Bits(FromChars(cells[i])))
        << "'" << cells[i] << "' parsed as " << t.columns[0][i];
  }
}

std::vector<std::string> Cells() {
  std::vector<std::string> cells = {"0",
                                    "-0",
                                    "+5",
                                    ".5",
                                    "5.",
                                    "-.25",
                                    "1e22",
                                    "1e-22",
                                    "1e23",
                                    "4.9e-324",
                                    "1.7976931348623157e308",
                                    "9007199254740992",
                                    "9007199254740993",
                                    "123456789012345678901234",
                                    "0.1",
                                    "0.30000000000000004",
                                    "1.9691e+05",
                                    "0.552",
                                    "-0.146",
                                    "-0.300216693431139",
                                    "0.13474229723215103",
                                    "1E5",
                                    "2.5E-3",
                                    "000123.4500",
                                    "0.0000000000000000000000001"};
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  char buf[64];
  for (int i = 0; i < 4000; ++i) {
    const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    const int digits = 1 + i % 17;
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    cells.emplace_back(buf);
    std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
    cells.emplace_back(buf);
    std::snprintf(buf, sizeof buf, "%.*f", i % 12, v);
    cells.emplace_back(buf);
  }
  return cells;
}

TEST(CsvNumbers, CommaSeparatedEqualFromCharsBitForBit) {
  CsvSpec spec;
  ExpectSameAsFromChars(Cells(), spec, ',');
}

TEST(CsvNumbers, BlankPaddedAndWhitespaceSeparatedEqualFromChars) {
  std::vector<std::string> padded;
  for (const auto& c : Cells()) padded.push_back(c);
  CsvSpec ws;
  ws.whitespace = true;
  ExpectSameAsFromChars(padded, ws, '\t');
  // A blank before the separator is trimmed, as in the general path.
  const CsvTable t = ParseCsv("1.5 ,2\n-3e2\t,4\n", "padded.csv", CsvSpec{});
  EXPECT_EQ(t.columns[0][0], 1.5);
  EXPECT_EQ(t.columns[0][1], -300.0);
}

// Cells the fast path must not take end up in the general path and its errors.
TEST(CsvNumbers, MalformedCellsStillNameLineAndColumn) {
  for (const std::string bad : {"1.5x", "1e", "--1", "1.2.3", "+"}) {
    try {
      ParseCsv("1,2\n" + bad + ",2\n", "bad.csv", CsvSpec{});
      FAIL() << bad;
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find("'bad.csv' line 2, column 1"), std::string::npos)
          << bad << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace bt::ingest::internal
