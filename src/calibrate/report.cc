#include "calibrate/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "calibrate/twin_map.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common/html_report.h"
#include "common/svg_plot.h"
#include "ingest/read_recording.h"
#include "twin/simulate.h"

namespace bt::calibrate {
namespace {

constexpr double kG = 9.80665;

std::string F(double v, int digits = 4) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string ParamTable(const fit::DegradationFit& f) {
  std::ostringstream s;
  s << "| parameter | kind | value | 95% interval | unit |\n|---|---|---|---|---|\n";
  for (const auto& p : f.params) {
    const char* kind = p.kind == fit::ParameterEstimate::Kind::kFitted    ? "fitted"
                       : p.kind == fit::ParameterEstimate::Kind::kDerived ? "derived"
                       : p.kind == fit::ParameterEstimate::Kind::kFixed   ? "fixed"
                                                                          : "noise";
    s << "| " << p.name << " | " << kind << " | " << F(p.value) << " | [" << F(p.ci95_low) << ", "
      << F(p.ci95_high) << "] | " << p.unit << " |\n";
  }
  s << "\nR² " << F(f.r_squared) << ", RMSE " << F(f.rmse) << ", " << f.num_points << " points ("
    << f.num_downweighted << " down-weighted by the " << fit::RobustLossName(f.loss) << " loss).\n";
  return s.str();
}

// A short excerpt of one channel, time in ms.
PlotSeries Waveform(const ingest::Recording& r, const std::string& ch, const std::string& label,
                    const std::string& color, std::size_t max_samples) {
  PlotSeries s;
  s.label = label;
  s.color = color;
  const auto& x = r.channels[r.ChannelIndex(ch)].samples;
  const std::size_t n = std::min(max_samples, x.size());
  for (std::size_t i = 0; i < n; ++i) {
    s.x.push_back(1e3 * i / r.sample_rate_hz);
    s.y.push_back(x[i]);
  }
  return s;
}

}  // namespace

void WriteCalibrationReport(const Calibration& c, const std::filesystem::path& dir) {
  const auto& snaps = c.trend.snapshots;
  const double t_fpt_min = c.fpt_time_s / 60.0;
  // Trends.
  {
    std::vector<PlotSeries> rms;
    const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd"};
    std::vector<PlotSeries> kurt;
    for (std::size_t ch = 0; ch < snaps.front().channels.size(); ++ch) {
      PlotSeries s, k;
      s.label = k.label = snaps.front().channels[ch].channel;
      s.color = k.color = colors[ch % 4];
      s.markers = k.markers = true;
      for (const auto& sn : snaps) {
        s.x.push_back(sn.time_s / 60);
        s.y.push_back(sn.channels[ch].rms_g);
        k.x.push_back(sn.time_s / 60);
        k.y.push_back(sn.channels[ch].kurtosis);
      }
      rms.push_back(s);
      kurt.push_back(k);
    }
    PlotOptions o;
    o.title = "RMS per snapshot (FPT marked)";
    o.x_label = "time [min]";
    o.y_label = "RMS [g]";
    o.vertical_lines_x = {t_fpt_min};
    o.vertical_line_labels = {"FPT"};
    std::string svg = RenderSvgPlot(rms, {}, o);
    WriteFileAtomic(dir / "trends.svg", svg);
    o.title = "Kurtosis per snapshot";
    o.y_label = "kurtosis (Pearson)";
    WriteFileAtomic(dir / "kurtosis.svg", RenderSvgPlot(kurt, {}, o));
  }
  // The law on the indicator, with its band.
  auto law_plot = [&](const fit::DegradationFit& f, const std::vector<double>& t_min,
                      const std::vector<double>& y, double scale, const std::string& title,
                      const std::string& ylabel, const std::string& file) {
    PlotSeries pts{"measured", t_min, y, "#1f77b4", true};
    PlotSeries curve{"fitted law", {}, {}, "#d62728"};
    PlotBand band{"95% band", {}, {}, {}, "#d62728"};
    const double t0 = snaps.front().time_s, t1 = snaps.back().time_s;
    for (int i = 0; i <= 200; ++i) {
      const double t = t0 + (t1 - t0) * i / 200.0;
      if (t < c.fpt_time_s) continue;
      const double tr = t - c.fpt_time_s;
      const auto b = fit::ConfidenceBand(f, tr);
      curve.x.push_back(t / 60);
      curve.y.push_back(fit::Evaluate(f, tr) * scale);
      band.x.push_back(t / 60);
      band.y_low.push_back(b.first * scale);
      band.y_high.push_back(b.second * scale);
    }
    PlotOptions o;
    o.title = title;
    o.x_label = "time [min]";
    o.y_label = ylabel;
    o.vertical_lines_x = {t_fpt_min};
    o.vertical_line_labels = {"FPT"};
    WriteFileAtomic(dir / file, RenderSvgPlot({pts, curve}, {band}, o));
  };
  {
    std::vector<double> t, y, td, yd;
    for (std::size_t i = 0; i < snaps.size(); ++i) {
      t.push_back(snaps[i].time_s / 60);
      y.push_back(c.indicator_g[i] * kG);
    }
    law_plot(c.indicator_law, t, y, 1.0,
             "Degradation law on the RMS of '" + c.indicator_channel + "'", "RMS [m/s²]",
             "indicator_law.svg");
    for (const auto& d : c.defect) {
      td.push_back(d.time_s / 60);
      yd.push_back(d.width_m * 1e3);
    }
    law_plot(c.defect_law, td, yd, 1e3, "Defect width d(t) through the twin, with the fitted law",
             "defect width [mm]", "defect.svg");
  }
  // Waveforms early and late: measured (re-read) beside the twin at the same sizes.
  std::string waveform_note;
  try {
    const ingest::Recording early =
        ingest::ReadRecording(c.run.folder / snaps.front().file, c.run.format);
    const ingest::Recording late =
        ingest::ReadRecording(c.run.folder / snaps.back().file, c.run.format);
    auto twin_at = [&](double width) {
      twin::TwinParameters p = c.map.base;
      if (width > 0) {
        p.defect.location = DefectLocationFor(c.trend.fault_family);
        p.defect.width_m = width;
        p.defect.depth_m = c.map.growth_depth_m;
      }
      twin::SimOptions so;
      so.fs_hz = c.trend.sample_rate_hz;
      so.duration_s = std::min<double>(c.trend.snapshot_length, 4096) / so.fs_hz;
      so.discard_s = 0.08;
      so.seed = 99;
      return twin::Simulate(p, so);
    };
    const std::size_t n = std::min<std::size_t>(2048, c.trend.snapshot_length);
    const ingest::Recording te = twin_at(c.defect.front().width_m);
    const ingest::Recording tl = twin_at(c.defect.back().width_m);
    PlotOptions o;
    o.x_label = "time [ms]";
    o.y_label = "acceleration [g]";
    o.title = "Early life (snapshot " + std::to_string(snaps.front().index) + ")";
    WriteFileAtomic(dir / "snapshot_early.svg",
                    RenderSvgPlot({Waveform(early, c.indicator_channel, "measured", "#1f77b4", n),
                                   Waveform(te, c.map.twin_channel, "twin", "#d62728", n)},
                                  {}, o));
    o.title = "Late life (snapshot " + std::to_string(snaps.back().index) + ")";
    WriteFileAtomic(dir / "snapshot_late.svg",
                    RenderSvgPlot({Waveform(late, c.indicator_channel, "measured", "#1f77b4", n),
                                   Waveform(tl, c.map.twin_channel, "twin", "#d62728", n)},
                                  {}, o));
  } catch (const Error& e) {
    waveform_note = std::string("Waveforms not drawn: ") + e.what() + "\n\n";
  }

  std::ostringstream md;
  md << "# Calibration report: " << c.run.dataset << " " << c.run.run_id << "\n\n";
  if (c.run.synthetic)
    md << "> **This run was generated by the twin**, because the measured data were not found. "
          "It shows the job, not a result about a real bearing.\n\n";
  md << "| item | value |\n|---|---|\n"
     << "| bearing | " << c.run.bearing.id << " (d " << F(c.run.bearing.ball_diameter_m * 1e3)
     << " mm, D " << F(c.run.bearing.pitch_diameter_m * 1e3) << " mm, " << c.run.bearing.num_balls
     << " balls) |\n"
     << "| condition | " << F(c.run.condition.shaft_speed_hz) << " Hz, "
     << F(c.run.condition.radial_load_n) << " N |\n"
     << "| failed element | " << ingest::FaultTypeName(c.run.fault) << " (" << c.trend.fault_family
     << " " << F(c.trend.fault_frequency_hz) << " Hz) |\n"
     << "| snapshots | " << snaps.size() << " × " << c.trend.snapshot_length << " samples at "
     << F(c.trend.sample_rate_hz) << " Hz |\n"
     << "| health indicator | RMS of '" << c.indicator_channel << "', healthy "
     << F(c.healthy_rms_g) << " g |\n"
     << "| FPT | snapshot " << snaps[c.fpt.index].index << ", t = " << F(c.fpt_time_s / 60)
     << " min (" << c.fpt.rule << ") |\n"
     << "| twin noise | " << F(c.map.noise_std_g) << " g (noiseless healthy twin "
     << F(c.map.healthy_deterministic_rms_g) << " g) |\n\n";
  md << "## Feature trends\n\n![RMS](trends.svg)\n\n![kurtosis](kurtosis.svg)\n\n";
  md << "## Degradation law on the indicator\n\nA(t) = ζ·A0·exp(B·ζ·t), fitted as c0·exp(c1·t) "
        "with t "
        "from the FPT (ζ and A0 are not separable: docs/calibration.md).\n\n"
     << ParamTable(c.indicator_law) << "\n![law](indicator_law.svg)\n\n";
  md << "## Defect-size trajectory d(t) through the twin\n\n"
     << ParamTable(c.defect_law) << "\n![d(t)](defect.svg)\n\n";
  md << "## Twin map\n\n| width [mm] | felt depth [µm] | RMS [g] | kurtosis | peak [g] | "
        "fault-line SNR |\n|---|---|---|---|---|---|\n";
  for (const auto& p : c.map.points)
    md << "| " << F(p.width_m * 1e3) << " | " << F(p.depth_m * 1e6) << " | " << F(p.rms_g) << " | "
       << F(p.kurtosis) << " | " << F(p.peak_g) << " | " << F(p.fault_line_snr) << " |\n";
  md << "\n## Waveforms, measured and twin\n\n"
     << waveform_note << "![early](snapshot_early.svg)\n\n![late](snapshot_late.svg)\n\n";
  if (!c.notes.empty()) {
    md << "## Notes\n\n";
    for (const auto& n : c.notes) md << "- " << n << "\n";
    md << "\n";
  }
  md << "Provenance: bearingtwin " << c.provenance.version << ", commit " << c.provenance.git_commit
     << ", `" << c.provenance.command_line << "`.\n";
  WriteFileAtomic(dir / "report.md", md.str());
  WriteHtmlReport(dir / "report.md", c.provenance);
}

void WriteGenerateReport(const Calibration& c, const TrendComparison& cmp, const Provenance& prov,
                         const std::filesystem::path& dir) {
  nlohmann::json j = {{"schema_version", "bearingtwin.generate-report/1"},
                      {"dataset", c.run.dataset},
                      {"run_id", c.run.run_id},
                      {"indicator_channel", cmp.channel},
                      {"rms_mean_abs_error_pct", cmp.rms_mean_abs_error_pct},
                      {"rms_degradation_error_pct", cmp.rms_degradation_error_pct},
                      {"kurtosis_mean_abs_error", cmp.kurtosis_mean_abs_error},
                      {"kurtosis_twin_mean", cmp.kurtosis_twin_mean},
                      {"kurtosis_measured_mean", cmp.kurtosis_measured_mean},
                      {"time_s", cmp.time_s},
                      {"width_m", cmp.width_m},
                      {"rms_twin_g", cmp.rms_twin_g},
                      {"rms_measured_g", cmp.rms_measured_g},
                      {"kurtosis_twin", cmp.kurtosis_twin},
                      {"kurtosis_measured", cmp.kurtosis_measured},
                      {"provenance",
                       {{"tool", prov.tool},
                        {"version", prov.version},
                        {"git_commit", prov.git_commit},
                        {"command_line", prov.command_line},
                        {"seed", prov.seed ? nlohmann::json(*prov.seed) : nlohmann::json(nullptr)},
                        {"calibration_git_commit", c.provenance.git_commit}}}};
  WriteFileAtomic(dir / "generate_report.json", j.dump(2) + "\n");
  std::vector<double> tmin;
  for (double t : cmp.time_s) tmin.push_back(t / 60);
  PlotOptions o;
  o.x_label = "time [min]";
  o.vertical_lines_x = {c.fpt_time_s / 60};
  o.vertical_line_labels = {"FPT"};
  o.title = "RMS: twin against measured";
  o.y_label = "RMS [g]";
  WriteFileAtomic(dir / "generate_rms.svg",
                  RenderSvgPlot({{"measured", tmin, cmp.rms_measured_g, "#1f77b4", true},
                                 {"twin", tmin, cmp.rms_twin_g, "#d62728", true}},
                                {}, o));
  o.title = "Kurtosis: twin against measured";
  o.y_label = "kurtosis";
  WriteFileAtomic(dir / "generate_kurtosis.svg",
                  RenderSvgPlot({{"measured", tmin, cmp.kurtosis_measured, "#1f77b4", true},
                                 {"twin", tmin, cmp.kurtosis_twin, "#d62728", true}},
                                {}, o));
  std::ostringstream md;
  md << "# Twin data generated from " << c.run.dataset << " " << c.run.run_id << "\n\n"
     << "| metric | value |\n|---|---|\n"
     << "| snapshots | " << cmp.time_s.size() << " |\n"
     << "| RMS trend error, whole life | " << F(cmp.rms_mean_abs_error_pct) << " % |\n"
     << "| RMS trend error, from the FPT | " << F(cmp.rms_degradation_error_pct) << " % |\n"
     << "| kurtosis mean abs error | " << F(cmp.kurtosis_mean_abs_error) << " |\n"
     << "| mean kurtosis, twin / measured | " << F(cmp.kurtosis_twin_mean) << " / "
     << F(cmp.kurtosis_measured_mean) << " |\n\n"
     << "![rms](generate_rms.svg)\n\n![kurtosis](generate_kurtosis.svg)\n";
  WriteFileAtomic(dir / "generate_report.md", md.str());
}

}  // namespace bt::calibrate
