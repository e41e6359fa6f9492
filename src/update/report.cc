#include "update/report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/atomic_file.h"
#include "common/html_report.h"
#include "common/svg_plot.h"

namespace bt::update {
namespace {

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json ToJson(const Metrics& m) {
  return {{"fault_frequency_error_pct", Num(m.fault_frequency_error_pct)},
          {"combined", Num(m.combined)},
          {"envelope", Num(m.envelope)},
          {"raw_lines", Num(m.raw_lines)},
          {"spectral_distance", Num(m.spectral_distance)},
          {"resonance", Num(m.resonance)},
          {"rms_error_pct", Num(m.rms_error_pct)},
          {"kurtosis_error_pct", Num(m.kurtosis_error_pct)},
          {"crest_error_pct", Num(m.crest_error_pct)},
          {"aic", Num(m.aic)},
          {"num_terms", m.num_terms}};
}

std::string F(double v, const char* fmt = "%.3f") {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

nlohmann::json ToJson(const UpdateResult& r, const Provenance& p) {
  nlohmann::json prov = {{"tool", p.tool},
                         {"version", p.version},
                         {"git_commit", p.git_commit},
                         {"command_line", p.command_line},
                         {"seed", p.seed ? nlohmann::json(*p.seed) : nlohmann::json()}};
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& in : p.inputs) inputs.push_back({{"path", in.path}, {"sha256", in.sha256}});
  prov["inputs"] = inputs;
  nlohmann::json steps = nlohmann::json::array();
  for (const Step& s : r.steps) {
    nlohmann::json params = nlohmann::json::array();
    for (const ParamEstimate& pe : s.params) {
      params.push_back({{"name", pe.name},
                        {"unit", pe.unit},
                        {"value", Num(pe.value)},
                        {"lower95", Num(pe.lower95)},
                        {"upper95", Num(pe.upper95)},
                        {"profile_lower95", Num(pe.profile_lower95)},
                        {"profile_upper95", Num(pe.profile_upper95)},
                        {"bootstrap_sd", Num(pe.bootstrap_sd)},
                        {"bootstrap_n", pe.bootstrap_n},
                        {"lower_at_bound", pe.lower_at_bound},
                        {"upper_at_bound", pe.upper_at_bound},
                        {"identifiable", pe.identifiable}});
    }
    nlohmann::json ranking = nlohmann::json::array();
    for (const CandidateScore& c : s.ranking) {
      ranking.push_back({{"effect", EffectName(c.effect)},
                         {"values", c.values},
                         {"combined", Num(c.combined)},
                         {"aic", Num(c.aic)}});
    }
    nlohmann::json confused = nlohmann::json::array();
    for (EffectKind e : s.confused_with) confused.push_back(EffectName(e));
    steps.push_back(
        {{"effect", EffectName(s.effect)},
         {"accepted", s.accepted},
         {"params", params},
         {"error_before", {{"fit", ToJson(s.fit_before)}, {"holdout", ToJson(s.holdout_before)}}},
         {"error_after", {{"fit", ToJson(s.fit_after)}, {"holdout", ToJson(s.holdout_after)}}},
         {"ranking", ranking},
         {"not_identifiable_with", confused},
         {"note", s.note}});
  }
  nlohmann::json cases = nlohmann::json::array();
  for (const CaseError& c : r.cases) {
    cases.push_back({{"label", c.label},
                     {"held_out", c.held_out},
                     {"measured_fault_hz", Num(c.measured_fault_hz)},
                     {"twin_before_hz", Num(c.twin_before_hz)},
                     {"twin_after_hz", Num(c.twin_after_hz)},
                     {"fault_frequency_error_before_pct", Num(c.error_before_pct)},
                     {"fault_frequency_error_after_pct", Num(c.error_after_pct)},
                     {"combined_before", Num(c.combined_before)},
                     {"combined_after", Num(c.combined_after)},
                     {"shaft_speed_rpm", Num(60.0 * c.shaft_speed_hz)},
                     {"radial_load_n", Num(c.radial_load_n)},
                     {"condition_source", c.condition_source}});
  }
  nlohmann::json added = nlohmann::json::array();
  for (EffectKind e : r.added) added.push_back(EffectName(e));
  nlohmann::json unexplained = nlohmann::json::array();
  for (TermGroup g : r.unexplained) unexplained.push_back(TermGroupName(g));
  return {{"schema_version", 1},
          {"provenance", prov},
          {"holdout", r.holdout_description},
          {"initial", {{"fit", ToJson(r.initial_fit)}, {"holdout", ToJson(r.initial_holdout)}}},
          {"steps", steps},
          {"final", {{"fit", ToJson(r.final_fit)}, {"holdout", ToJson(r.final_holdout)}}},
          {"added", added},
          {"records", cases},
          {"verdict", r.verdict.message},
          {"unexplained", unexplained},
          {"simulations", r.simulations},
          {"notes", r.notes}};
}

std::string MarkdownTable(const UpdateResult& r) {
  std::ostringstream os;
  os << "| step | effect | accepted | parameters (95% interval) | fault-freq err % fit | "
        "combined fit | fault-freq err % held-out | combined held-out |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  os << "| 0 | (declared twin) | | | " << F(r.initial_fit.fault_frequency_error_pct) << " | "
     << F(r.initial_fit.combined) << " | " << F(r.initial_holdout.fault_frequency_error_pct)
     << " | " << F(r.initial_holdout.combined) << " |\n";
  int i = 1;
  for (const Step& s : r.steps) {
    std::string params;
    for (const ParamEstimate& p : s.params) {
      params += (params.empty() ? "" : "; ") + p.name + " = " + F(p.value, "%.5g") + " [" +
                F(p.lower95, "%.5g") + ", " + F(p.upper95, "%.5g") + "] " + p.unit;
    }
    os << "| " << i++ << " | " << EffectName(s.effect) << " | " << (s.accepted ? "yes" : "no")
       << " | " << params << " | " << F(s.fit_before.fault_frequency_error_pct) << " → "
       << F(s.fit_after.fault_frequency_error_pct) << " | " << F(s.fit_before.combined) << " → "
       << F(s.fit_after.combined) << " | " << F(s.holdout_before.fault_frequency_error_pct) << " → "
       << F(s.holdout_after.fault_frequency_error_pct) << " | " << F(s.holdout_before.combined)
       << " → " << F(s.holdout_after.combined) << " |\n";
  }
  os << "\n| record | role | condition | measured line Hz | twin before Hz | twin after Hz | "
        "error before % | error after % |\n|---|---|---|---|---|---|---|---|\n";
  for (const CaseError& c : r.cases) {
    os << "| " << c.label << " | " << (c.held_out ? "held out" : "fit") << " | "
       << F(60.0 * c.shaft_speed_hz, "%.1f") << " rpm, " << F(c.radial_load_n, "%.0f") << " N ("
       << c.condition_source << ") | " << F(c.measured_fault_hz) << " | " << F(c.twin_before_hz)
       << " | " << F(c.twin_after_hz) << " | " << F(c.error_before_pct) << " | "
       << F(c.error_after_pct) << " |\n";
  }
  os << "\nHeld-out data: " << (r.holdout_description.empty() ? "none" : r.holdout_description)
     << "\n\n**Verdict: " << r.verdict.message << "**\n";
  for (const std::string& n : r.notes) os << "\n- " << n;
  os << "\n";
  return os.str();
}

void WriteReportDir(const UpdateResult& r, const std::filesystem::path& dir) {
  for (int after = 0; after < 2; ++after) {
    const Signature& twin = after ? r.twin_after : r.twin_before;
    PlotSeries meas{"measured", r.measured.ses_frequency_hz, r.measured.ses_amplitude, "#1f77b4"};
    PlotSeries tw{after ? "twin after update" : "declared twin", twin.ses_frequency_hz,
                  twin.ses_amplitude, "#d62728"};
    tw.dashed = true;
    PlotOptions po;
    po.title = std::string("Squared-envelope spectrum, ") + (after ? "after" : "before") +
               " the update (" + FamilyName(r.measured.context.family) + ")";
    po.x_label = "frequency [Hz]";
    po.y_label = "SES amplitude [unit^2]";
    po.log_y = true;
    for (const Line& l : r.measured.fault) {
      if (std::isfinite(l.frequency_hz)) {
        po.vertical_lines_x.push_back(l.expected_hz);
        po.vertical_line_labels.push_back("");
      }
    }
    WriteFileAtomic(dir / (after ? "envelope_after.svg" : "envelope_before.svg"),
                    RenderSvgPlot({meas, tw}, {}, po));
  }
  WriteFileAtomic(dir / "report.md",
                  "# update report\n\n" + MarkdownTable(r) +
                      "\n![before](envelope_before.svg)\n\n![after](envelope_after.svg)\n");
  WriteHtmlReport(dir / "report.md", Provenance{});  // Version and commit; the JSON has the rest.
}

}  // namespace bt::update
