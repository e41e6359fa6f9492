#include "common/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace bt {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string Tick(double v) {
  char buf[32];
  double a = std::fabs(v);
  if (a != 0 && (a >= 1e5 || a < 1e-3))
    std::snprintf(buf, sizeof buf, "%.2e", v);
  else
    std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// "Nice" tick spacing: 1, 2 or 5 times a power of ten.
double NiceStep(double range, int target) {
  double raw = range / std::max(target, 1);
  double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

}  // namespace

std::string EscapeXml(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string RenderSvgPlot(const std::vector<PlotSeries>& series, const std::vector<PlotBand>& bands,
                          const PlotOptions& o) {
  const double inf = std::numeric_limits<double>::infinity();
  double x0 = inf, x1 = -inf, y0 = inf, y1 = -inf;
  auto ty = [&](double y) { return o.log_y ? std::log10(y) : y; };
  auto take = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y) || (o.log_y && y <= 0)) return;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, ty(y));
    y1 = std::max(y1, ty(y));
  };
  for (const auto& s : series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) take(s.x[i], s.y[i]);
  for (const auto& b : bands)
    for (std::size_t i = 0; i < b.x.size(); ++i) {
      take(b.x[i], b.y_low[i]);
      take(b.x[i], b.y_high[i]);
    }
  for (double v : o.vertical_lines_x)
    if (std::isfinite(v)) {
      x0 = std::min(x0, v);
      x1 = std::max(x1, v);
    }
  if (!(x0 < inf)) {
    x0 = 0;
    x1 = 1;
    y0 = 0;
    y1 = 1;
  }
  if (x1 <= x0) {
    x1 = x0 + 1;
  }
  if (y1 <= y0) {
    y1 = y0 + 1;
  }
  const double ypad = 0.05 * (y1 - y0);
  y0 -= ypad;
  y1 += ypad;

  const double left = 70, right = 20, top = 30, bottom = 45;
  const double pw = o.width_px - left - right, ph = o.height_px - top - bottom;
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  auto py = [&](double y) { return top + (1 - (ty(y) - y0) / (y1 - y0)) * ph; };

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << o.width_px << "\" height=\""
      << o.height_px << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << o.width_px / 2 << "\" y=\"18\" text-anchor=\"middle\" font-size=\"13\">"
      << EscapeXml(o.title) << "</text>\n";
  // Axes and ticks.
  svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
      << "\" fill=\"none\" stroke=\"#333\"/>\n";
  const double xs = NiceStep(x1 - x0, 6);
  for (double x = std::ceil(x0 / xs) * xs; x <= x1 + 1e-12 * xs; x += xs) {
    svg << "<line x1=\"" << Num(px(x)) << "\" y1=\"" << top + ph << "\" x2=\"" << Num(px(x))
        << "\" y2=\"" << top + ph + 4 << "\" stroke=\"#333\"/><text x=\"" << Num(px(x)) << "\" y=\""
        << top + ph + 16 << "\" text-anchor=\"middle\">" << Tick(x) << "</text>\n";
  }
  const double ys = NiceStep(y1 - y0, 5);
  for (double y = std::ceil(y0 / ys) * ys; y <= y1 + 1e-12 * ys; y += ys) {
    const double yy = top + (1 - (y - y0) / (y1 - y0)) * ph;
    svg << "<line x1=\"" << left - 4 << "\" y1=\"" << Num(yy) << "\" x2=\"" << left + pw
        << "\" y2=\"" << Num(yy) << "\" stroke=\"#ddd\"/><text x=\"" << left - 6 << "\" y=\""
        << Num(yy + 4) << "\" text-anchor=\"end\">" << Tick(o.log_y ? std::pow(10.0, y) : y)
        << "</text>\n";
  }
  svg << "<text x=\"" << left + pw / 2 << "\" y=\"" << o.height_px - 8
      << "\" text-anchor=\"middle\">" << EscapeXml(o.x_label) << "</text>\n";
  svg << "<text transform=\"translate(14," << top + ph / 2
      << ") rotate(-90)\" text-anchor=\"middle\">" << EscapeXml(o.y_label) << "</text>\n";
  for (const auto& b : bands) {
    std::ostringstream pts;
    for (std::size_t i = 0; i < b.x.size(); ++i)
      if (std::isfinite(b.y_high[i]) && (!o.log_y || b.y_high[i] > 0))
        pts << Num(px(b.x[i])) << "," << Num(py(b.y_high[i])) << " ";
    for (std::size_t i = b.x.size(); i-- > 0;)
      if (std::isfinite(b.y_low[i]) && (!o.log_y || b.y_low[i] > 0))
        pts << Num(px(b.x[i])) << "," << Num(py(b.y_low[i])) << " ";
    svg << "<polygon points=\"" << pts.str() << "\" fill=\"" << b.color
        << "\" fill-opacity=\"0.2\" stroke=\"none\"/>\n";
  }
  for (std::size_t v = 0; v < o.vertical_lines_x.size(); ++v) {
    const double x = o.vertical_lines_x[v];
    if (!std::isfinite(x)) continue;
    svg << "<line x1=\"" << Num(px(x)) << "\" y1=\"" << top << "\" x2=\"" << Num(px(x))
        << "\" y2=\"" << top + ph << "\" stroke=\"#d62728\" stroke-dasharray=\"4,3\"/>\n";
    if (v < o.vertical_line_labels.size())
      svg << "<text x=\"" << Num(px(x) + 3) << "\" y=\"" << top + 12 << "\" fill=\"#d62728\">"
          << EscapeXml(o.vertical_line_labels[v]) << "</text>\n";
  }
  int legend = 0;
  for (const auto& s : series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (s.markers) {
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (o.log_y && s.y[i] <= 0)) continue;
        svg << "<circle cx=\"" << Num(px(s.x[i])) << "\" cy=\"" << Num(py(s.y[i]))
            << "\" r=\"2.2\" fill=\"" << s.color << "\"/>";
      }
      svg << "\n";
    } else {
      std::ostringstream d;
      bool pen_down = false;
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (o.log_y && s.y[i] <= 0)) {
          pen_down = false;
          continue;
        }
        d << (pen_down ? "L" : "M") << Num(px(s.x[i])) << "," << Num(py(s.y[i]));
        pen_down = true;
      }
      svg << "<path d=\"" << d.str() << "\" fill=\"none\" stroke=\"" << s.color
          << "\" stroke-width=\"1.3\"" << (s.dashed ? " stroke-dasharray=\"5,3\"" : "") << "/>\n";
    }
    if (!s.label.empty()) {
      const double ly = top + 14 + 14 * legend++;
      svg << "<rect x=\"" << left + pw - 150 << "\" y=\"" << ly - 8
          << "\" width=\"10\" height=\"3\" fill=\"" << s.color << "\"/><text x=\""
          << left + pw - 135 << "\" y=\"" << ly - 3 << "\">" << EscapeXml(s.label) << "</text>\n";
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace bt
