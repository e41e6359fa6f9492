#include "calibrate/twin_map.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "calibrate/internal/pchip.h"
#include "common/error.h"
#include "common/parallel.h"
#include "common/robust_stats.h"
#include "ingest/catalog.h"
#include "twin/simulate.h"

namespace bt::calibrate {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double SafeLog(double v) { return v > 0 && std::isfinite(v) ? std::log(v) : kNaN; }

// Feature vector in the space the inversion measures distances in.
struct LogFeatures {
  double log_rms = kNaN, log_peak = kNaN, log_kurtosis = kNaN, log_snr = kNaN;
};

LogFeatures ToLog(double rms, double peak, double kurtosis, double snr) {
  return {SafeLog(rms), SafeLog(peak), SafeLog(kurtosis), SafeLog(snr)};
}

LogFeatures Lerp(const LogFeatures& a, const LogFeatures& b, double u) {
  auto l = [u](double x, double y) { return x + u * (y - x); };
  return {l(a.log_rms, b.log_rms), l(a.log_peak, b.log_peak), l(a.log_kurtosis, b.log_kurtosis),
          l(a.log_snr, b.log_snr)};
}

using internal::Hermite;
using internal::PchipSlopes;

double RobustSpread(const std::vector<double>& v) {
  const double m = FiniteMedian(v);
  std::vector<double> dev;
  for (double x : v)
    if (std::isfinite(x)) dev.push_back(std::fabs(x - m));
  return 1.4826 * FiniteMedian(dev);
}

}  // namespace

void GrowthPath::Validate() const {
  auto bad = [](const std::string& f, double v, const std::string& rule) {
    throw ConfigError("GrowthPath::" + f + " = " + std::to_string(v) + "; must be " + rule);
  };
  if (!(min_width_m > 0)) bad("min_width_m", min_width_m, "> 0");
  if (!(max_width_m > min_width_m)) bad("max_width_m", max_width_m, "> min_width_m");
  if (num_sizes < 3 || num_sizes > 200) bad("num_sizes", num_sizes, "in [3, 200]");
  if (!(depth_m > 0)) bad("depth_m", depth_m, "> 0");
}

std::vector<double> GrowthPath::Widths() const {
  std::vector<double> w{0.0};
  for (int i = 0; i < num_sizes; ++i)
    w.push_back(min_width_m * std::pow(max_width_m / min_width_m, double(i) / (num_sizes - 1)));
  return w;
}

void TwinMapOptions::Validate() const {
  path.Validate();
  if (twin_channel != "vertical" && twin_channel != "horizontal")
    throw ConfigError("TwinMapOptions::twin_channel = '" + twin_channel +
                      "'; must be 'vertical' or 'horizontal'");
  if (!(min_simulated_s > 0))
    throw ConfigError("TwinMapOptions::min_simulated_s = " + std::to_string(min_simulated_s) +
                      "; must be > 0");
  if (!(settle_s >= 0))
    throw ConfigError("TwinMapOptions::settle_s = " + std::to_string(settle_s) + "; must be >= 0");
  if (jobs < 0 || jobs > 1024)
    throw ConfigError("TwinMapOptions::jobs = " + std::to_string(jobs) +
                      "; must be in [0, 1024] (0: every core)");
}

void InversionWeights::Validate() const {
  for (double w : {rms, peak, kurtosis, fault_line})
    if (!(w >= 0)) throw ConfigError("InversionWeights: every weight must be >= 0");
  if (!(rms + peak + kurtosis + fault_line > 0))
    throw ConfigError("InversionWeights: at least one weight must be > 0");
}

std::string ParameterSetId(const std::string& bearing_id) {
  return bearing_id == "6203" || bearing_id == "uer204" ? bearing_id : "6205";
}

twin::TwinParameters TwinParametersForRun(const RunSource& run, std::vector<std::string>* notes) {
  twin::TwinParameters p;
  const std::string& id = run.bearing.id;
  if (id == ParameterSetId(id)) {
    p = twin::DefaultTwinParameters(id);
  } else {
    p = twin::DefaultTwinParameters("6205");
    p.contact.ball_stiffness_n_per_m1_5 = 0;  // Harris, from this bearing's geometry.
    if (notes)
      notes->push_back("bearing '" + id +
                       "' has no twin parameter set: the 6205 structure "
                       "(Ruan et al.) is used with this bearing's geometry and K_b from Harris");
  }
  p.geometry = run.bearing;
  p.operating.shaft_speed_hz = run.condition.shaft_speed_hz;
  p.operating.speed_profile = twin::SpeedProfile::kConstant;
  p.operating.radial_load_n = run.condition.radial_load_n;
  p.operating.load_ramp_s = 0;
  p.defect.location = twin::DefectLocation::kNone;
  p.noise.gaussian_std_g = 0;
  p.noise.bandlimited_psd_g2_per_hz = 0;
  return p;
}

twin::DefectLocation DefectLocationFor(const std::string& family) {
  if (family == "bpfi") return twin::DefectLocation::kInnerRace;
  if (family == "bsf_2x") return twin::DefectLocation::kBall;
  return twin::DefectLocation::kOuterRace;
}

double FeltDepth(const ingest::BearingGeometry& g, double width_m, double depth_m) {
  const double r = 0.5 * g.ball_diameter_m;
  const double half = std::min(0.5 * width_m, r);
  return std::min(depth_m, r - std::sqrt(r * r - half * half));
}

TwinMap BuildTwinMap(twin::TwinParameters base, double fs_hz, long window_samples,
                     double healthy_rms_g, const std::string& fault_family,
                     const TwinMapOptions& options, const Progress& progress) {
  options.Validate();
  if (!(fs_hz > 0) || window_samples < 16)
    throw ConfigError("BuildTwinMap: fs_hz must be > 0 and window_samples >= 16");
  if (!(healthy_rms_g > 0) || !std::isfinite(healthy_rms_g))
    throw DataError("the healthy-stage RMS is " + std::to_string(healthy_rms_g) +
                    " g; cannot calibrate the twin's noise to it");
  TwinMap map;
  map.twin_channel = options.twin_channel;
  map.fault_family = fault_family;
  map.sample_rate_hz = fs_hz;
  map.window_samples = window_samples;
  const double window_s = window_samples / fs_hz;
  map.growth_depth_m = options.path.depth_m;
  map.windows = std::max(1, static_cast<int>(std::ceil(options.min_simulated_s / window_s)));

  auto simulate = [&](const twin::TwinParameters& p, std::uint64_t seed) {
    twin::SimOptions so;
    so.fs_hz = fs_hz;
    so.duration_s = map.windows * window_s;
    so.discard_s = options.settle_s;
    so.seed = seed;
    return twin::Simulate(p, so);
  };
  auto window_features = [&](const ingest::Recording& rec) {
    const std::size_t ch = rec.ChannelIndex(options.twin_channel);
    std::vector<double> lr, lp, lk, ls;
    TrendOptions to;
    to.checksum_inputs = false;
    for (int w = 0; w < map.windows; ++w) {
      ingest::Recording win;
      win.sample_rate_hz = rec.sample_rate_hz;
      win.bearing = rec.bearing;
      win.condition = rec.condition;
      const auto& s = rec.channels[ch].samples;
      const std::size_t a = static_cast<std::size_t>(w) * window_samples;
      if (a + window_samples > s.size()) break;
      win.channels.push_back({options.twin_channel, "g",
                              std::vector<double>(s.begin() + a, s.begin() + a + window_samples)});
      const ChannelFeatures f = ComputeChannelFeatures(win, fault_family, to).front();
      lr.push_back(SafeLog(f.rms_g));
      lp.push_back(SafeLog(f.peak_g));
      lk.push_back(SafeLog(f.kurtosis));
      ls.push_back(SafeLog(f.fault_line_snr));
    }
    auto mean = [](const std::vector<double>& v) {
      double s = 0;
      int n = 0;
      for (double x : v)
        if (std::isfinite(x)) {
          s += x;
          ++n;
        }
      return n ? s / n : kNaN;
    };
    TwinMapPoint pt;
    pt.rms_g = std::exp(mean(lr));
    pt.peak_g = std::exp(mean(lp));
    pt.kurtosis = std::exp(mean(lk));
    pt.fault_line_snr = std::exp(mean(ls));
    return pt;
  };

  // 1. Noise: the healthy twin without noise, then σ to match the measured healthy RMS.
  base.defect.location = twin::DefectLocation::kNone;
  base.noise.gaussian_std_g = 0;
  base.noise.bandlimited_psd_g2_per_hz = 0;
  {
    const ingest::Recording rec = simulate(base, options.seed);
    const auto& s = rec.channels[rec.ChannelIndex(options.twin_channel)].samples;
    double ss = 0;
    for (double v : s) ss += v * v;
    map.healthy_deterministic_rms_g = std::sqrt(ss / std::max<std::size_t>(1, s.size()));
  }
  const double det = map.healthy_deterministic_rms_g;
  if (det < healthy_rms_g) {
    map.noise_std_g = std::sqrt(healthy_rms_g * healthy_rms_g - det * det);
  } else {
    map.noise_std_g = 0.05 * healthy_rms_g;
    map.notes.push_back("the noiseless healthy twin (" + std::to_string(det) +
                        " g RMS) already exceeds the measured healthy RMS (" +
                        std::to_string(healthy_rms_g) + " g); noise set to 5% of the latter");
  }
  base.noise.gaussian_std_g = map.noise_std_g;
  map.base = base;

  // 2. The grid along the growth path: a coarse pass over the whole path finds where the map
  // stops being one-to-one, then a fine pass covers that range with the full number of sizes.
  auto run_grid = [&](const std::vector<double>& widths, const std::string& stage) {
    // The sizes are independent (seed from j, never the thread): options.jobs threads, each
    // point into its own slot.
    std::vector<TwinMapPoint> points(widths.size());
    std::atomic<long> done{0};
    ParallelFor(widths.size(), ResolveJobs(options.jobs), [&](std::size_t j) {
      twin::TwinParameters p = base;
      if (widths[j] > 0) {
        p.defect.location = DefectLocationFor(fault_family);
        p.defect.width_m = widths[j];
        p.defect.depth_m = options.path.depth_m;
      }
      TwinMapPoint pt = window_features(simulate(p, options.seed + 1000 + j));
      pt.width_m = widths[j];
      pt.depth_m = widths[j] > 0 ? FeltDepth(base.geometry, widths[j], options.path.depth_m) : 0.0;
      points[j] = pt;
      progress.Step("calibrate: twin map, " + stage, ++done, static_cast<long>(widths.size()));
    });
    return points;
  };
  // In this model the RMS stops growing once the spall is so wide that the ball loses contact
  // gradually (the entry ramp lengthens with the width): the one-to-one range ends at the first
  // size after which the RMS falls by more than 10% (noise moves neighbours by about 1%).
  auto peak_of = [](const std::vector<TwinMapPoint>& pts) {
    std::size_t peak = 0;
    for (std::size_t j = 1; j < pts.size(); ++j) {
      if (pts[j].rms_g > pts[peak].rms_g)
        peak = j;
      else if (pts[j].rms_g < 0.9 * pts[peak].rms_g)
        break;
    }
    return std::max<std::size_t>(peak, 1);
  };
  // A spall cannot be wider than the ball that rolls over it (the twin rejects it).
  std::vector<double> coarse;
  for (double w : options.path.Widths())
    if (w < 0.95 * base.geometry.ball_diameter_m) coarse.push_back(w);
  const std::vector<TwinMapPoint> first = run_grid(coarse, "coarse pass");
  const std::size_t peak = peak_of(first);
  const double top = first[peak].width_m;
  if (peak + 1 < first.size())
    map.notes.push_back("the twin's RMS peaks at a width of about " + std::to_string(top * 1e3) +
                        " mm and falls beyond it; the map ends there");
  GrowthPath fine = options.path;
  fine.max_width_m = top;
  map.points = fine.max_width_m > fine.min_width_m ? run_grid(fine.Widths(), "fine pass") : first;
  map.points.resize(std::min(map.points.size(), peak_of(map.points) + 1));
  return map;
}

FeatureScales HealthyScales(const std::vector<ChannelFeatures>& healthy) {
  std::vector<double> r, p, k, s;
  for (const auto& f : healthy) {
    r.push_back(SafeLog(f.rms_g));
    p.push_back(SafeLog(f.peak_g));
    k.push_back(SafeLog(f.kurtosis));
    s.push_back(SafeLog(f.fault_line_snr));
  }
  FeatureScales floor;  // The defaults are the floors.
  FeatureScales out;
  auto pick = [](double spread, double fl) {
    return std::isfinite(spread) ? std::max(spread, fl) : fl;
  };
  out.log_rms = pick(RobustSpread(r), floor.log_rms);
  out.log_peak = pick(RobustSpread(p), floor.log_peak);
  out.log_kurtosis = pick(RobustSpread(k), floor.log_kurtosis);
  out.log_snr = pick(RobustSpread(s), floor.log_snr);
  return out;
}

Inversion InvertFeatures(const TwinMap& map, const ChannelFeatures& m, const FeatureScales& sc,
                         const InversionWeights& w) {
  w.Validate();
  BT_DEMAND(map.points.size() >= 2);
  const LogFeatures meas = ToLog(m.rms_g, m.peak_g, m.kurtosis, m.fault_line_snr);
  std::vector<LogFeatures> grid;
  for (const auto& p : map.points)
    grid.push_back(ToLog(p.rms_g, p.peak_g, p.kurtosis, p.fault_line_snr));

  auto distance = [&](const LogFeatures& t) {
    double num = 0, wsum = 0;
    auto add = [&](double weight, double a, double b, double scale) {
      if (weight <= 0 || !std::isfinite(a) || !std::isfinite(b)) return;
      const double z = (a - b) / scale;
      num += weight * z * z;
      wsum += weight;
    };
    add(w.rms, meas.log_rms, t.log_rms, sc.log_rms);
    add(w.peak, meas.log_peak, t.log_peak, sc.log_peak);
    add(w.kurtosis, meas.log_kurtosis, t.log_kurtosis, sc.log_kurtosis);
    add(w.fault_line, meas.log_snr, t.log_snr, sc.log_snr);
    return wsum > 0 ? num / wsum : std::numeric_limits<double>::infinity();
  };

  // Points 1.. lie on a geometric grid, i.e. uniform in log width: interpolate there with
  // PCHIP in (log width, log feature); from the healthy point to the first size, with lines.
  const int last = static_cast<int>(grid.size()) - 1;
  auto column = [&](double LogFeatures::*f) {
    std::vector<double> y;
    for (int k = 1; k <= last; ++k) y.push_back(grid[k].*f);
    std::vector<double> m = PchipSlopes(y);
    m.insert(m.begin(), kNaN);
    return m;
  };
  const std::vector<double> m_rms = column(&LogFeatures::log_rms),
                            m_peak = column(&LogFeatures::log_peak),
                            m_kurt = column(&LogFeatures::log_kurtosis),
                            m_snr = column(&LogFeatures::log_snr);
  auto at = [&](int j, double u) {
    if (j == 0) return Lerp(grid[0], grid[1], u);
    return LogFeatures{
        Hermite(grid[j].log_rms, grid[j + 1].log_rms, m_rms[j], m_rms[j + 1], u),
        Hermite(grid[j].log_peak, grid[j + 1].log_peak, m_peak[j], m_peak[j + 1], u),
        Hermite(grid[j].log_kurtosis, grid[j + 1].log_kurtosis, m_kurt[j], m_kurt[j + 1], u),
        Hermite(grid[j].log_snr, grid[j + 1].log_snr, m_snr[j], m_snr[j + 1], u)};
  };
  constexpr int kSub = 100;  // Sub-steps between grid points.
  Inversion best;
  best.distance = std::numeric_limits<double>::infinity();
  double best_u = 0;
  for (int j = 0; j < last; ++j) {
    for (int s = 0; s <= kSub; ++s) {
      if (s == kSub && j + 1 < last) continue;  // The next segment starts there.
      const double u = double(s) / kSub;
      const double d = distance(at(j, u));
      if (d < best.distance) {
        best.distance = d;
        best_u = j + u;
      }
    }
  }
  const int j = std::min(static_cast<int>(std::floor(best_u)), last - 1);
  const double u = best_u - j;
  const double w0 = map.points[j].width_m, w1 = map.points[j + 1].width_m;
  // Widths are geometric on the grid: interpolate log width, except from the healthy point.
  best.width_m = (w0 > 0) ? std::exp(std::log(w0) + u * (std::log(w1) - std::log(w0))) : u * w1;
  best.depth_m =
      best.width_m > 0 ? FeltDepth(map.base.geometry, best.width_m, map.growth_depth_m) : 0;
  best.saturated = best_u >= last - 1e-9;
  return best;
}

}  // namespace bt::calibrate
