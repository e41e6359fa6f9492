#include "calibrate/generate.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "calibrate/report.h"
#include "calibrate/twin_map.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common/provenance.h"
#include "ingest/catalog.h"
#include "ingest/write_recording.h"
#include "twin/simulate.h"

namespace bt::calibrate {
namespace {

// SplitMix64 finaliser: decorrelates per-snapshot seeds derived from (seed, index).
std::uint64_t MixSeed(std::uint64_t seed, long index) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * static_cast<std::uint64_t>(index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::string OtherChannel(const std::string& c) {
  return c == "horizontal" ? "vertical" : "horizontal";
}

}  // namespace

void RunPlan::Validate() const {
  base.Validate();
  if (!(sample_rate_hz > 0)) throw ConfigError("RunPlan::sample_rate_hz must be > 0");
  if (snapshot_length < 16)
    throw ConfigError("RunPlan::snapshot_length = " + std::to_string(snapshot_length) +
                      "; must be >= 16");
  if (indices.size() != times_s.size() || indices.size() != widths_m.size() || indices.empty())
    throw ConfigError("RunPlan: indices, times_s and widths_m must have the same, non-zero length");
  if (load_line_channel != "horizontal" && load_line_channel != "vertical")
    throw ConfigError("RunPlan::load_line_channel = '" + load_line_channel +
                      "'; must be horizontal or vertical");
  if (format != ingest::Format::kXjtu && format != ingest::Format::kFemto)
    throw ConfigError(std::string("twin runs are written in the xjtu or femto format, not '") +
                      ingest::FormatName(format) + "'");
  for (double w : widths_m)
    if (!(w >= 0) || !std::isfinite(w))
      throw ConfigError("RunPlan::widths_m holds a negative or non-finite width");
}

std::string SnapshotFileName(ingest::Format format, long index) {
  char buf[64];
  if (format == ingest::Format::kFemto)
    std::snprintf(buf, sizeof buf, "acc_%05ld.csv", index);
  else
    std::snprintf(buf, sizeof buf, "%ld.csv", index);
  return buf;
}

void WriteTwinRun(const RunPlan& plan, const std::filesystem::path& out_dir, std::uint64_t seed,
                  int threads, const Progress& progress,
                  const std::function<void(std::size_t, const ingest::Recording&)>& visit) {
  plan.Validate();
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw IoError("cannot create folder '" + out_dir.string() + "': " + ec.message());
  const std::size_t n = plan.indices.size();
  std::atomic<std::size_t> next{0};
  std::atomic<long> done{0};
  std::mutex mu;
  std::exception_ptr failure;
  auto worker = [&]() {
    for (;;) {
      const std::size_t k = next++;
      if (k >= n) return;
      {
        std::lock_guard<std::mutex> lock(mu);
        if (failure) return;
      }
      try {
        twin::TwinParameters p = plan.base;
        if (plan.widths_m[k] > 0) {
          p.defect.location = DefectLocationFor(plan.fault_family);
          p.defect.width_m = plan.widths_m[k];
          p.defect.depth_m = plan.growth_depth_m;
        } else {
          p.defect.location = twin::DefectLocation::kNone;
        }
        twin::SimOptions so;
        so.fs_hz = plan.sample_rate_hz;
        so.duration_s = plan.snapshot_length / plan.sample_rate_hz;
        so.discard_s = plan.settle_s;
        so.seed = MixSeed(seed, plan.indices[k]);
        const ingest::Recording sim = twin::Simulate(p, so);
        // Map the twin's load-line axis onto the file channel the rig loads along.
        ingest::Recording rec;
        rec.sample_rate_hz = sim.sample_rate_hz;
        rec.time_s = plan.times_s[k];
        rec.condition = sim.condition;
        rec.bearing = sim.bearing;
        rec.fault = sim.fault;
        const std::string file_ch[2] = {"horizontal", "vertical"};
        for (const std::string& fc : file_ch) {
          const std::string twin_ch = fc == plan.load_line_channel ? "vertical" : "horizontal";
          ingest::Channel c = sim.channels[sim.ChannelIndex(twin_ch)];
          c.name = fc;
          c.samples.resize(static_cast<std::size_t>(plan.snapshot_length), 0.0);
          rec.channels.push_back(std::move(c));
        }
        ingest::WriteRecording(out_dir / SnapshotFileName(plan.format, plan.indices[k]), rec,
                               plan.format);
        std::lock_guard<std::mutex> lock(mu);
        if (visit) visit(k, rec);
        progress.Step("twin snapshots written", ++done, static_cast<long>(n));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  const int t = std::max(1, std::min<int>(threads, static_cast<int>(n)));
  std::vector<std::thread> pool;
  for (int i = 1; i < t; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
}

void GenerateOptions::Validate() const {
  if (out_dir.empty()) throw ConfigError("GenerateOptions::out_dir is empty; give --out DIR");
  if (threads < 1 || threads > 64)
    throw ConfigError("GenerateOptions::threads = " + std::to_string(threads) +
                      "; must be in [1, 64]");
}

TrendComparison Generate(const Calibration& c, const GenerateOptions& options,
                         const Progress& progress, const std::string& command_line) {
  options.Validate();
  const auto& snaps = c.trend.snapshots;
  if (snaps.empty()) throw DataError("the calibration holds no snapshots to generate");
  RunPlan plan;
  plan.base = c.map.base;
  plan.fault_family = c.trend.fault_family;
  plan.growth_depth_m = c.map.growth_depth_m;
  plan.sample_rate_hz = c.trend.sample_rate_hz;
  plan.snapshot_length = c.trend.snapshot_length;
  plan.format = c.run.format;
  plan.load_line_channel =
      c.map.twin_channel == "vertical" ? c.indicator_channel : OtherChannel(c.indicator_channel);
  const double max_width = c.map.points.empty() ? 0.0 : c.map.points.back().width_m;
  for (const auto& s : snaps) {
    plan.indices.push_back(s.index);
    plan.times_s.push_back(s.time_s);
    // Healthy before the FPT, as calibrate assumes when it sets the noise from that stage.
    plan.widths_m.push_back(
        s.time_s < c.fpt_time_s ? 0.0 : std::min(DefectWidthAt(c, s.time_s), max_width));
  }
  TrendComparison cmp;
  cmp.channel = c.indicator_channel;
  const std::size_t n = snaps.size();
  cmp.time_s.resize(n);
  cmp.rms_twin_g.resize(n);
  cmp.rms_measured_g.resize(n);
  cmp.kurtosis_twin.resize(n);
  cmp.kurtosis_measured.resize(n);
  cmp.width_m = plan.widths_m;
  TrendOptions to;
  to.checksum_inputs = false;
  WriteTwinRun(plan, options.out_dir, options.seed, options.threads, progress,
               [&](std::size_t k, const ingest::Recording& rec) {
                 ingest::Recording r = rec;
                 r.bearing = c.run.bearing;
                 r.condition = c.run.condition;
                 const std::size_t ch = r.ChannelIndex(c.indicator_channel);
                 ingest::Recording one = r;
                 one.channels = {r.channels[ch]};
                 const ChannelFeatures f =
                     ComputeChannelFeatures(one, c.trend.fault_family, to).front();
                 const ChannelFeatures& m = snaps[k].Channel(c.indicator_channel);
                 cmp.time_s[k] = snaps[k].time_s;
                 cmp.rms_twin_g[k] = f.rms_g;
                 cmp.rms_measured_g[k] = m.rms_g;
                 cmp.kurtosis_twin[k] = f.kurtosis;
                 cmp.kurtosis_measured[k] = m.kurtosis;
               });
  double e = 0, ed = 0, ek = 0, kt = 0, km = 0;
  int nd = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double rel = std::fabs(cmp.rms_twin_g[k] - cmp.rms_measured_g[k]) / cmp.rms_measured_g[k];
    e += rel;
    if (k >= c.fpt.index) {
      ed += rel;
      ++nd;
    }
    ek += std::fabs(cmp.kurtosis_twin[k] - cmp.kurtosis_measured[k]);
    kt += cmp.kurtosis_twin[k];
    km += cmp.kurtosis_measured[k];
  }
  cmp.rms_mean_abs_error_pct = 100 * e / n;
  cmp.rms_degradation_error_pct = nd ? 100 * ed / nd : 0.0;
  cmp.kurtosis_mean_abs_error = ek / n;
  cmp.kurtosis_twin_mean = kt / n;
  cmp.kurtosis_measured_mean = km / n;
  Provenance prov;
  prov.command_line = command_line;
  prov.seed = options.seed;
  WriteGenerateReport(c, cmp, prov, options.out_dir);
  return cmp;
}

void SyntheticRun::Validate() const {
  if (num_snapshots < 2) throw ConfigError("SyntheticRun::num_snapshots must be >= 2");
  if (!(interval_s > 0)) throw ConfigError("SyntheticRun::interval_s must be > 0");
  if (!(initial_width_m > 0) || !(max_width_m >= initial_width_m))
    throw ConfigError("SyntheticRun: need 0 < initial_width_m <= max_width_m");
  if (!(noise_std_g >= 0)) throw ConfigError("SyntheticRun::noise_std_g must be >= 0");
  effects.Validate();
}

double SyntheticRun::WidthAt(double t_s) const {
  if (t_s < onset_s) return 0.0;
  return std::min(max_width_m, initial_width_m * std::exp(rate_per_s * (t_s - onset_s)));
}

RunSource WriteSyntheticRun(const SyntheticRun& spec, const std::filesystem::path& out_dir,
                            int threads, const Progress& progress) {
  spec.Validate();
  RunSource run;
  run.dataset = "synthetic";
  run.run_id = out_dir.filename().string();
  run.format = spec.format;
  run.folder = out_dir;
  run.bearing = ingest::CatalogBearing(spec.bearing_id);
  run.condition.shaft_speed_hz = spec.shaft_speed_hz;
  run.condition.radial_load_n = spec.radial_load_n;
  run.fault = spec.fault;
  run.synthetic = true;
  RunPlan plan;
  plan.base = TwinParametersForRun(run, nullptr);
  plan.base.noise.gaussian_std_g = spec.noise_std_g;
  plan.base.effects = spec.effects;
  plan.fault_family = FaultFamilyFor(spec.fault);
  plan.growth_depth_m = spec.growth_depth_m;
  plan.sample_rate_hz = spec.sample_rate_hz;
  plan.snapshot_length = spec.snapshot_length;
  plan.format = spec.format;
  plan.load_line_channel = "horizontal";
  for (long i = 0; i < spec.num_snapshots; ++i) {
    plan.indices.push_back(i + 1);
    plan.times_s.push_back(i * spec.interval_s);
    plan.widths_m.push_back(spec.WidthAt(i * spec.interval_s));
  }
  WriteTwinRun(plan, out_dir, spec.seed, threads, progress);
  run.notes.push_back("synthetic run written by the twin: no defect before " +
                      std::to_string(spec.onset_s) + " s, then width " +
                      std::to_string(spec.initial_width_m * 1e3) + " mm * exp(" +
                      std::to_string(spec.rate_per_s) + " /s * (t - onset)), capped at " +
                      std::to_string(spec.max_width_m * 1e3) + " mm");
  return run;
}

}  // namespace bt::calibrate
