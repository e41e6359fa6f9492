// Minimal dependency-free SVG line plots for the Markdown reports (calibrate, generate, update).
#pragma once

#include <string>
#include <vector>

namespace bt {

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string color = "#1f77b4";
  bool markers = false;  ///< Draw points instead of a line.
  bool dashed = false;
};

/// A filled band between y_low and y_high (e.g. a 95% confidence band).
struct PlotBand {
  std::string label;
  std::vector<double> x, y_low, y_high;
  std::string color = "#1f77b4";
};

struct PlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width_px = 720;
  int height_px = 360;
  bool log_y = false;
  std::vector<double> vertical_lines_x;  ///< e.g. the FPT.
  std::vector<std::string> vertical_line_labels;
};

/// `s` with < > & " replaced by their entities, for SVG and HTML text and attributes.
std::string EscapeXml(const std::string& s);

/// Renders an SVG document. Non-finite points are skipped (they break the line).
std::string RenderSvgPlot(const std::vector<PlotSeries>& series, const std::vector<PlotBand>& bands,
                          const PlotOptions& options);

}  // namespace bt
