#include "update/internal/evaluator.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

#include "common/parallel.h"
#include "twin/simulate.h"

namespace bt::update::internal {

int Model::num_params() const {
  int k = 0;
  for (const auto& v : values) k += static_cast<int>(v.size());
  return k;
}

Model Model::With(EffectKind e, const std::vector<double>& v) const {
  Model m = *this;
  m.effects.push_back(e);
  m.values.push_back(v);
  return m;
}

Metrics ToMetrics(const Residual& r, int num_params) {
  Metrics m;
  m.fault_frequency_error_pct = r.fault_frequency_error_pct;
  m.combined = r.combined();
  auto groups_rms = [&](std::initializer_list<TermGroup> gs) {
    double s = 0;
    int n = 0;
    for (const Term& t : r.terms) {
      if (std::find(gs.begin(), gs.end(), t.group) == gs.end()) continue;
      s += t.value * t.value;
      ++n;
    }
    return n > 0 ? std::sqrt(s / n) : std::numeric_limits<double>::quiet_NaN();
  };
  m.envelope = groups_rms({TermGroup::kFaultFrequency, TermGroup::kFaultLevel,
                           TermGroup::kFaultFloor, TermGroup::kSideband});
  m.raw_lines =
      groups_rms({TermGroup::kShaftFrequency, TermGroup::kShaftLevel, TermGroup::kElectricalLine});
  m.spectral_distance = groups_rms({TermGroup::kBandEnergy});
  m.resonance = groups_rms({TermGroup::kResonance});
  m.rms_error_pct = r.rms_error_pct;
  m.kurtosis_error_pct = r.kurtosis_error_pct;
  m.crest_error_pct = r.crest_error_pct;
  m.num_terms = static_cast<int>(r.terms.size());
  const double n = std::max(1.0, static_cast<double>(r.terms.size()));
  m.aic = n * std::log(std::max(r.rss(), 1e-12) / n) + 2.0 * num_params;
  return m;
}

std::vector<double> Difference(const Residual& a, const Residual& b) {
  std::vector<double> d(a.terms.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = a.terms[i].value - b.terms[i].value;
  return d;
}

double Cosine(const std::vector<double>& a, const std::vector<double>& b) {
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    ab += a[i] * b[i];
    aa += a[i] * a[i];
    bb += b[i] * b[i];
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
}

Prepared Evaluator::Prepare(const Case& c) const {
  Prepared p;
  p.c = &c;
  SignatureContext ctx;
  ctx.shaft_speed_hz = c.declared.operating.shaft_speed_hz;
  ctx.family = c.family;
  TwinFamilyLines(c.declared, c.family, &ctx.fault_fundamental_hz, &ctx.sideband_spacing_hz);
  ChooseBand(c.samples, c.fs_hz, ctx.fault_fundamental_hz, o_.signature, &ctx.band_low_hz,
             &ctx.band_high_hz);
  ctx.line_candidates_hz = MakeLineCandidates(c.fs_hz, ctx, o_.signature);
  p.measured = ComputeSignature(c.samples, c.fs_hz, ctx, o_.signature);
  return p;
}

Signature Evaluator::TwinSignature(const Prepared& p, const Model& m) const {
  return TwinSignature(p, m, o_.seed);
}

Signature Evaluator::TwinSignature(const Prepared& p, const Model& m, std::uint64_t seed) const {
  const twin::TwinParameters params = ApplyEffects(p.c->declared, m.effects, m.values);
  twin::SimOptions so;
  so.duration_s = o_.twin_duration_s;
  so.discard_s = o_.twin_discard_s;
  so.fs_hz = p.c->fs_hz;
  so.seed = seed;
  const ingest::Recording rec = twin::Simulate(params, so);
  ++*sims_;  // atomic: Eval runs twins on several threads.
  SignatureContext ctx = p.measured.context;
  ctx.shaft_speed_hz = params.operating.shaft_speed_hz;
  TwinFamilyLines(params, p.c->family, &ctx.fault_fundamental_hz, &ctx.sideband_spacing_hz);
  return ComputeSignature(rec.channels[rec.ChannelIndex(o_.twin_channel)].samples, p.c->fs_hz, ctx,
                          o_.signature);
}

Residual Evaluator::Eval(const std::vector<Prepared>& ps, const Model& m) const {
  return Eval(ps, m, o_.seed);
}

Residual Evaluator::Eval(const std::vector<Prepared>& ps, const Model& m, std::uint64_t seed,
                         int replicates) const {
  if (replicates <= 0) replicates = o_.twin_replicates;
  // Every (case, replicate) twin is independent: they run on o_.jobs threads into their own
  // slots and are averaged in order, so the result does not depend on the thread count.
  const std::size_t per_case = static_cast<std::size_t>(replicates);
  std::vector<Residual> reps(ps.size() * per_case);
  ParallelFor(reps.size(), ResolveJobs(o_.jobs), [&](std::size_t i) {
    const Prepared& p = ps[i / per_case];
    const int r = static_cast<int>(i % per_case);
    reps[i] = ComputeResidual(p.measured, TwinSignature(p, m, ReplicateSeed(seed, r)), o_.residual);
  });
  std::vector<Residual> parts;
  for (std::size_t c = 0; c < ps.size(); ++c) {
    parts.push_back(AverageResiduals(
        std::vector<Residual>(reps.begin() + c * per_case, reps.begin() + (c + 1) * per_case)));
  }
  return Concatenate(parts);
}

std::uint64_t Evaluator::ReplicateSeed(std::uint64_t seed, int r) {
  return seed + static_cast<std::uint64_t>(r) * 0xD1B54A32D192ED03ULL;
}

}  // namespace bt::update::internal
