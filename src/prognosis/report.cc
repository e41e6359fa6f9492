#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/atomic_file.h"
#include "common/svg_plot.h"
#include "prognosis/jobs.h"

namespace bt::prognosis {
namespace {

std::string F(double v, int digits = 4) {
  if (!std::isfinite(v)) return "unbounded";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace

void WritePredictionReport(const Prediction& p, const calibrate::RunSource& run,
                           const std::filesystem::path& dir) {
  constexpr double kMin = 60.0;
  const double t_fail = p.t_prediction_s + p.rul_s;
  // The plot ends past the upper bound, or at twice the RUL when that is unbounded.
  const double t_end =
      p.t_prediction_s + (std::isfinite(p.upper95_s) ? 1.1 * p.upper95_s : 2.0 * p.rul_s);
  PlotSeries measured{"RMS, channel " + p.channel, {}, {}, "#1f77b4", true};
  for (std::size_t i = 0; i < p.time_s.size(); ++i) {
    measured.x.push_back(p.time_s[i] / kMin);
    measured.y.push_back(p.indicator_g[i]);
  }
  PlotSeries law{p.law_usable ? "fitted law" : "fitted law (refused, not used)", {}, {}, "#d62728"};
  for (int k = 0; k <= 200; ++k) {
    const double t = p.fpt_s + (t_end - p.fpt_s) * k / 200.0;
    law.x.push_back(t / kMin);
    law.y.push_back(MeanIndicatorG(p, t));
  }
  PlotSeries threshold{"failure threshold (RMS)",
                       {p.time_s.front() / kMin, t_end / kMin},
                       {p.threshold_rms_g, p.threshold_rms_g},
                       "#000000",
                       false,
                       true};
  PlotBand band{"95% failure interval", {}, {}, {}, "#ff7f0e"};
  const double b_lo = p.t_prediction_s + p.lower95_s,
               b_hi = std::min(p.t_prediction_s + p.upper95_s, t_end);
  for (double x : {b_lo, b_hi}) {
    band.x.push_back(x / kMin);
    band.y_low.push_back(0.0);
    band.y_high.push_back(p.threshold_rms_g);
  }
  PlotOptions o;
  o.title = "Prediction: " + run.dataset + " " + run.run_id;
  o.x_label = "time [min]";
  o.y_label = "RMS [g]";
  o.log_y = true;
  o.vertical_lines_x = {p.fpt_s / kMin, p.t_prediction_s / kMin, t_fail / kMin};
  o.vertical_line_labels = {"FPT", "now", "predicted failure"};
  WriteFileAtomic(dir / "prediction.svg", RenderSvgPlot({measured, law, threshold}, {band}, o));

  std::ostringstream md;
  md << "# Prediction: " << run.dataset << " " << run.run_id << "\n\n"
     << "Remaining useful life at t = " << F(p.t_prediction_s) << " s (" << p.time_s.size()
     << " snapshots): **" << F(p.rul_s) << " s**, 95% interval [" << F(p.lower95_s) << ", "
     << F(p.upper95_s) << "] s.\n\n"
     << "![indicator, law, threshold and predicted failure](prediction.svg)\n\n"
     << "| quantity | value |\n|---|---|\n"
     << "| estimate | "
     << (p.law_usable ? "growth law extrapolated to the threshold"
                      : "fleet reliability (the law is refused: " + p.law_refusal + ")")
     << " |\n"
     << "| indicator | RMS of channel `" << p.channel << "` |\n"
     << "| FPT | " << F(p.fpt_s) << " s (" << p.fpt.rule << ", " << p.fpt.transients
     << " transient(s) rejected) |\n"
     << "| points after the FPT | " << p.num_degradation_points << " |\n"
     << "| failure threshold | " << F(p.threshold_g) << " g amplitude = RMS "
     << F(p.threshold_rms_g) << " g at the post-FPT crest factor " << F(p.crest_factor) << " |\n"
     << "| law | ln y = " << F(p.log_amplitude) << " + " << F(p.rate_per_s)
     << "/s·(t − FPT), y in m/s² |\n"
     << "| σ² (log noise) | " << F(p.log_noise_var) << " |\n"
     << "| R² | " << F(p.r_squared) << " |\n"
     << "| prior | "
     << (p.used_prior ? std::to_string(p.prior.sources.size()) + " run(s)" +
                            (p.prior.same_condition ? " at this condition" : ", whole fleet")
                      : std::string("none"))
     << " |\n\n"
     << "The defect size at failure is not mapped here: that needs the twin map of `calibrate`"
     << " (docs/prognosis.md §6).\n";
  for (const auto& n : p.notes) md << "\n- " << n;
  md << "\n";
  WriteFileAtomic(dir / "report.md", md.str());
}

}  // namespace bt::prognosis
