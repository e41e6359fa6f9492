// Tests of the shared utilities: checksums, atomic writes, command-line quoting.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/provenance.h"
#include "support/fresh_dir.h"

namespace fs = std::filesystem;

namespace {

fs::path TempDir(const std::string& name) { return bt::test_support::FreshDir("bt_common_", name); }

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// FIPS 180-2 test vectors.
TEST(Sha256, KnownVectors) {
  EXPECT_EQ(bt::Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(bt::Sha256Hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(bt::Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(bt::Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// The file checksum agrees with the system's sha256sum on the same bytes.
TEST(Sha256, FileMatchesSha256sum) {
  fs::path d = TempDir("sha");
  fs::path f = d / "x.bin";
  std::string bytes;
  for (int i = 0; i < 100000; ++i) bytes += static_cast<char>((i * 7919) & 0xff);
  std::ofstream(f, std::ios::binary) << bytes;
  const std::string cmd = "sha256sum '" + f.string() + "' 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[128] = {0};
  ASSERT_NE(fgets(buf, sizeof buf, p), nullptr);
  pclose(p);
  EXPECT_EQ(bt::Sha256File(f), std::string(buf).substr(0, 64));
  EXPECT_THROW(bt::Sha256File(d / "missing"), bt::DataError);
}

// A writer that throws midway leaves neither the final file nor a temporary behind, and an
// existing file keeps its old content.
TEST(AtomicFile, FailedWriteLeavesNothing) {
  fs::path d = TempDir("atomic");
  fs::path f = d / "out.json";
  EXPECT_THROW(bt::WriteFileAtomic(f,
                                   [](std::ostream& o) {
                                     o << "partial";
                                     throw bt::DataError("boom");
                                   }),
               bt::DataError);
  EXPECT_FALSE(fs::exists(f));
  bt::WriteFileAtomic(f, std::string("old"));
  EXPECT_THROW(bt::WriteFileAtomic(f,
                                   [](std::ostream& o) {
                                     o << "new but partial";
                                     throw bt::DataError("boom");
                                   }),
               bt::DataError);
  EXPECT_EQ(ReadAll(f), "old");
  int entries = 0;
  for (auto& e : fs::directory_iterator(d)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1) << "a temporary file was left behind";
}

TEST(AtomicFile, CreatesParentsAndReplaces) {
  fs::path d = TempDir("atomic2");
  fs::path f = d / "a" / "b" / "c.txt";
  bt::WriteFileAtomic(f, std::string("one"));
  bt::WriteFileAtomic(f, std::string("two"));
  EXPECT_EQ(ReadAll(f), "two");
}

TEST(Provenance, CommandLineQuotesSpaces) {
  const char* argv[] = {"calibrate", "--dataset", "xjtu", "2_5", "--out", "a b.json"};
  EXPECT_EQ(bt::JoinCommandLine(6, argv), "calibrate --dataset xjtu 2_5 --out 'a b.json'");
  bt::Provenance p;
  EXPECT_FALSE(p.version.empty());
  EXPECT_FALSE(p.git_commit.empty());
}

}  // namespace

#include "common/json_schema.h"
#include "common/svg_plot.h"

namespace {

// Each supported keyword accepts a conforming document and names the path of a violation.
// Found by fuzz_calibration_json (docs/reliability.md finding 7): the "integer" check cast a
// float such as 4.09444e+36 to long long, which is undefined behaviour (UBSan). Integral floats
// count only inside the 32-bit range the loaders read into.
TEST(JsonSchema, IntegerTypeOfHugeAndFractionalFloats) {
  const auto schema = nlohmann::json::parse(R"({"type": "integer"})");
  EXPECT_TRUE(bt::ValidateJsonSchema(schema, nlohmann::json::parse("3")).empty());
  EXPECT_TRUE(bt::ValidateJsonSchema(schema, nlohmann::json::parse("3.0")).empty());
  EXPECT_FALSE(bt::ValidateJsonSchema(schema, nlohmann::json::parse("2.5")).empty());
  EXPECT_FALSE(bt::ValidateJsonSchema(schema, nlohmann::json::parse("4.09444e+36")).empty());
  EXPECT_FALSE(bt::ValidateJsonSchema(schema, nlohmann::json::parse("-1e300")).empty());
  EXPECT_FALSE(bt::ValidateJsonSchema(schema, nlohmann::json::parse("\"3\"")).empty());
}

TEST(JsonSchema, AcceptsAndRejects) {
  const nlohmann::json schema = nlohmann::json::parse(R"({
    "type": "object", "required": ["v", "xs"], "additionalProperties": false,
    "$defs": {"pos": {"type": "number", "exclusiveMinimum": 0}},
    "properties": {
      "v": {"const": "s/1"},
      "kind": {"enum": ["a", "b"]},
      "xs": {"type": "array", "minItems": 2, "items": {"$ref": "#/$defs/pos"}},
      "n": {"type": "integer", "minimum": 1, "maximum": 3}
    }})");
  EXPECT_TRUE(bt::ValidateJsonSchema(
                  schema, nlohmann::json::parse(R"({"v":"s/1","xs":[1,2],"n":2,"kind":"a"})"))
                  .empty());
  auto errs = bt::ValidateJsonSchema(
      schema, nlohmann::json::parse(R"({"v":"s/2","xs":[1,-2],"n":4,"kind":"c","extra":1})"));
  ASSERT_EQ(errs.size(), 5u);
  auto has = [&](const std::string& s) {
    for (auto& e : errs)
      if (e.find(s) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(has("/v: must be"));
  EXPECT_TRUE(has("/xs/1:"));
  EXPECT_TRUE(has("/n:"));
  EXPECT_TRUE(has("/kind:"));
  EXPECT_TRUE(has("/extra:"));
  EXPECT_FALSE(bt::ValidateJsonSchema(schema, nlohmann::json::parse(R"({"v":"s/1"})")).empty());
  EXPECT_THROW(bt::ValidateJsonSchema(nlohmann::json::parse(R"({"pattern":"x"})"), 1),
               bt::ConfigError);
}

// The plot is a complete SVG document with one path per line series and the labels escaped.
TEST(SvgPlot, RendersSeriesAndEscapes) {
  bt::PlotSeries s{"a<b", {0, 1, 2}, {1, 2, 3}};
  bt::PlotOptions o;
  o.title = "t&t";
  const std::string svg = bt::RenderSvgPlot({s, s}, {}, o);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("a&lt;b"), std::string::npos);
  EXPECT_NE(svg.find("t&amp;t"), std::string::npos);
  std::size_t paths = 0;
  for (std::size_t p = svg.find("<path"); p != std::string::npos; p = svg.find("<path", p + 1))
    ++paths;
  EXPECT_EQ(paths, 2u);
}

}  // namespace

#include "common/validate.h"

namespace {

// Values in option errors read back exactly: std::to_string would print 1e-7 as 0.000000.
TEST(Validate, FormatValueIsShortestExact) {
  for (double v : {1e-7, 0.1, 900.0, -2.5e300, 1.0 / 3.0}) {
    EXPECT_EQ(std::stod(bt::FormatValue(v)), v) << bt::FormatValue(v);
  }
  EXPECT_EQ(bt::FormatValue(1e-7), "1e-07");
  EXPECT_EQ(bt::FormatValue(900.0), "900");
  EXPECT_EQ(bt::FormatValue(std::nan("")), "nan");
}

TEST(Validate, RejectOptionNamesStructFieldValueAndRule) {
  try {
    bt::RequireOption(false, "GrowthPath", "min_width_m", 1e-7, "> 1e-6");
    FAIL() << "expected ConfigError";
  } catch (const bt::ConfigError& e) {
    EXPECT_STREQ(e.what(), "GrowthPath::min_width_m = 1e-07; must be > 1e-6");
  }
  EXPECT_NO_THROW(bt::RequireOption(true, "GrowthPath", "min_width_m", 1e-7, "> 1e-6"));
}

}  // namespace
