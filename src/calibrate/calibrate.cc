#include "calibrate/calibrate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "ingest/read_recording.h"
#include "twin/simulate.h"

namespace bt::calibrate {
namespace {

constexpr double kStandardGravity = 9.80665;  // g → m/s², the paper's unit for A(t).
constexpr std::size_t kMinIdentifySamples = 2048;
// Spalls the twin is probed with before its resonator is moved, and how close two resonances
// must be to count as one mode (the identification itself scatters by about 1%).
constexpr double kProbeWidths_m[] = {0.2e-3, 0.5e-3, 1.0e-3};
constexpr double kSameModeFraction = 0.05;

double MedianOf(std::vector<double> v) {
  BT_DEMAND(!v.empty());
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Median of the last 10% over the median of the first 20% of a series.
double RiseFactor(const std::vector<double>& x) {
  const std::size_t n = x.size();
  const std::size_t head = std::max<std::size_t>(1, n / 5), tail = std::max<std::size_t>(1, n / 10);
  const double a = MedianOf(std::vector<double>(x.begin(), x.begin() + head));
  const double b = MedianOf(std::vector<double>(x.end() - tail, x.end()));
  return a > 0 ? b / a : 0.0;
}

// Fits the law to (t, y), or throws SolverError naming what was being fitted.
fit::DegradationFit FitLaw(const std::vector<double>& t, const std::vector<double>& y,
                           fit::FitOptions o, const std::string& unit, const std::string& what) {
  o.value_unit = unit;
  fit::DegradationFit f = fit::FitDegradation(t, y, o);
  if (!f.usable)
    throw SolverError("the degradation law could not be fitted to " + what + ": " + f.message);
  return f;
}

std::string Fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// Identifies the structure on the snapshot with the largest indicator RMS from the FPT on (the
// one whose impacts ring the structure hardest) and applies it to `base` when the record shows
// a resonance. The map calibrates its own noise, so only the resonance and damping are taken.
void IdentifyRunStructure(const RunSource& run, const CalibrateOptions& options,
                          const Progress& progress, Calibration* c, twin::TwinParameters* base) {
  const auto& snaps = c->trend.snapshots;
  std::size_t best = c->fpt.index;
  for (std::size_t i = c->fpt.index; i < snaps.size(); ++i)
    if (c->indicator_g[i] > c->indicator_g[best]) best = i;
  c->structure_snapshot = snaps[best].file;
  ingest::ReadOptions ro;
  ro.channel = c->indicator_channel;
  ro.max_rows = options.trend.max_rows;
  const ingest::Recording rec =
      ingest::ReadRecording(run.folder / snaps[best].file, run.format, ro);
  const auto& x = rec.channels.front().samples;
  // The kurtogram needs 256 samples, and a resonance fit a few hundred bins: an XJTU-SY
  // excerpt of ~400 rows is too short for either.
  if (x.size() < kMinIdentifySamples) {
    c->notes.push_back("structure not identified: snapshot '" + snaps[best].file + "' has only " +
                       std::to_string(x.size()) + " samples (at least " +
                       std::to_string(kMinIdentifySamples) +
                       " are needed); the parameter set's resonator is kept");
    return;
  }
  identify::StructureOptions so = options.structure;
  if (so.line_spacing_hz == 0) so.line_spacing_hz = c->trend.fault_frequency_hz;
  if (so.min_band_hz == 0) so.min_band_hz = 4 * c->trend.fault_frequency_hz;
  c->structure = identify::IdentifyStructure(x, rec.sample_rate_hz, so);
  const identify::IdentifiedStructure& s = *c->structure;
  progress.Report("calibrate: structure from '" + snaps[best].file + "': resonance " +
                  Fmt(s.resonance_hz) + " Hz, damping " + Fmt(s.damping_ratio) + ", peak/floor " +
                  Fmt(s.peak_to_floor) + (s.identified ? "" : " (not a clear resonance)"));
  if (!s.identified) {
    c->notes.push_back("structure: snapshot '" + snaps[best].file +
                       "' shows no clear resonance (peak/floor " + Fmt(s.peak_to_floor) +
                       "); the parameter set's resonator is kept");
    return;
  }
  // A resonance the parameter set's twin already shows is not the resonator's to move: probe
  // the twin at the run's condition with spalls across the growth path and identify on it.
  for (double width_m : kProbeWidths_m) {
    twin::TwinParameters probe = *base;
    probe.defect.location = DefectLocationFor(c->trend.fault_family);
    probe.defect.width_m = width_m;
    probe.defect.depth_m = options.twin_map.path.depth_m;
    twin::SimOptions sim;
    sim.fs_hz = rec.sample_rate_hz;
    sim.duration_s = x.size() / rec.sample_rate_hz;
    sim.discard_s = options.twin_map.settle_s;
    sim.seed = options.seed;
    const ingest::Recording t = twin::Simulate(probe, sim);
    const identify::IdentifiedStructure own = identify::IdentifyStructure(
        t.channels[t.ChannelIndex(options.twin_map.twin_channel)].samples, rec.sample_rate_hz, so);
    if (own.identified &&
        std::fabs(own.resonance_hz - s.resonance_hz) <= kSameModeFraction * s.resonance_hz) {
      c->notes.push_back("structure: the identified mode " + Fmt(s.resonance_hz) +
                         " Hz is one the twin already "
                         "has (" +
                         Fmt(own.resonance_hz) + " Hz with a " + Fmt(width_m * 1e3) +
                         " mm spall); the parameter set's resonator is kept");
      return;
    }
  }
  twin::TwinParameters p = *base;
  identify::ApplyStructure(s, &p);
  base->structure = p.structure;
  c->structure_applied = true;
  c->notes.push_back("structure: the twin's resonator is set to the identified mode " +
                     Fmt(s.resonance_hz) + " Hz (ζ " + Fmt(s.damping_ratio) + ") from snapshot '" +
                     snaps[best].file + "'");
}

}  // namespace

void CalibrateOptions::Validate() const {
  if (min_snapshots < 4)
    throw ConfigError("CalibrateOptions::min_snapshots = " + std::to_string(min_snapshots) +
                      "; must be >= 4");
  if (min_degradation_points < 3)
    throw ConfigError("CalibrateOptions::min_degradation_points = " +
                      std::to_string(min_degradation_points) + "; must be >= 3");
  if (!(min_rise_factor > 1))
    throw ConfigError("CalibrateOptions::min_rise_factor = " + Fmt(min_rise_factor) +
                      "; must be > 1");
  trend.Validate();
  fpt.Validate();
  indicator_fit.Validate();
  defect_fit.Validate();
  structure.Validate();
  twin_map.Validate();
  weights.Validate();
}

double DefectWidthAt(const Calibration& c, double t_s) {
  return std::max(0.0, fit::Evaluate(c.defect_law, t_s - c.fpt_time_s));
}

Calibration Calibrate(const RunSource& run, const CalibrateOptions& options,
                      const Progress& progress) {
  options.Validate();
  run.Validate();
  Calibration c;
  c.run = run;
  c.notes = run.notes;
  c.trend = ExtractFeatureTrend(run, options.trend, progress);
  for (const auto& w : c.trend.warnings) c.notes.push_back("reader: " + w);
  const auto& snaps = c.trend.snapshots;
  const std::string where = "'" + run.folder.string() + "'";
  if (static_cast<long>(snaps.size()) < options.min_snapshots)
    throw DataError(where + ": only " + std::to_string(snaps.size()) +
                    " snapshots; calibration needs at least " +
                    std::to_string(options.min_snapshots));
  for (std::size_t i = 1; i < snaps.size(); ++i)
    if (!(snaps[i].time_s > snaps[i - 1].time_s))
      throw DataError(where + ": snapshot times are not increasing: '" + snaps[i - 1].file +
                      "' at " + Fmt(snaps[i - 1].time_s) + " s is followed by '" + snaps[i].file +
                      "' at " + Fmt(snaps[i].time_s) + " s");

  // Health indicator: the RMS of the channel that rises most, unless one is named.
  const auto& channels = snaps.front().channels;
  double best_rise = -1;
  for (const auto& ch : channels) {
    std::vector<double> r;
    for (const auto& s : snaps) r.push_back(s.Channel(ch.channel).rms_g);
    const double rise = RiseFactor(r);
    if (options.channel.empty() ? rise > best_rise : ch.channel == options.channel) {
      best_rise = rise;
      c.indicator_channel = ch.channel;
      c.indicator_g = r;
    }
  }
  if (c.indicator_channel.empty())
    throw ConfigError("channel '" + options.channel + "' is not in the run (snapshot '" +
                      snaps.front().file + "')");
  if (best_rise < options.min_rise_factor)
    throw DataError(where + ": the trend is flat: the RMS of channel '" + c.indicator_channel +
                    "' rises by a factor of only " + Fmt(best_rise) +
                    " from the first 20% to the last 10% of the run (at least " +
                    Fmt(options.min_rise_factor) + " is needed to fit a degradation law)");

  // First predicting time.
  c.fpt = fit::DetectFpt(c.indicator_g, options.fpt);
  if (!c.fpt.found)
    throw DataError(where + ": no first predicting time: the RMS of channel '" +
                    c.indicator_channel + "' never leaves its healthy band (" + c.fpt.rule + ")");
  const std::size_t n = snaps.size(), k0 = c.fpt.index;
  if (static_cast<int>(n - k0) < options.min_degradation_points)
    throw DataError(where + ": the FPT is at snapshot '" + snaps[k0].file + "', leaving only " +
                    std::to_string(n - k0) + " snapshots of degradation (at least " +
                    std::to_string(options.min_degradation_points) + " are needed)");
  c.fpt_time_s = snaps[k0].time_s;
  double ss = 0;
  for (std::size_t i = 0; i < k0; ++i) ss += c.indicator_g[i] * c.indicator_g[i];
  c.healthy_rms_g = std::sqrt(ss / std::max<std::size_t>(1, k0));
  progress.Report("calibrate: FPT at snapshot " + snaps[k0].file + " (t = " + Fmt(c.fpt_time_s) +
                  " s), healthy RMS " + Fmt(c.healthy_rms_g) + " g, indicator channel '" +
                  c.indicator_channel + "'");

  // The paper's law on the indicator, from the FPT on.
  {
    std::vector<double> t, y;
    for (std::size_t i = k0; i < n; ++i) {
      t.push_back(snaps[i].time_s - c.fpt_time_s);
      y.push_back(c.indicator_g[i] * kStandardGravity);
    }
    c.indicator_law = FitLaw(t, y, options.indicator_fit, "m/s^2", "the RMS trend");
  }

  // Structure from the data, then the twin map at the run's condition, then d(t).
  twin::TwinParameters base = TwinParametersForRun(run, &c.notes);
  if (options.identify_structure) IdentifyRunStructure(run, options, progress, &c, &base);
  TwinMapOptions mo = options.twin_map;
  mo.seed = options.seed;
  c.map = BuildTwinMap(base, c.trend.sample_rate_hz, c.trend.snapshot_length, c.healthy_rms_g,
                       c.trend.fault_family, mo, progress);
  for (const auto& note : c.map.notes) c.notes.push_back("twin map: " + note);
  std::vector<ChannelFeatures> healthy;
  for (std::size_t i = 0; i < k0; ++i) healthy.push_back(snaps[i].Channel(c.indicator_channel));
  const FeatureScales scales = HealthyScales(healthy);
  std::vector<double> t, d;
  int saturated = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Inversion inv =
        InvertFeatures(c.map, snaps[i].Channel(c.indicator_channel), scales, options.weights);
    DefectPoint p;
    p.index = snaps[i].index;
    p.time_s = snaps[i].time_s;
    p.width_m = inv.width_m;
    p.depth_m = inv.depth_m;
    p.distance = inv.distance;
    p.saturated = inv.saturated;
    saturated += inv.saturated;
    p.used_in_fit = i >= k0 && inv.width_m > 0 && !inv.saturated;
    if (p.used_in_fit) {
      t.push_back(p.time_s - c.fpt_time_s);
      d.push_back(p.width_m);
    }
    c.defect.push_back(p);
  }
  if (saturated > 0)
    c.notes.push_back(std::to_string(saturated) +
                      " snapshot(s) lie beyond the largest defect of the "
                      "twin map (" +
                      Fmt(c.map.points.back().width_m * 1e3) +
                      " mm); they are left out of the d(t) fit");
  if (static_cast<int>(t.size()) < options.min_degradation_points)
    throw SolverError("the defect trajectory has only " + std::to_string(t.size()) +
                      " usable points after the FPT (at least " +
                      std::to_string(options.min_degradation_points) +
                      " are needed): the twin map does not reproduce the measured indicators");
  c.defect_law = FitLaw(t, d, options.defect_fit, "m", "the defect trajectory");
  c.defect_r_squared = c.defect_law.r_squared;
  c.provenance.seed = options.seed;
  for (const auto& s : snaps)
    c.provenance.inputs.push_back({(run.folder / s.file).string(), s.sha256});
  return c;
}

}  // namespace bt::calibrate
