#include "common/html_report.h"

#include <fstream>
#include <sstream>
#include <vector>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/svg_plot.h"

namespace bt {
namespace {

namespace fs = std::filesystem;

// `code` and **bold** inside escaped text; an unpaired marker stays literal.
std::string Inline(const std::string& text) {
  std::string o;
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == '`') {
      const std::size_t end = text.find('`', i + 1);
      if (end != std::string::npos) {
        o += "<code>" + EscapeXml(text.substr(i + 1, end - i - 1)) + "</code>";
        i = end + 1;
        continue;
      }
    } else if (text.compare(i, 2, "**") == 0) {
      const std::size_t end = text.find("**", i + 2);
      if (end != std::string::npos) {
        o += "<strong>" + Inline(text.substr(i + 2, end - i - 2)) + "</strong>";
        i = end + 2;
        continue;
      }
    }
    o += EscapeXml(std::string(1, text[i]));
    ++i;
  }
  return o;
}

std::string Trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> Cells(const std::string& row) {
  std::string r = Trim(row);
  if (!r.empty() && r.front() == '|') r.erase(0, 1);
  if (!r.empty() && r.back() == '|') r.pop_back();
  std::vector<std::string> cells;
  std::stringstream s(r);
  for (std::string c; std::getline(s, c, '|');) cells.push_back(Trim(c));
  return cells;
}

bool IsSeparatorRow(const std::string& row) {
  for (const auto& c : Cells(row))
    if (c.find_first_not_of("-: ") != std::string::npos) return false;
  return true;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw DataError("cannot read " + p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// ![alt](file) alone on a line → the file's <svg>, or a note when it was not written.
std::string Figure(const std::string& line, const fs::path& dir) {
  const std::size_t close = line.find("](");
  const std::string alt = line.substr(2, close - 2);
  const std::string file = line.substr(close + 2, line.size() - close - 3);
  const fs::path path = dir / file;
  std::error_code ec;
  if (file.find('/') != std::string::npos || !fs::is_regular_file(path, ec))
    return "<p class=\"missing\">(plot " + EscapeXml(file) + " was not written)</p>\n";
  std::string svg = ReadText(path);
  const std::size_t start = svg.find("<svg");
  if (start == std::string::npos)
    return "<p class=\"missing\">(" + EscapeXml(file) + " is not SVG)</p>\n";
  svg.erase(0, start);
  return "<figure>" + svg + "<figcaption>" + EscapeXml(alt) + "</figcaption></figure>\n";
}

bool IsImageLine(const std::string& line) {
  return line.size() > 5 && line.compare(0, 2, "![") == 0 && line.back() == ')' &&
         line.find("](") != std::string::npos;
}

std::string ProvenanceTable(const Provenance& p) {
  std::ostringstream h;
  h << "<h2>Provenance</h2>\n<table>\n"
    << "<tr><th>tool</th><td>" << EscapeXml(p.tool) << " " << EscapeXml(p.version) << "</td></tr>\n"
    << "<tr><th>git commit</th><td><code>" << EscapeXml(p.git_commit) << "</code></td></tr>\n";
  if (!p.command_line.empty())
    h << "<tr><th>command line</th><td><code>" << EscapeXml(p.command_line)
      << "</code></td></tr>\n";
  if (p.seed) h << "<tr><th>seed</th><td>" << *p.seed << "</td></tr>\n";
  for (const auto& in : p.inputs)
    h << "<tr><th>input</th><td>" << EscapeXml(in.path) << "<br><code>sha256 "
      << EscapeXml(in.sha256) << "</code></td></tr>\n";
  h << "</table>\n";
  return h.str();
}

constexpr const char* kStyle =
    "body{font-family:sans-serif;max-width:60rem;margin:2rem auto;padding:0 1rem;color:#222}"
    "table{border-collapse:collapse;margin:1rem 0}th,td{border:1px solid #bbb;padding:.25rem .5rem;"
    "text-align:left}th{background:#eee}figure{margin:1rem 0}svg{max-width:100%;height:auto}"
    "figcaption{font-size:.9rem;color:#555}blockquote{border-left:4px solid #c33;margin:1rem 0;"
    "padding:.5rem 1rem;background:#fee}.missing{color:#a00}code{background:#f4f4f4}";

}  // namespace

std::string RenderHtmlReport(const std::string& markdown, const fs::path& dir,
                             const Provenance& provenance) {
  std::vector<std::string> lines;
  std::stringstream s(markdown);
  for (std::string l; std::getline(s, l);) lines.push_back(Trim(l));
  std::string title = "bearingtwin report";
  for (const auto& l : lines)
    if (l.compare(0, 2, "# ") == 0) {
      title = l.substr(2);
      break;
    }
  std::ostringstream body;
  std::string paragraph;
  auto flush = [&] {
    if (!paragraph.empty()) body << "<p>" << Inline(paragraph) << "</p>\n";
    paragraph.clear();
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.empty()) {
      flush();
    } else if (l[0] == '#') {
      flush();
      const std::size_t level = std::min<std::size_t>(l.find_first_not_of('#'), 6);
      body << "<h" << level << ">" << Inline(Trim(l.substr(level))) << "</h" << level << ">\n";
    } else if (IsImageLine(l)) {
      flush();
      body << Figure(l, dir);
    } else if (l[0] == '|') {
      flush();
      body << "<table>\n";
      bool header = i + 1 < lines.size() && !lines[i + 1].empty() && lines[i + 1][0] == '|' &&
                    IsSeparatorRow(lines[i + 1]);
      for (; i < lines.size() && !lines[i].empty() && lines[i][0] == '|'; ++i) {
        if (IsSeparatorRow(lines[i])) continue;
        body << "<tr>";
        for (const auto& c : Cells(lines[i]))
          body << (header ? "<th>" : "<td>") << Inline(c) << (header ? "</th>" : "</td>");
        body << "</tr>\n";
        header = false;
      }
      --i;
      body << "</table>\n";
    } else if (l.compare(0, 2, "- ") == 0) {
      flush();
      body << "<ul>\n";
      for (; i < lines.size() && lines[i].compare(0, 2, "- ") == 0; ++i)
        body << "<li>" << Inline(lines[i].substr(2)) << "</li>\n";
      --i;
      body << "</ul>\n";
    } else if (l[0] == '>') {
      flush();
      body << "<blockquote>" << Inline(Trim(l.substr(1))) << "</blockquote>\n";
    } else {
      paragraph += (paragraph.empty() ? "" : " ") + l;
    }
  }
  flush();
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         EscapeXml(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n" +
         body.str() + ProvenanceTable(provenance) + "</body>\n</html>\n";
}

fs::path WriteHtmlReport(const fs::path& markdown_path, const Provenance& provenance) {
  const fs::path html = markdown_path.parent_path() / "report.html";
  WriteFileAtomic(
      html, RenderHtmlReport(ReadText(markdown_path), markdown_path.parent_path(), provenance));
  return html;
}

}  // namespace bt
