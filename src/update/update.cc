#include "update/update.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

#include "common/error.h"
#include "twin/simulate.h"

namespace bt::update {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// χ²₁ 95% quantile: the profile-likelihood interval is {θ : n·ln(RSS(θ)/RSS*) <= 3.84}.
constexpr double kChi2_95 = 3.841458820694124;

struct Model {
  std::vector<EffectKind> effects;
  std::vector<std::vector<double>> values;
  int num_params() const {
    int k = 0;
    for (const auto& v : values) k += static_cast<int>(v.size());
    return k;
  }
  Model With(EffectKind e, const std::vector<double>& v) const {
    Model m = *this;
    m.effects.push_back(e);
    m.values.push_back(v);
    return m;
  }
};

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
    return n > 0 ? std::sqrt(s / n) : kNaN;
  };
  m.envelope = groups_rms({TermGroup::kFaultFrequency, TermGroup::kFaultLevel,
                           TermGroup::kFaultFloor, TermGroup::kSideband});
  m.raw_lines = groups_rms({TermGroup::kShaftFrequency, TermGroup::kShaftLevel,
                            TermGroup::kElectricalLine});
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

// The measured side of a case: its signature in its own kurtogram band.
struct Prepared {
  const Case* c = nullptr;
  Signature measured;
};

class Evaluator {
 public:
  Evaluator(const UpdateOptions& o, long* sims) : o_(o), sims_(sims) {}

  Prepared Prepare(const Case& c) const {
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

  Signature TwinSignature(const Prepared& p, const Model& m) const {
    return TwinSignature(p, m, o_.seed);
  }
  Signature TwinSignature(const Prepared& p, const Model& m, std::uint64_t seed) const {
    const twin::TwinParameters params = ApplyEffects(p.c->declared, m.effects, m.values);
    twin::SimOptions so;
    so.duration_s = o_.twin_duration_s;
    so.discard_s = o_.twin_discard_s;
    so.fs_hz = p.c->fs_hz;
    so.seed = seed;
    const ingest::Recording rec = twin::Simulate(params, so);
    ++*sims_;
    SignatureContext ctx = p.measured.context;
    ctx.shaft_speed_hz = params.operating.shaft_speed_hz;
    TwinFamilyLines(params, p.c->family, &ctx.fault_fundamental_hz, &ctx.sideband_spacing_hz);
    return ComputeSignature(rec.channels[rec.ChannelIndex(o_.twin_channel)].samples, p.c->fs_hz,
                            ctx, o_.signature);
  }

  Residual Eval(const std::vector<Prepared>& ps, const Model& m) const {
    return Eval(ps, m, o_.seed);
  }
  Residual Eval(const std::vector<Prepared>& ps, const Model& m, std::uint64_t seed,
                int replicates = 0) const {
    if (replicates <= 0) replicates = o_.twin_replicates;
    std::vector<Residual> parts;
    for (const Prepared& p : ps) {
      std::vector<Residual> reps;
      for (int r = 0; r < replicates; ++r) {
        reps.push_back(ComputeResidual(p.measured, TwinSignature(p, m, ReplicateSeed(seed, r)),
                                       o_.residual));
      }
      parts.push_back(AverageResiduals(reps));
    }
    return Concatenate(parts);
  }

  // Replicate r of a seed; replicate 0 is the seed itself.
  static std::uint64_t ReplicateSeed(std::uint64_t seed, int r) {
    return seed + static_cast<std::uint64_t>(r) * 0xD1B54A32D192ED03ULL;
  }

 private:
  const UpdateOptions& o_;
  long* sims_;
};

// Golden-section search for the minimum of f on [lo, hi] with `evals` evaluations; also
// evaluates `x0` (the data-driven estimate) and returns the best point seen.
double GoldenSearch(const std::function<double(double)>& f, double lo, double hi, double x0,
                    int evals, double* best_f) {
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double best_x = x0, fb = f(x0);
  auto track = [&](double x) {
    const double v = f(x);
    if (v < fb) {
      fb = v;
      best_x = x;
    }
    return v;
  };
  double a = lo, b = hi;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = track(c), fd = track(d);
  for (int i = 2; i < evals; ++i) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = track(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = track(d);
    }
  }
  *best_f = fb;
  return best_x;
}

// Bounded derivative-free minimisation in the box (NLopt BOBYQA on coordinates scaled to
// [0, 1]); returns the best point seen, whatever NLopt's return code.
std::vector<double> BoxSearch(const std::function<double(const std::vector<double>&)>& f,
                              const std::vector<double>& lo, const std::vector<double>& hi,
                              std::vector<double> x0, int evals, double* best_f) {
  const std::size_t n = x0.size();
  std::vector<double> best = x0;
  double fb = std::numeric_limits<double>::infinity();
  auto unscale = [&](const std::vector<double>& u) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = lo[i] + std::clamp(u[i], 0.0, 1.0) * (hi[i] - lo[i]);
    return x;
  };
  std::function<double(const std::vector<double>&)> obj = [&](const std::vector<double>& u) {
    const std::vector<double> x = unscale(u);
    const double v = f(x);
    if (v < fb) {
      fb = v;
      best = x;
    }
    return v;
  };
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = (x0[i] - lo[i]) / (hi[i] - lo[i]);
  try {
    nlopt::opt opt(n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA, static_cast<unsigned>(n));
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_maxeval(evals);
    opt.set_xtol_rel(1e-3);
    opt.set_initial_step(0.15);
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* data) {
          return (*static_cast<std::function<double(const std::vector<double>&)>*>(data))(x);
        },
        &obj);
    double fv = 0;
    opt.optimize(u, fv);
  } catch (const std::exception&) {
    // Roundoff-limited or max-eval stops are fine: keep the best point seen.
  }
  *best_f = fb;
  return best;
}

// Student-t 0.975 quantile for n - 1 degrees of freedom (n >= 2); 1.96 beyond the table.
double StudentT975(int n) {
  static const double kT[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262,
                              2.228,  2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101,
                              2.093,  2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052,
                              2.048,  2.045, 2.042};
  const int dof = n - 1;
  if (dof < 1) return kNaN;
  return dof <= 30 ? kT[dof - 1] : 1.96 + 2.4 / dof;
}

// Parametric bootstrap of one effect's parameters (docs/update.md §3.5). Each replicate
// simulates pseudo-measured records, as long as the fit records, from the updated twin with a
// fresh seed, and refits the effect against a single-seed twin with another fresh seed, with
// the other effects held. The spread of the refits includes both realisations, measured and
// twin; with one twin seed instead of twin_replicates it errs on the wide side.
std::vector<std::vector<double>> Bootstrap(const Evaluator& ev, const UpdateProblem& problem,
                                           const Model& model, EffectKind effect,
                                           const std::vector<double>& v,
                                           const std::vector<double>& lo,
                                           const std::vector<double>& hi, const UpdateOptions& o) {
  const Model trial = model.With(effect, v);
  std::vector<std::vector<double>> out;
  for (int b = 0; b < o.bootstrap_replicates; ++b) {
    const std::uint64_t measured_seed = o.seed + 0x2545F4914F6CDD1DULL * (2 * b + 1);
    const std::uint64_t twin_seed = o.seed + 0x2545F4914F6CDD1DULL * (2 * b + 2);
    std::vector<Case> pseudo;
    pseudo.reserve(problem.fit.size());  // Prepared points into it.
    for (const Case& c : problem.fit) {
      Case pc = c;
      twin::SimOptions so;
      so.duration_s = static_cast<double>(c.samples.size()) / c.fs_hz;
      so.discard_s = o.twin_discard_s;
      so.fs_hz = c.fs_hz;
      so.seed = measured_seed;
      const ingest::Recording rec =
          twin::Simulate(ApplyEffects(c.declared, trial.effects, trial.values), so);
      const std::vector<double>& x = rec.channels[rec.ChannelIndex(o.twin_channel)].samples;
      pc.samples.assign(x.begin(), x.begin() + static_cast<long>(std::min(x.size(), c.samples.size())));
      pc.label = c.label + " (bootstrap " + std::to_string(b + 1) + ")";
      pseudo.push_back(std::move(pc));
    }
    std::vector<Prepared> pp;
    for (const Case& c : pseudo) pp.push_back(ev.Prepare(c));
    auto rss_at = [&](const std::vector<double>& x) {
      return ev.Eval(pp, model.With(effect, x), twin_seed).rss();
    };
    double fb = 0;
    std::vector<double> w = v;
    if (v.size() == 1) {
      w[0] = GoldenSearch([&](double x) { return rss_at({x}); }, lo[0], hi[0], v[0],
                          o.bootstrap_evaluations, &fb);
    } else {
      w = BoxSearch(rss_at, lo, hi, v, o.bootstrap_evaluations, &fb);
    }
    out.push_back(w);
  }
  return out;
}

}  // namespace

void UpdateOptions::Validate() const {
  signature.Validate();
  residual.Validate();
  auto reject = [](const char* field, double v, const char* rule) {
    std::ostringstream os;
    os << "UpdateOptions::" << field << " = " << v << "; must be " << rule;
    throw ConfigError(os.str());
  };
  if (!(twin_duration_s >= 0.2 && twin_duration_s <= 60))
    reject("twin_duration_s", twin_duration_s, "in [0.2, 60]");
  if (!(twin_discard_s >= 0 && twin_discard_s <= 10))
    reject("twin_discard_s", twin_discard_s, "in [0, 10]");
  if (twin_channel != "vertical" && twin_channel != "horizontal")
    throw ConfigError("UpdateOptions::twin_channel = '" + twin_channel +
                      "'; must be vertical or horizontal");
  if (max_steps < 0 || max_steps > 9) reject("max_steps", max_steps, "in [0, 9]");
  if (!(min_holdout_improvement >= 0 && min_holdout_improvement < 1))
    reject("min_holdout_improvement", min_holdout_improvement, "in [0, 1)");
  if (!(min_aic_drop >= 0)) reject("min_aic_drop", min_aic_drop, ">= 0");
  if (ranking_evaluations < 3) reject("ranking_evaluations", ranking_evaluations, ">= 3");
  if (refit_evaluations < 3) reject("refit_evaluations", refit_evaluations, ">= 3");
  if (profile_evaluations < 1) reject("profile_evaluations", profile_evaluations, ">= 1");
  if (twin_replicates < 1 || twin_replicates > 64)
    reject("twin_replicates", twin_replicates, "in [1, 64]");
  if (ranking_replicates < 1 || ranking_replicates > twin_replicates)
    reject("ranking_replicates", ranking_replicates, "in [1, twin_replicates]");
  if (bootstrap_replicates != 0 && (bootstrap_replicates < 3 || bootstrap_replicates > 1000))
    reject("bootstrap_replicates", bootstrap_replicates, "0 or in [3, 1000]");
  if (bootstrap_evaluations < 3) reject("bootstrap_evaluations", bootstrap_evaluations, ">= 3");
  if (!(identifiability_cosine > 0 && identifiability_cosine <= 1))
    reject("identifiability_cosine", identifiability_cosine, "in (0, 1]");
}

twin::TwinParameters DeclaredTwin(const ingest::Recording& rec, ingest::FaultType fault,
                                  double resonator_frequency_hz) {
  const std::string id = rec.bearing.id;
  twin::TwinParameters p =
      twin::DefaultTwinParameters(id == "6203" || id == "uer204" ? id : std::string("6205"));
  if (id != "6205" && id != "6203" && id != "uer204") {
    if (rec.bearing.num_balls <= 0)
      throw DataError("recording " + rec.source_file + " has no bearing geometry; give --bearing");
    p.geometry = rec.bearing;
  }
  if (!(rec.condition.shaft_speed_hz > 0))
    throw DataError("recording " + rec.source_file + " has no shaft speed; give --rpm");
  p.operating.shaft_speed_hz = rec.condition.shaft_speed_hz;
  if (rec.condition.radial_load_n > 0) p.operating.radial_load_n = rec.condition.radial_load_n;
  switch (fault) {
    case ingest::FaultType::kOuterRace: p.defect.location = twin::DefectLocation::kOuterRace; break;
    case ingest::FaultType::kInnerRace: p.defect.location = twin::DefectLocation::kInnerRace; break;
    case ingest::FaultType::kBall: p.defect.location = twin::DefectLocation::kBall; break;
    default: p.defect.location = twin::DefectLocation::kNone; break;
  }
  if (resonator_frequency_hz > 0) p.structure.resonator_frequency_hz = resonator_frequency_hz;
  p.Validate();
  return p;
}

Case MakeCase(const ingest::Recording& rec, const std::string& channel, ingest::FaultType fault,
              const std::string& label, std::size_t begin, std::size_t end,
              double resonator_frequency_hz) {
  Case c;
  c.label = label;
  const std::vector<double>& x = rec.channels.at(rec.ChannelIndex(channel)).samples;
  if (end == 0 || end > x.size()) end = x.size();
  if (begin >= end) throw DataError("recording " + rec.source_file + ": empty sample range");
  c.samples.assign(x.begin() + static_cast<long>(begin), x.begin() + static_cast<long>(end));
  c.fs_hz = rec.sample_rate_hz;
  c.declared = DeclaredTwin(rec, fault, resonator_frequency_hz);
  c.family = FamilyForFault(fault);
  return c;
}

UpdateProblem MakeProblem(const std::vector<MeasuredInput>& fit,
                          const std::vector<MeasuredInput>& holdout,
                          double resonator_frequency_hz) {
  UpdateProblem p;
  if (fit.empty()) throw ConfigError("MakeProblem: no measured record to fit");
  for (const MeasuredInput& in : fit) {
    const std::size_t n = in.recording.num_samples();
    if (holdout.empty()) {
      if (n < 2048)
        throw DataError("recording " + in.recording.source_file + " has " + std::to_string(n) +
                        " samples; at least 2048 are needed to hold out its second half");
      p.fit.push_back(MakeCase(in.recording, in.channel, in.fault, in.label + " (first half)", 0,
                               n / 2, resonator_frequency_hz));
      p.holdout.push_back(MakeCase(in.recording, in.channel, in.fault,
                                   in.label + " (second half)", n / 2, n,
                                   resonator_frequency_hz));
    } else {
      p.fit.push_back(MakeCase(in.recording, in.channel, in.fault, in.label, 0, 0,
                               resonator_frequency_hz));
    }
  }
  for (const MeasuredInput& in : holdout) {
    p.holdout.push_back(MakeCase(in.recording, in.channel, in.fault, in.label, 0, 0,
                                 resonator_frequency_hz));
  }
  std::string names;
  for (const Case& c : p.holdout) names += (names.empty() ? "" : ", ") + c.label;
  p.holdout_description = holdout.empty()
                              ? "no held-out record given: the second half of each fitted record "
                                "is held out (" + names + ")"
                              : "held-out records: " + names;
  return p;
}

twin::TwinParameters ApplyEffects(const twin::TwinParameters& declared,
                                  const std::vector<EffectKind>& effects,
                                  const std::vector<std::vector<double>>& values) {
  BT_DEMAND(effects.size() == values.size());
  twin::TwinParameters p = declared;
  for (std::size_t i = 0; i < effects.size(); ++i) ApplyEffect(effects[i], values[i], &p);
  return p;
}

UpdateResult RunUpdate(const UpdateProblem& problem, const UpdateOptions& o,
                       const Progress& progress) {
  o.Validate();
  if (problem.fit.empty()) throw ConfigError("UpdateProblem::fit is empty; give a measured record");
  UpdateResult result;
  result.holdout_description = problem.holdout_description;
  Evaluator ev(o, &result.simulations);

  std::vector<Prepared> fit, hold;
  for (const Case& c : problem.fit) fit.push_back(ev.Prepare(c));
  for (const Case& c : problem.holdout) hold.push_back(ev.Prepare(c));
  const double fs = problem.fit[0].fs_hz;
  result.measured = fit[0].measured;

  Model model;
  Residual cur_fit = ev.Eval(fit, model);
  Residual cur_hold = hold.empty() ? Residual{} : ev.Eval(hold, model);
  result.initial_fit = ToMetrics(cur_fit, 0);
  result.initial_holdout = ToMetrics(cur_hold, 0);
  result.twin_before = ev.TwinSignature(fit[0], model);
  std::ostringstream msg;
  msg << "update: initial combined residual " << cur_fit.combined() << " (fit), "
      << (hold.empty() ? kNaN : cur_hold.combined()) << " (held out)";
  progress.Report(msg.str());

  const double n_terms = std::max<double>(1.0, static_cast<double>(cur_fit.terms.size()));
  auto aic = [&](const Residual& r, int k) {
    return n_terms * std::log(std::max(r.rss(), 1e-12) / n_terms) + 2.0 * k;
  };

  for (int step = 0; step < o.max_steps; ++step) {
    struct Candidate {
      CandidateScore score;
      Residual residual;
      std::vector<double> lo, hi;
    };
    std::vector<Candidate> cands;
    const Signature twin_now = ev.TwinSignature(fit[0], model);
    const twin::TwinParameters params_now =
        ApplyEffects(problem.fit[0].declared, model.effects, model.values);
    for (EffectKind kind : o.candidates) {
      if (std::find(model.effects.begin(), model.effects.end(), kind) != model.effects.end())
        continue;
      Candidate c;
      c.score.effect = kind;
      c.score.applicable = EffectApplicable(kind, fit[0].measured);
      if (!c.score.applicable) continue;
      const EffectSpec spec = GetEffectSpec(kind, fs);
      std::vector<double> x0 = InitialEstimate(kind, fit[0].measured, twin_now, params_now);
      for (const auto& ps : spec.params) {
        c.lo.push_back(ps.lower);
        c.hi.push_back(ps.upper);
      }
      auto rss_at = [&](const std::vector<double>& v) {
        return ev.Eval(fit, model.With(kind, v), o.seed, o.ranking_replicates).rss();
      };
      // Search brackets: narrow around closed-form estimates, the whole range otherwise.
      double lo = c.lo[0], hi = c.hi[0];
      if (kind == EffectKind::kSpeedError) {
        lo = std::max(lo, x0[0] - 0.003);
        hi = std::min(hi, x0[0] + 0.003);
      } else if (kind == EffectKind::kContactAngle) {
        lo = std::max(lo, x0[0] - 0.06);
        hi = std::min(hi, x0[0] + 0.06);
      } else if (kind == EffectKind::kResonance) {
        // The smoothed-spectrum peak is coarse (100 Hz cells, and the twin's transfer shapes
        // it); bracket it together with the current resonator frequency.
        const double now = params_now.structure.resonator_frequency_hz;
        lo = std::max(lo, 0.6 * std::min(x0[0], now));
        hi = std::min(hi, 1.6 * std::max(x0[0], std::min(now, hi)));
      } else if (kind == EffectKind::kUnbalance || kind == EffectKind::kMisalignment) {
        // Linear in the force: scale a probe to the excess level of the measured line.
        const std::size_t order = kind == EffectKind::kUnbalance ? 0 : 1;
        const Signature probe = ev.TwinSignature(fit[0], model.With(kind, x0));
        const auto norm = [&](const Signature& s) {
          return order < s.shaft.size() ? s.shaft[order].level() / s.stats.std_dev : 0.0;
        };
        const double am = norm(fit[0].measured), a0 = norm(twin_now), ap = norm(probe);
        const double num = am * am - a0 * a0, den = ap * ap - a0 * a0;
        if (den > 0 && num > 0) x0[0] = std::clamp(x0[0] * std::sqrt(num / den), c.lo[0], c.hi[0]);
        lo = 0.2 * x0[0];
        hi = std::min(hi, 3.0 * x0[0]);
      }
      x0[0] = std::clamp(x0[0], lo, hi);
      double best = 0;
      std::vector<double> v = x0;
      if (spec.closed_form) {
        best = rss_at(v);
      } else if (spec.params.size() == 1) {
        v[0] = GoldenSearch([&](double x) { return rss_at({x}); }, lo, hi, x0[0],
                            o.ranking_evaluations, &best);
        c.lo[0] = lo;  // The refit keeps to the bracket.
        c.hi[0] = hi;
      } else {
        v = BoxSearch(rss_at, c.lo, c.hi, x0, o.ranking_evaluations, &best);
      }
      c.score.values = v;
      c.residual = ev.Eval(fit, model.With(kind, v), o.seed, o.ranking_replicates);
      c.score.combined = c.residual.combined();
      c.score.aic = aic(c.residual, model.num_params() + static_cast<int>(v.size()));
      cands.push_back(std::move(c));
    }
    if (cands.empty()) {
      result.notes.push_back("no applicable effect left to try");
      break;
    }
    std::sort(cands.begin(), cands.end(),
              [](const Candidate& a, const Candidate& b) { return a.score.aic < b.score.aic; });
    Step st;
    for (const Candidate& c : cands) st.ranking.push_back(c.score);
    // Ranking compares like with like: the current model at the ranking's replicates.
    const Residual rank_base =
        o.ranking_replicates == o.twin_replicates ? cur_fit
                                                  : ev.Eval(fit, model, o.seed, o.ranking_replicates);
    const double aic_pre = aic(rank_base, model.num_params());
    // Two effects the data cannot tell apart: both explain the residual about equally well
    // and change it in the same direction. Then prefer a distinct effect that also helps (the
    // pair may become separable once it is in); otherwise report "not identifiable".
    auto confused = [&](std::size_t i) {
      std::vector<EffectKind> out;
      const std::vector<double> di = Difference(cands[i].residual, rank_base);
      for (std::size_t j = 0; j < cands.size(); ++j) {
        if (j == i) continue;
        if (std::abs(cands[j].score.aic - cands[i].score.aic) > o.min_aic_drop) continue;
        if (cands[j].score.aic > aic_pre - o.min_aic_drop) continue;
        if (Cosine(di, Difference(cands[j].residual, rank_base)) >= o.identifiability_cosine)
          out.push_back(cands[j].score.effect);
      }
      return out;
    };
    std::size_t chosen = 0;
    st.confused_with = confused(0);
    if (!st.confused_with.empty()) {
      for (std::size_t j = 1; j < cands.size(); ++j) {
        if (cands[j].score.aic > aic_pre - o.min_aic_drop) break;
        if (std::find(st.confused_with.begin(), st.confused_with.end(), cands[j].score.effect) !=
            st.confused_with.end())
          continue;
        if (confused(j).empty()) {
          chosen = j;
          st.confused_with.clear();
          result.notes.push_back(std::string("step ") + std::to_string(step + 1) + ": " +
                                 EffectName(cands[0].score.effect) +
                                 " was deferred (not yet separable); tried " +
                                 EffectName(cands[j].score.effect) + " first");
          break;
        }
      }
    }
    Candidate& best = cands[chosen];
    st.effect = best.score.effect;
    st.fit_before = ToMetrics(cur_fit, model.num_params());
    st.holdout_before = ToMetrics(cur_hold, model.num_params());
    const double aic_now = aic(cur_fit, model.num_params());
    {
      std::ostringstream m;
      m << "update: step " << step + 1 << ": best candidate " << EffectName(st.effect)
        << " (ranking AIC " << best.score.aic << " vs " << aic_pre << " now)";
      progress.Report(m.str());
    }

    // Refit the winner with more evaluations.
    const EffectSpec spec = GetEffectSpec(st.effect, fs);
    std::vector<double> v = best.score.values;
    auto rss_at = [&](const std::vector<double>& x) {
      return ev.Eval(fit, model.With(st.effect, x)).rss();
    };
    if (!spec.closed_form) {
      double fb = 0;
      if (spec.params.size() == 1) {
        v[0] = GoldenSearch([&](double x) { return rss_at({x}); }, best.lo[0], best.hi[0], v[0],
                            o.refit_evaluations, &fb);
      } else {
        v = BoxSearch(rss_at, best.lo, best.hi, v, o.refit_evaluations, &fb);
      }
    }
    const Model trial = model.With(st.effect, v);
    const Residual new_fit = ev.Eval(fit, trial);
    const double rss_min = new_fit.rss();

    // Profile-likelihood intervals, one parameter at a time with the others at the optimum.
    const EffectSpec full = GetEffectSpec(st.effect, fs);
    for (std::size_t i = 0; i < v.size(); ++i) {
      ParamEstimate pe;
      pe.name = full.params[i].name;
      pe.unit = full.params[i].unit;
      pe.value = v[i];
      if (spec.closed_form) {
        // Additive lines: the measured line is known to within its noise floor.
        double half = 0;
        if (i == 0) {
          half = 0.5 / std::max(fit[0].measured.duration_s, 1e-9);
        } else {
          for (const Line& l : fit[0].measured.line) {
            if (std::abs(l.expected_hz - v[0] * static_cast<double>(i)) < 2.0) half = 2 * l.floor;
          }
        }
        pe.lower95 = std::max(full.params[i].lower, v[i] - half);
        pe.upper95 = std::min(full.params[i].upper, v[i] + half);
        pe.profile_lower95 = pe.lower95;
        pe.profile_upper95 = pe.upper95;
        st.params.push_back(pe);
        continue;
      }
      auto delta = [&](double x) {
        std::vector<double> w = v;
        w[i] = x;
        return n_terms * std::log(std::max(rss_at(w), 1e-12) / std::max(rss_min, 1e-12));
      };
      for (int side = 0; side < 2; ++side) {
        const double bound = side == 0 ? full.params[i].lower : full.params[i].upper;
        double inside = v[i], outside = bound;
        bool at_bound = false;
        if (std::abs(bound - v[i]) < 1e-15 || delta(bound) <= kChi2_95) {
          at_bound = true;
        } else {
          // First a point near the optimum, so that narrow intervals are found in few steps.
          const double near = v[i] + 0.02 * (bound - v[i]);
          if (delta(near) > kChi2_95) outside = near;
          else inside = near;
          for (int it = 0; it < o.profile_evaluations; ++it) {
            const double mid = 0.5 * (inside + outside);
            (delta(mid) <= kChi2_95 ? inside : outside) = mid;
          }
        }
        const double edge = at_bound ? bound : 0.5 * (inside + outside);
        if (side == 0) {
          pe.lower95 = edge;
          pe.lower_at_bound = at_bound;
        } else {
          pe.upper95 = edge;
          pe.upper_at_bound = at_bound;
        }
      }
      pe.identifiable = !(pe.lower_at_bound && pe.upper_at_bound);
      pe.profile_lower95 = pe.lower95;
      pe.profile_upper95 = pe.upper95;
      st.params.push_back(pe);
    }

    // The effect must be there: some strength parameter's interval excludes the effect-free
    // value (line_frequency_hz and speed_fluctuation_hz only shape the effect).
    const std::vector<double> null_values = CurrentValues(st.effect, params_now);
    bool significant = false;
    for (std::size_t i = 0; i < st.params.size(); ++i) {
      if (st.effect == EffectKind::kLineFrequency && i == 0) continue;
      if (st.effect == EffectKind::kSpeedFluctuation && i == 1) continue;
      const ParamEstimate& pe = st.params[i];
      if (null_values[i] < pe.lower95 || null_values[i] > pe.upper95) significant = true;
    }
    st.fit_after = ToMetrics(new_fit, trial.num_params());
    const Residual new_hold = hold.empty() ? Residual{} : ev.Eval(hold, trial);
    st.holdout_after = ToMetrics(new_hold, trial.num_params());
    const double aic_new = aic(new_fit, trial.num_params());
    const bool aic_ok = aic_new < aic_now - o.min_aic_drop;
    // "Improves the held-out data by 5%": the share of the held-out residual sum of squares
    // (the quantity every fit minimises) that the effect explains (docs/update.md §3.6).
    auto gain = [](const Residual& before, const Residual& after) {
      return (before.rss() - after.rss()) / std::max(before.rss(), 1e-300);
    };
    const double hold_gain = hold.empty() ? kNaN : gain(cur_hold, new_hold);
    bool hold_ok = hold.empty() || hold_gain >= o.min_holdout_improvement;
    // Replicate with another twin seed: an improvement that only fits the twin's own noise
    // realisation (common random numbers make that possible) does not survive it.
    bool replicate_ok = true;
    if (aic_ok && hold_ok && significant) {
      const std::uint64_t seed2 = o.seed + 0x9E3779B97F4A7C15ULL;
      const Residual f0 = ev.Eval(fit, model, seed2), f1 = ev.Eval(fit, trial, seed2);
      replicate_ok = aic(f1, trial.num_params()) < aic(f0, model.num_params()) - o.min_aic_drop;
      if (replicate_ok && !hold.empty()) {
        replicate_ok = gain(ev.Eval(hold, model, seed2), ev.Eval(hold, trial, seed2)) >=
                       o.min_holdout_improvement;
      }
    }
    const bool identifiable =
        st.confused_with.empty() &&
        std::all_of(st.params.begin(), st.params.end(), [](const ParamEstimate& p) {
          return p.identifiable;
        });
    std::ostringstream note;
    note << "fit AIC " << aic_now << " -> " << aic_new << "; held-out combined residual "
         << (hold.empty() ? kNaN : cur_hold.combined()) << " -> "
         << (hold.empty() ? kNaN : new_hold.combined()) << " (sum of squares "
         << (hold_gain >= 0 ? "-" : "+") << 100 * std::abs(hold_gain) << "%)";
    if (!aic_ok || !hold_ok || !significant || !replicate_ok) {
      note << "; rejected: "
           << (!aic_ok ? "fit AIC does not drop by " + std::to_string(o.min_aic_drop)
               : !significant ? std::string("the 95% interval holds the effect-free value")
               : !hold_ok ? "held-out residual falls by less than " +
                                std::to_string(100 * o.min_holdout_improvement) + "%"
                          : std::string("the gain does not survive a second twin seed"));
      st.note = note.str();
      result.steps.push_back(st);
      result.verdict = "no improvement";
      progress.Report("update: " + st.note);
      break;
    }
    if (!identifiable) {
      std::string other;
      for (EffectKind e : st.confused_with) other += std::string(" vs ") + EffectName(e);
      if (other.empty()) other = " (flat profile: " + st.params.front().name + ")";
      note << "; not identifiable" << other;
      st.note = note.str();
      result.steps.push_back(st);
      result.verdict = std::string("not identifiable: ") + EffectName(st.effect) + other;
      progress.Report("update: " + st.note);
      break;
    }
    if (o.bootstrap_replicates > 0 && !spec.closed_form) {
      progress.Report("update: bootstrap of " + std::string(EffectName(st.effect)) + " (" +
                      std::to_string(o.bootstrap_replicates) + " pseudo-measured records)");
      const std::vector<std::vector<double>> reps =
          Bootstrap(ev, problem, model, st.effect, v, best.lo, best.hi, o);
      const int nb = static_cast<int>(reps.size());
      for (std::size_t i = 0; i < st.params.size(); ++i) {
        ParamEstimate& pe = st.params[i];
        double mean = 0, ss = 0;
        for (const auto& r : reps) mean += r[i] / nb;
        for (const auto& r : reps) ss += (r[i] - mean) * (r[i] - mean);
        pe.bootstrap_sd = std::sqrt(ss / std::max(1, nb - 1));
        pe.bootstrap_n = nb;
        const double half = StudentT975(nb) * pe.bootstrap_sd;
        const double lo95 = std::max(full.params[i].lower, pe.value - half);
        const double hi95 = std::min(full.params[i].upper, pe.value + half);
        if (lo95 < pe.lower95) {
          pe.lower95 = lo95;
          pe.lower_at_bound = lo95 <= full.params[i].lower;
        }
        if (hi95 > pe.upper95) {
          pe.upper95 = hi95;
          pe.upper_at_bound = hi95 >= full.params[i].upper;
        }
      }
    }
    st.accepted = true;
    st.note = note.str();
    progress.Report("update: added " + std::string(EffectName(st.effect)) + ": " + st.note);
    result.steps.push_back(st);
    model = trial;
    cur_fit = new_fit;
    cur_hold = new_hold;
    result.added.push_back(st.effect);
  }
  if (hold.empty()) {
    result.notes.push_back("no held-out data: effects were accepted on the fit AIC alone");
  }
  result.final_fit = ToMetrics(cur_fit, model.num_params());
  result.final_holdout = ToMetrics(cur_hold, model.num_params());
  result.twin_after = ev.TwinSignature(fit[0], model);
  for (int held = 0; held < 2; ++held) {
    for (const Prepared& p : held ? hold : fit) {
      const Residual b = ev.Eval({p}, Model{});
      const Residual a = ev.Eval({p}, model);
      CaseError ce;
      ce.label = p.c->label;
      ce.held_out = held == 1;
      ce.measured_fault_hz = b.measured_fault_hz;
      ce.twin_before_hz = b.twin_fault_hz;
      ce.twin_after_hz = a.twin_fault_hz;
      ce.error_before_pct = b.fault_frequency_error_pct;
      ce.error_after_pct = a.fault_frequency_error_pct;
      ce.combined_before = b.combined();
      ce.combined_after = a.combined();
      result.cases.push_back(ce);
    }
  }
  std::string added;
  for (EffectKind e : result.added) added += (added.empty() ? "" : ", ") + std::string(EffectName(e));
  if (result.verdict.empty()) result.verdict = added.empty() ? "no improvement" : "";
  if (!added.empty()) {
    result.verdict = "improved: " + added +
                     (result.verdict.empty() ? std::string() : "; then " + result.verdict);
  }
  return result;
}

}  // namespace bt::update
