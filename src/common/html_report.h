// One self-contained HTML file from a Markdown report and the SVG plots beside it (calibrate,
// update). Opens offline in any browser: the plots are inlined as <svg> elements, the style is
// inline, nothing is fetched (docs/provenance.md, "Reports").
#pragma once

#include <filesystem>
#include <string>

#include "common/provenance.h"

namespace bt {

/// The Markdown subset the reports use, as HTML: #..###### headings, paragraphs, "- " lists,
/// "> " quotes, pipe tables, `code`, **bold**, and images ![alt](file.svg) on their own line.
/// An image whose file exists in `dir` becomes that file's <svg> element (its XML prolog
/// dropped); one that does not becomes a note saying so. Everything else is escaped text.
/// Ends with a provenance table (tool, version, commit, command line, seed, input checksums).
std::string RenderHtmlReport(const std::string& markdown, const std::filesystem::path& dir,
                             const Provenance& provenance);

/// Reads `markdown_path` (a report.md), writes report.html beside it atomically, and returns
/// its path. DataError naming the file if the Markdown cannot be read.
std::filesystem::path WriteHtmlReport(const std::filesystem::path& markdown_path,
                                      const Provenance& provenance);

}  // namespace bt
