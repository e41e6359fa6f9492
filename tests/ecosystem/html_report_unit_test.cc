// RenderHtmlReport: the Markdown subset of the reports becomes self-contained HTML.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"
#include "common/html_report.h"
#include "common/svg_plot.h"
#include "support/fresh_dir.h"

namespace {

std::size_t Count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(HtmlReport, InlinesWrittenPlotsAndNotesMissingOnes) {
  const auto dir = bt::test_support::FreshDir("bt_html_", "plots");
  bt::PlotOptions o;
  o.title = "a <title>";
  const std::string svg = bt::RenderSvgPlot({{"s", {0, 1, 2}, {1, 2, 3}}}, {}, o);
  std::ofstream(dir / "a.svg") << svg;
  const std::string md =
      "# Report <1>\n\n| k | v |\n|---|---|\n| x | `1 < 2` |\n| y | **3** |\n\n"
      "![a](a.svg)\n\n![b](b.svg)\n\n- one\n- two\n";
  bt::Provenance prov;
  prov.command_line = "calibrate --dataset xjtu 2_5";
  prov.seed = 7;
  prov.inputs.push_back({"x/1.csv", "abc123"});
  const std::string html = bt::RenderHtmlReport(md, dir, prov);
  EXPECT_EQ(Count(html, "<svg"), 1u);   // a.svg inlined, b.svg absent.
  EXPECT_EQ(Count(html, "<?xml"), 0u);  // No XML prolog inside the HTML.
  EXPECT_NE(html.find("(plot b.svg was not written)"), std::string::npos);
  EXPECT_NE(html.find("<title>Report &lt;1&gt;</title>"), std::string::npos);
  EXPECT_EQ(Count(html, "<th>k</th>"), 1u);
  EXPECT_NE(html.find("<td><code>1 &lt; 2</code></td>"), std::string::npos);
  EXPECT_NE(html.find("<td><strong>3</strong></td>"), std::string::npos);
  EXPECT_EQ(Count(html, "<li>"), 2u);
  EXPECT_NE(html.find(bt::GitCommit()), std::string::npos);
  EXPECT_NE(html.find("calibrate --dataset xjtu 2_5"), std::string::npos);
  EXPECT_NE(html.find("sha256 abc123"), std::string::npos);
  EXPECT_EQ(Count(html, "src="), 0u);  // Nothing is fetched.
}

TEST(HtmlReport, WritesBesideTheMarkdownAndNamesAMissingFile) {
  const auto dir = bt::test_support::FreshDir("bt_html_", "write");
  std::ofstream(dir / "report.md") << "# r\n\ntext\n";
  EXPECT_EQ(bt::WriteHtmlReport(dir / "report.md", {}), dir / "report.html");
  EXPECT_TRUE(std::filesystem::exists(dir / "report.html"));
  try {
    bt::WriteHtmlReport(dir / "nope.md", {});
    FAIL() << "no error";
  } catch (const bt::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.md"), std::string::npos);
  }
}

}  // namespace
