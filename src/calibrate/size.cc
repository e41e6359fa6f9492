#include "calibrate/size.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>

#include "calibrate/feature_trend.h"
#include "calibrate/internal/pchip.h"
#include "calibrate/twin_map.h"
#include "common/atomic_file.h"
#include "common/data_root.h"
#include "common/error.h"
#include "common/html_report.h"
#include "common/parallel.h"
#include "common/robust_stats.h"
#include "common/svg_plot.h"
#include "ingest/catalog.h"
#include "ingest/read_recording.h"
#include "signal/envelope.h"
#include "signal/fault_frequencies.h"
#include "signal/spectrum.h"
#include "signal/time_stats.h"
#include "twin/simulate.h"

namespace bt::calibrate {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Floors of the per-feature scales (log units), as in the twin map's FeatureScales: one quiet
// feature must not dominate the distance.
constexpr double kFloorLogRms = 0.05, kFloorLogKurt = 0.1, kFloorLogSnr = 0.3;

std::string F(double v, int digits = 4) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

double SafeLog(double v) { return v > 0 && std::isfinite(v) ? std::log(v) : kNaN; }

double Percentile(std::vector<double> v, double q) {
  BT_DEMAND(!v.empty());
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const double u = pos - i;
  return i + 1 < v.size() ? v[i] + u * (v[i + 1] - v[i]) : v[i];
}

// Features of one segment, in the space the inversion measures distances in:
// log band RMS, log(kurt2 + 2) (Gaussian: log 2), log SES line SNR.
struct LogVec {
  double v[3] = {kNaN, kNaN, kNaN};
};

struct SegmentFeatures {
  double band_rms = kNaN, band_kurt2 = kNaN, snr = kNaN;
  LogVec Log() const { return {{SafeLog(band_rms), SafeLog(band_kurt2 + 2), SafeLog(snr)}}; }
};

SegmentFeatures MeasureSegment(std::span<const double> seg, double fs_hz, double low_hz,
                               double high_hz, double fault_hz) {
  signal::EnvelopeOptions eo;
  eo.band_low_hz = low_hz;
  eo.band_high_hz = high_hz;
  const std::vector<double> z2 = signal::ComputeSquaredEnvelope(seg, fs_hz, eo);
  double m2 = 0, m4 = 0;
  for (double v : z2) {
    m2 += v;
    m4 += v * v;
  }
  m2 /= z2.size();
  m4 /= z2.size();
  SegmentFeatures f;
  f.band_rms = std::sqrt(0.5 * m2);  // |z|² of a band tone A·cos is A², its mean square A²/2.
  f.band_kurt2 = m2 > 0 ? m4 / (m2 * m2) - 2 : kNaN;
  const signal::EnvelopeSpectrum ses = signal::ComputeEnvelopeSpectrum(seg, fs_hz, eo);
  const signal::SpectralPeak line = signal::FindPeak(ses, fault_hz, 0.02 * fault_hz);
  f.snr = line.found ? line.snr : kNaN;
  return f;
}

std::vector<SegmentFeatures> MeasureSegments(const std::vector<double>& x, double fs_hz,
                                             long length, double low_hz, double high_hz,
                                             double fault_hz) {
  std::vector<SegmentFeatures> out;
  for (std::size_t a = 0; a + length <= x.size(); a += length)
    out.push_back(MeasureSegment(std::span<const double>(x).subspan(a, length), fs_hz, low_hz,
                                 high_hz, fault_hz));
  return out;
}

SizeFeatures Summarise(const std::vector<SegmentFeatures>& segs, const std::vector<double>& x,
                       double fs_hz) {
  std::vector<double> r, k, s;
  for (const auto& f : segs) {
    r.push_back(f.band_rms);
    k.push_back(f.band_kurt2);
    s.push_back(f.snr);
  }
  SizeFeatures out;
  out.band_rms_g = FiniteMedian(r);
  out.band_kurtosis = FiniteMedian(k);
  out.fault_line_snr = FiniteMedian(s);
  out.kurtosis = signal::ComputeTimeStats(x).kurtosis;
  out.band_energy_share =
      identify::BandEnergyShares(x, fs_hz, {0.0, fs_hz / 6, fs_hz / 3, fs_hz / 2 + 1});
  return out;
}

// Mean log features of a set of segments (indices into segs).
LogVec MeanLog(const std::vector<LogVec>& segs, const std::vector<std::size_t>& pick) {
  LogVec out;
  for (int d = 0; d < 3; ++d) {
    double s = 0;
    int n = 0;
    for (std::size_t i : pick)
      if (std::isfinite(segs[i].v[d])) {
        s += segs[i].v[d];
        ++n;
      }
    out.v[d] = n ? s / n : kNaN;
  }
  return out;
}

LogVec MedianLog(const std::vector<LogVec>& segs, const std::vector<std::size_t>& pick) {
  LogVec out;
  for (int d = 0; d < 3; ++d) {
    std::vector<double> v;
    for (std::size_t i : pick) v.push_back(segs[i].v[d]);
    out.v[d] = FiniteMedian(v);
  }
  return out;
}

// Grid index position (fractional, in [0, n−1]) whose PCHIP-interpolated twin features are
// nearest to `measured` in the scaled distance.
double NearestOnGrid(const std::vector<LogVec>& grid, const LogVec& measured,
                     const double scale[3]) {
  const int n = static_cast<int>(grid.size());
  std::vector<double> slopes[3];
  for (int d = 0; d < 3; ++d) {
    std::vector<double> y;
    for (const auto& g : grid) y.push_back(g.v[d]);
    slopes[d] = internal::PchipSlopes(y);
  }
  constexpr int kSub = 100;
  double best = std::numeric_limits<double>::infinity(), best_pos = 0;
  for (int j = 0; j + 1 < n; ++j) {
    for (int s = 0; s <= kSub; ++s) {
      if (s == kSub && j + 2 < n) continue;
      const double u = double(s) / kSub;
      double num = 0;
      int used = 0;
      for (int d = 0; d < 3; ++d) {
        const double t =
            internal::Hermite(grid[j].v[d], grid[j + 1].v[d], slopes[d][j], slopes[d][j + 1], u);
        if (!std::isfinite(t) || !std::isfinite(measured.v[d])) continue;
        const double z = (measured.v[d] - t) / scale[d];
        num += z * z;
        ++used;
      }
      const double dist = used ? num / used : std::numeric_limits<double>::infinity();
      if (dist < best) {
        best = dist;
        best_pos = j + u;
      }
    }
  }
  return best_pos;
}

double WidthAt(const std::vector<double>& widths, double pos) {
  const int j = std::min(static_cast<int>(std::floor(pos)), static_cast<int>(widths.size()) - 2);
  const double u = pos - j;
  return std::exp(std::log(widths[j]) + u * (std::log(widths[j + 1]) - std::log(widths[j])));
}

std::string FaultName(ingest::FaultType f) {
  switch (f) {
    case ingest::FaultType::kOuterRace:
      return "outer";
    case ingest::FaultType::kInnerRace:
      return "inner";
    case ingest::FaultType::kBall:
      return "ball";
    default:
      return "";
  }
}

}  // namespace

void SizeOptions::Validate() const {
  structure.Validate();
  auto bad = [](const char* f, double v, const char* rule) {
    throw ConfigError(std::string("SizeOptions::") + f + " = " + F(v) + "; must be " + rule);
  };
  if (!(min_width_m > 0)) bad("min_width_m", min_width_m, "> 0");
  if (!(max_width_m > min_width_m)) bad("max_width_m", max_width_m, "> min_width_m");
  if (num_widths < 3 || num_widths > 50) bad("num_widths", num_widths, "in [3, 50]");
  if (!(depth_m > 0)) bad("depth_m", depth_m, "> 0");
  if (!(simulated_s > 0)) bad("simulated_s", simulated_s, "> 0");
  if (!(settle_s >= 0)) bad("settle_s", settle_s, ">= 0");
  if (replicates < 1 || replicates > 20) bad("replicates", replicates, "in [1, 20]");
  if (!(segment_periods >= 4)) bad("segment_periods", segment_periods, ">= 4");
  if (bootstrap < 20 || bootstrap > 100000) bad("bootstrap", bootstrap, "in [20, 100000]");
  if (jobs < 0 || jobs > 1024) bad("jobs", jobs, "in [0, 1024] (0: every core)");
}

SizeResult EstimateDefectSize(const std::vector<double>& x, double fs_hz, twin::TwinParameters base,
                              ingest::FaultType fault, const SizeOptions& options,
                              const Progress& progress) {
  options.Validate();
  SizeResult r;
  r.fault = FaultName(fault);
  if (r.fault.empty())
    throw ConfigError(std::string("size: fault '") + ingest::FaultTypeName(fault) +
                      "' cannot be sized; give outer, inner or ball");
  r.fault_family = FaultFamilyFor(fault);
  const signal::FaultFrequencies ff =
      signal::ComputeFaultFrequencies(base.geometry, base.operating.shaft_speed_hz);
  r.fault_frequency_hz = r.fault_family == "bpfo"   ? ff.bpfo_hz
                         : r.fault_family == "bpfi" ? ff.bpfi_hz
                                                    : ff.bsf_2x_hz;
  const double f = r.fault_frequency_hz;
  const long length = std::lround(options.segment_periods * fs_hz / f);
  if (static_cast<long>(x.size()) < 2 * length)
    throw DataError("size: the record has " + std::to_string(x.size()) + " samples; at least " +
                    std::to_string(2 * length) + " (two segments of " + F(options.segment_periods) +
                    " fault periods) are needed");

  // 1. Structure.
  identify::StructureOptions so = options.structure;
  if (so.line_spacing_hz == 0) so.line_spacing_hz = f;
  if (so.min_band_hz == 0) so.min_band_hz = 4 * f;
  r.structure = identify::IdentifyStructure(x, fs_hz, so);
  progress.Report("size: resonance " + F(r.structure.resonance_hz) + " Hz, damping " +
                  F(r.structure.damping_ratio, 3) + ", band " + F(r.structure.band_low_hz) + "–" +
                  F(r.structure.band_high_hz) + " Hz, noise floor " +
                  F(r.structure.noise_std_g, 3) + " g");
  // Sized anyway (the features are still compared in that band), but said.
  if (!r.structure.identified)
    r.notes.push_back("the record shows no clear resonance (fit at " + F(r.structure.resonance_hz) +
                      " Hz, ζ " + F(r.structure.damping_ratio, 3) + ", peak/floor " +
                      F(r.structure.peak_to_floor, 3) +
                      (r.structure.resonance_at_search_edge ? ", on the edge of "
                                                              "its search range"
                                                            : "") +
                      "): the estimate rests on a guessed structure");
  base.defect.location = twin::DefectLocation::kNone;
  identify::ApplyStructure(r.structure, &base);
  const double lo = r.structure.band_low_hz, hi = r.structure.band_high_hz;

  // 2. The measured segments.
  const std::vector<SegmentFeatures> mseg = MeasureSegments(x, fs_hz, length, lo, hi, f);
  r.segments = static_cast<int>(mseg.size());
  r.measured = Summarise(mseg, x, fs_hz);
  std::vector<LogVec> mlog;
  for (const auto& s : mseg) mlog.push_back(s.Log());
  double scale[3];
  const double floors[3] = {kFloorLogRms, kFloorLogKurt, kFloorLogSnr};
  for (int d = 0; d < 3; ++d) {
    std::vector<double> v, dev;
    for (const auto& l : mlog) v.push_back(l.v[d]);
    const double m = FiniteMedian(v);
    for (double e : v)
      if (std::isfinite(e)) dev.push_back(std::fabs(e - m));
    const double spread = 1.4826 * FiniteMedian(dev);
    scale[d] = std::isfinite(spread) ? std::max(spread, floors[d]) : floors[d];
  }

  // 3. The twin over the width grid.
  std::vector<double> widths;
  for (int i = 0; i < options.num_widths; ++i)
    widths.push_back(options.min_width_m * std::pow(options.max_width_m / options.min_width_m,
                                                    double(i) / (options.num_widths - 1)));
  widths.erase(std::remove_if(widths.begin(), widths.end(),
                              [&](double w) { return w >= 0.95 * base.geometry.ball_diameter_m; }),
               widths.end());
  if (widths.size() < 3)
    throw ConfigError("size: fewer than 3 grid widths lie below 0.95 × the ball diameter");
  auto simulate = [&](double width_m, std::uint64_t seed) {
    twin::TwinParameters p = base;
    p.defect.location = DefectLocationFor(r.fault_family);
    p.defect.width_m = width_m;
    p.defect.depth_m = options.depth_m;
    twin::SimOptions sim;
    sim.fs_hz = fs_hz;
    sim.duration_s = options.simulated_s;
    sim.discard_s = options.settle_s;
    sim.seed = seed;
    const ingest::Recording rec = twin::Simulate(p, sim);
    return rec.channels[rec.ChannelIndex("vertical")]
        .samples;  // The load line (docs/calibration.md).
  };
  // Every (width, replicate) twin is independent (seed from both, never the thread): they run
  // on options.jobs threads into their own slots and are gathered in order below.
  const std::size_t reps = static_cast<std::size_t>(options.replicates);
  std::vector<std::vector<double>> ys(widths.size() * reps);
  std::vector<std::vector<SegmentFeatures>> seg_sets(ys.size());
  std::atomic<long> done{0};
  ParallelFor(ys.size(), ResolveJobs(options.jobs), [&](std::size_t i) {
    const std::size_t j = i / reps;
    const int rep = static_cast<int>(i % reps);
    ys[i] = simulate(widths[j], options.seed + 1000 * rep + j);
    seg_sets[i] = MeasureSegments(ys[i], fs_hz, length, lo, hi, f);
    if (seg_sets[i].empty())
      throw ConfigError("size: SizeOptions::simulated_s is shorter than one segment (" +
                        F(length / fs_hz) + " s)");
    progress.Step("size: twin grid", ++done, static_cast<long>(ys.size()));
  });
  std::vector<std::vector<LogVec>> tlog(widths.size());
  for (std::size_t j = 0; j < widths.size(); ++j) {
    std::vector<SegmentFeatures> all;
    for (std::size_t rep = 0; rep < reps; ++rep) {
      const auto& segs = seg_sets[j * reps + rep];
      all.insert(all.end(), segs.begin(), segs.end());
      for (const auto& s : segs) tlog[j].push_back(s.Log());
    }
    const std::vector<double>& first = ys[j * reps];
    SizeGridPoint g;
    g.width_m = widths[j];
    g.felt_depth_m = FeltDepth(base.geometry, widths[j], options.depth_m);
    g.twin = Summarise(all, first, fs_hz);
    r.grid.push_back(g);
  }

  // 4. Inversion, then the bootstrap over measured and twin segments.
  auto all_of = [](std::size_t n) {
    std::vector<std::size_t> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = i;
    return v;
  };
  std::vector<LogVec> grid;
  for (const auto& t : tlog) grid.push_back(MeanLog(t, all_of(t.size())));
  const double pos = NearestOnGrid(grid, MedianLog(mlog, all_of(mlog.size())), scale);
  r.defect_width_m = WidthAt(widths, pos);
  r.saturated = pos <= 1e-9 || pos >= widths.size() - 1 - 1e-9;
  std::mt19937_64 rng(options.seed);
  auto resample = [&](std::size_t n) {
    std::vector<std::size_t> v(n);
    for (auto& i : v)
      i = static_cast<std::size_t>(rng() % n);  // Portable, unlike the distributions.
    return v;
  };
  std::vector<double> boot;
  for (int b = 0; b < options.bootstrap; ++b) {
    const LogVec m = MedianLog(mlog, resample(mlog.size()));
    std::vector<LogVec> g;
    for (const auto& t : tlog) g.push_back(MeanLog(t, resample(t.size())));
    boot.push_back(WidthAt(widths, NearestOnGrid(g, m, scale)));
  }
  r.lower95_m = std::min(r.defect_width_m, Percentile(boot, 0.025));
  r.upper95_m = std::max(r.defect_width_m, Percentile(boot, 0.975));
  if (r.saturated)
    r.notes.push_back("the estimate lies at an end of the width grid (" + F(widths.front() * 1e3) +
                      "–" + F(widths.back() * 1e3) +
                      " mm): the twin does not reach the measured features "
                      "inside it");

  // 5. The twin at the estimate, for the comparison and the level check.
  const std::vector<double> y = simulate(r.defect_width_m, options.seed + 999);
  r.twin_at_estimate = Summarise(MeasureSegments(y, fs_hz, length, lo, hi, f), y, fs_hz);
  r.twin = base;
  r.twin.defect.location = DefectLocationFor(r.fault_family);
  r.twin.defect.width_m = r.defect_width_m;
  r.twin.defect.depth_m = options.depth_m;
  {
    twin::TwinParameters p = r.twin;
    p.noise.gaussian_std_g = 0;
    twin::SimOptions sim;
    sim.fs_hz = fs_hz;
    sim.duration_s = options.simulated_s;
    sim.discard_s = options.settle_s;
    sim.seed = options.seed + 999;
    const ingest::Recording rec = twin::Simulate(p, sim);
    r.level_match_gain = identify::MatchBandGain(rec.channels[rec.ChannelIndex("vertical")].samples,
                                                 x, fs_hz, lo, hi, r.structure.noise_std_g);
  }
  progress.Report("size: defect width " + F(r.defect_width_m * 1e3) + " mm, 95% [" +
                  F(r.lower95_m * 1e3) + ", " + F(r.upper95_m * 1e3) + "] mm; level-match gain " +
                  F(r.level_match_gain));
  return r;
}

nlohmann::json SizeToJson(const SizeResult& r, const Provenance& pv) {
  using nlohmann::json;
  auto features = [](const SizeFeatures& f) {
    auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    return json{{"band_rms_g", num(f.band_rms_g)},
                {"band_kurtosis", num(f.band_kurtosis)},
                {"fault_line_snr", num(f.fault_line_snr)},
                {"kurtosis", num(f.kurtosis)},
                {"band_energy_share", f.band_energy_share}};
  };
  const auto& s = r.structure;
  json grid = json::array();
  for (const auto& g : r.grid)
    grid.push_back({{"width_mm", g.width_m * 1e3},
                    {"felt_depth_mm", g.felt_depth_m * 1e3},
                    {"twin", features(g.twin)}});
  json inputs = json::array();
  for (const auto& in : pv.inputs) inputs.push_back({{"path", in.path}, {"sha256", in.sha256}});
  return json{
      {"schema_version", "bearingtwin.size/1"},
      {"fault", r.fault},
      {"fault_family", r.fault_family},
      {"fault_frequency_hz", r.fault_frequency_hz},
      {"defect_width_mm", r.defect_width_m * 1e3},
      {"lower95_mm", r.lower95_m * 1e3},
      {"upper95_mm", r.upper95_m * 1e3},
      {"saturated", r.saturated},
      {"structure", identify::StructureToJson(s)},
      {"level_match_gain", r.level_match_gain},
      {"radial_load_n", r.twin.operating.radial_load_n},
      {"shaft_speed_hz", r.twin.operating.shaft_speed_hz},
      {"segments", r.segments},
      {"measured", features(r.measured)},
      {"twin_at_estimate", features(r.twin_at_estimate)},
      {"grid", grid},
      {"notes", r.notes},
      {"provenance",
       {{"tool", pv.tool},
        {"version", pv.version},
        {"git_commit", pv.git_commit},
        {"command_line", pv.command_line},
        {"seed", pv.seed ? json(*pv.seed) : json(nullptr)},
        {"inputs", inputs}}},
  };
}

SizeResult RunSizeJob(const SizeJob& job) {
  const Progress progress(job.quiet);
  fs::path file;
  ingest::Format format;
  std::string channel = job.channel;
  ingest::BearingGeometry bearing;
  ingest::FaultType fault = ingest::FaultType::kUnknown;
  double rpm = job.rpm;
  std::vector<std::string> notes;
  if (!job.dataset.empty()) {
    const auto root = ResolveDataRoot(job.data_root);
    const ingest::RecordSpec spec =
        ingest::ResolveRecord(job.dataset, job.record_id, root ? *root : fs::path("."));
    ingest::RequireRecordData(spec);
    file = spec.file;
    format = spec.format;
    bearing = spec.bearing;
    fault = spec.fault;
    if (channel.empty()) channel = spec.channel;
    if (rpm == 0) rpm = spec.condition.shaft_speed_hz * 60;  // Replaced by the file's own below.
  } else {
    if (job.file.empty()) throw ConfigError("give --dataset NAME RECORD or --file F");
    if (job.format.empty())
      throw ConfigError("--file needs --format (cwru, xjtu, femto, ims, paderborn)");
    if (job.bearing.empty()) throw ConfigError("--file needs --bearing (one of the catalog ids)");
    if (job.fault.empty()) throw ConfigError("--file needs --fault (outer, inner or ball)");
    file = job.file;
    format = ingest::ParseFormat(job.format);
    bearing = ingest::CatalogBearing(job.bearing);
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw DataError("'" + file.string() + "': no such file");
  }
  if (!job.fault.empty()) fault = ingest::ParseFaultType(job.fault);
  if (fault == ingest::FaultType::kNone || fault == ingest::FaultType::kUnknown)
    throw ConfigError("'" + file.string() +
                      "': the record is listed as healthy or its fault is unknown; "
                      "give --fault outer, inner or ball");

  ingest::ReadOptions ro;
  ro.channel = channel;
  const ingest::Recording rec = ingest::ReadRecording(file, format, ro);
  if (rec.channels.empty()) throw DataError("'" + file.string() + "': no channel to size");
  const ingest::Channel& ch = rec.channels.front();
  if (job.rpm == 0 && rec.condition.shaft_speed_hz > 0) rpm = rec.condition.shaft_speed_hz * 60;
  if (!(rpm > 0))
    throw DataError("'" + file.string() + "': no shaft speed in the file; give --rpm");

  RunSource run;
  run.bearing = bearing;
  run.condition.shaft_speed_hz = rpm / 60.0;
  twin::TwinParameters base = TwinParametersForRun(run, &notes);
  if (job.load_n) {
    base.operating.radial_load_n = *job.load_n;
  } else if (rec.condition.radial_load_n > 0) {
    base.operating.radial_load_n = rec.condition.radial_load_n;
  } else {
    // TwinParametersForRun took the run's (unknown, 0) load; the parameter set's is the one
    // its structure was identified at (Ruan et al.: 900 N for the 6205).
    const std::string set = ParameterSetId(bearing.id);
    base.operating.radial_load_n = twin::DefaultTwinParameters(set).operating.radial_load_n;
    notes.push_back("no radial load given or recorded: assumed " + F(base.operating.radial_load_n) +
                    " N, the load of the '" + set + "' parameter set (docs/size.md)");
  }
  progress.Report("size: '" + file.string() + "' channel " + ch.name + ", " +
                  F(rec.sample_rate_hz, 6) + " Hz, " + F(rpm, 6) + " rpm, load " +
                  F(base.operating.radial_load_n) + " N, fault " + ingest::FaultTypeName(fault));
  SizeResult r =
      EstimateDefectSize(ch.samples, rec.sample_rate_hz, base, fault, job.options, progress);
  r.notes.insert(r.notes.begin(), notes.begin(), notes.end());

  Provenance pv;
  pv.command_line = job.command_line;
  pv.seed = job.options.seed;
  pv.inputs.push_back({file.string(), Sha256File(file)});
  if (!job.json_out.empty()) WriteFileAtomic(job.json_out, SizeToJson(r, pv).dump(2) + "\n");
  if (!job.report_dir.empty()) WriteSizeReport(r, pv, job.report_dir);
  if (!job.print_summary) return r;
  std::cout << "size: " << file.filename().string() << " " << r.fault << " defect width "
            << F(r.defect_width_m * 1e3) << " mm, 95% [" << F(r.lower95_m * 1e3) << ", "
            << F(r.upper95_m * 1e3) << "] mm" << (r.saturated ? " (at the grid's end)" : "") << "\n"
            << "  structure: resonance " << F(r.structure.resonance_hz) << " Hz, damping "
            << F(r.structure.damping_ratio, 3) << ", noise floor " << F(r.structure.noise_std_g, 3)
            << " g, level-match gain " << F(r.level_match_gain) << "\n";
  if (!job.json_out.empty()) std::cout << "  wrote " << job.json_out.string() << "\n";
  return r;
}

void WriteSizeReport(const SizeResult& r, const Provenance& provenance,
                     const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  // The twin's response over the width grid, each feature against the measured level: where the
  // measured line crosses the twin's curve is the estimate.
  PlotSeries twin_rms{"twin band RMS [g]", {}, {}, "#d62728", true};
  PlotSeries twin_snr{"twin fault-line SNR / 10", {}, {}, "#2ca02c", true};
  for (const SizeGridPoint& p : r.grid) {
    twin_rms.x.push_back(p.width_m * 1e3);
    twin_rms.y.push_back(p.twin.band_rms_g);
    twin_snr.x.push_back(p.width_m * 1e3);
    twin_snr.y.push_back(p.twin.fault_line_snr / 10);
  }
  const double w0 = twin_rms.x.empty() ? 0.0 : twin_rms.x.front();
  const double w1 = twin_rms.x.empty() ? 1.0 : twin_rms.x.back();
  PlotSeries meas_rms{"measured band RMS [g]",
                      {w0, w1},
                      {r.measured.band_rms_g, r.measured.band_rms_g},
                      "#d62728",
                      false,
                      true};
  PlotSeries meas_snr{"measured fault-line SNR / 10",
                      {w0, w1},
                      {r.measured.fault_line_snr / 10, r.measured.fault_line_snr / 10},
                      "#2ca02c",
                      false,
                      true};
  PlotOptions o;
  o.title = "Twin size response in the identified band (" + r.fault + " defect)";
  o.x_label = "defect width [mm]";
  o.y_label = "feature";
  o.vertical_lines_x = {r.lower95_m * 1e3, r.defect_width_m * 1e3, r.upper95_m * 1e3};
  o.vertical_line_labels = {"lower 95%", "estimate", "upper 95%"};
  WriteFileAtomic(dir / "size_response.svg",
                  RenderSvgPlot({twin_rms, meas_rms, twin_snr, meas_snr}, {}, o));

  std::ostringstream md;
  md << "# Size report: " << r.fault << " defect, " << r.fault_family << " "
     << F(r.fault_frequency_hz) << " Hz\n\n"
     << "| item | value |\n|---|---|\n"
     << "| defect width | " << F(r.defect_width_m * 1e3) << " mm, 95% [" << F(r.lower95_m * 1e3)
     << ", " << F(r.upper95_m * 1e3) << "] mm" << (r.saturated ? " (at the grid's end)" : "")
     << " |\n"
     << "| structure | resonance " << F(r.structure.resonance_hz) << " Hz, damping "
     << F(r.structure.damping_ratio, 3) << ", noise floor " << F(r.structure.noise_std_g, 3) << " g"
     << (r.structure.identified ? "" : " (not identified: defaults kept)") << " |\n"
     << "| level-match gain at the estimate | " << F(r.level_match_gain) << " |\n"
     << "| segments | " << r.segments << " |\n\n"
     << "## Measured and twin features\n\n"
     << "| | band RMS [g] | band kurtosis | fault-line SNR | kurtosis |\n|---|---|---|---|---|\n"
     << "| measured | " << F(r.measured.band_rms_g) << " | " << F(r.measured.band_kurtosis) << " | "
     << F(r.measured.fault_line_snr) << " | " << F(r.measured.kurtosis) << " |\n"
     << "| twin at the estimate | " << F(r.twin_at_estimate.band_rms_g) << " | "
     << F(r.twin_at_estimate.band_kurtosis) << " | " << F(r.twin_at_estimate.fault_line_snr)
     << " | " << F(r.twin_at_estimate.kurtosis) << " |\n\n"
     << "## Twin size response\n\n![size response](size_response.svg)\n\n"
     << "| width [mm] | felt depth [µm] | band RMS [g] | band kurtosis | fault-line SNR |\n"
     << "|---|---|---|---|---|\n";
  for (const SizeGridPoint& p : r.grid)
    md << "| " << F(p.width_m * 1e3) << " | " << F(p.felt_depth_m * 1e6) << " | "
       << F(p.twin.band_rms_g) << " | " << F(p.twin.band_kurtosis) << " | "
       << F(p.twin.fault_line_snr) << " |\n";
  if (!r.notes.empty()) {
    md << "\n## Notes\n\n";
    for (const auto& n : r.notes) md << "- " << n << "\n";
  }
  md << "\nProvenance: bearingtwin " << provenance.version << ", commit " << provenance.git_commit
     << ", `" << provenance.command_line << "`.\n";
  WriteFileAtomic(dir / "report.md", md.str());
  WriteHtmlReport(dir / "report.md", provenance);
}

}  // namespace bt::calibrate
