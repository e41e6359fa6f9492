#include "update/update.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>

#include "common/error.h"
#include "common/parallel.h"
#include "twin/simulate.h"
#include "update/internal/evaluator.h"
#include "update/internal/search.h"

namespace bt::update {
namespace {

using internal::Evaluator;
using internal::Model;
using internal::Prepared;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// χ²₁ 95% quantile: the profile-likelihood interval is {θ : n·ln(RSS(θ)/RSS*) <= 3.84}.
constexpr double kChi2_95 = 3.841458820694124;

// Student-t 0.975 quantile for n - 1 degrees of freedom (n >= 2); 1.96 beyond the table.
double StudentT975(int n) {
  static const double kT[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                              2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                              2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                              2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  const int dof = n - 1;
  if (dof < 1) return kNaN;
  return dof <= 30 ? kT[dof - 1] : 1.96 + 2.4 / dof;
}

// The state the steps of the loop share: the prepared cases, the model so far and its
// residuals on fit and held-out data.
struct Loop {
  Loop(const UpdateProblem& p, const UpdateOptions& o, const Progress& pr, std::atomic<long>* sims)
      : problem(p), o(o), progress(pr), ev(o, sims) {}
  const UpdateProblem& problem;
  const UpdateOptions& o;
  const Progress& progress;
  Evaluator ev;
  std::vector<Prepared> fit, hold;
  double fs = 0;
  double n_terms = 1;  // Terms of the fit residual (the same for every twin).
  Model model;
  Residual cur_fit, cur_hold;

  double Aic(const Residual& r, int k) const {
    return n_terms * std::log(std::max(r.rss(), 1e-12) / n_terms) + 2.0 * k;
  }
  // RSS of the fit data with the effect added at x.
  double Rss(EffectKind e, const std::vector<double>& x, std::uint64_t seed, int replicates) const {
    return ev.Eval(fit, model.With(e, x), seed, replicates).rss();
  }
};

// Why the loop stopped before it ran out of steps or candidates (none: it ran out).
struct Stop {
  bool stopped = false;
  VerdictKind kind = VerdictKind::kNoImprovement;
  std::string detail;  // kNotIdentifiable: "a vs b" or "a (flat profile: p)".
};

// "improved: a, b[; then <why it stopped>]", "no improvement" or "not identifiable: a vs b".
Verdict MakeVerdict(const std::vector<EffectKind>& added, const Stop& stop,
                    const std::vector<TermGroup>& unexplained) {
  std::string why;
  if (stop.stopped) {
    why = VerdictName(stop.kind);
    if (stop.kind == VerdictKind::kNotIdentifiable) why += ": " + stop.detail;
  }
  if (!unexplained.empty() && stop.kind != VerdictKind::kNotIdentifiable) {
    std::string groups;
    for (TermGroup g : unexplained)
      groups += (groups.empty() ? "" : ", ") + std::string(TermGroupName(g));
    why = std::string(VerdictName(VerdictKind::kUnexplainedResidual)) + " (" + groups + ")";
    if (added.empty()) {
      return {VerdictKind::kUnexplainedResidual, why};
    }
  }
  std::string names;
  for (EffectKind e : added) names += (names.empty() ? "" : ", ") + std::string(EffectName(e));
  Verdict v;
  if (added.empty()) {
    v.kind = stop.stopped ? stop.kind : VerdictKind::kNoImprovement;
    v.message = why.empty() ? VerdictName(VerdictKind::kNoImprovement) : why;
  } else {
    v.kind = VerdictKind::kImproved;
    v.message = "improved: " + names + (why.empty() ? std::string() : "; then " + why);
  }
  return v;
}

struct Candidate {
  CandidateScore score;
  EffectSpec spec;
  Residual residual;
  std::vector<double> lo, hi;  // The refit keeps to these.
};

// For each applicable effect not yet in the model: the data-driven initial estimate, a search
// bracket from the effect's spec, and a short search with ranking_replicates twins
// (docs/update.md §3.2). Best first.
std::vector<Candidate> RankCandidates(const Loop& L) {
  const UpdateOptions& o = L.o;
  const Signature twin_now = L.ev.TwinSignature(L.fit[0], L.model);
  const twin::TwinParameters params_now =
      ApplyEffects(L.problem.fit[0].declared, L.model.effects, L.model.values);
  std::vector<EffectKind> kinds;
  for (EffectKind kind : o.candidates) {
    if (std::find(L.model.effects.begin(), L.model.effects.end(), kind) != L.model.effects.end())
      continue;
    if (EffectApplicable(kind, L.fit[0].measured)) kinds.push_back(kind);
  }
  // The candidates' searches are independent: one thread each, results in candidate order.
  std::vector<Candidate> cands(kinds.size());
  ParallelFor(kinds.size(), ResolveJobs(o.jobs), [&](std::size_t i) {
    const EffectKind kind = kinds[i];
    Candidate& c = cands[i];
    c.score.effect = kind;
    c.score.applicable = true;
    c.spec = GetEffectSpec(kind, L.fs);
    const EffectSpec& spec = c.spec;
    std::vector<double> x0 = InitialEstimate(kind, L.fit[0].measured, twin_now, params_now);
    for (const auto& ps : spec.params) {
      c.lo.push_back(ps.lower);
      c.hi.push_back(ps.upper);
    }
    auto rss_at = [&](const std::vector<double>& v) {
      return L.Rss(kind, v, o.seed, o.ranking_replicates);
    };
    if (spec.search == SearchRange::kProbeScaled) {
      // Linear in the force: scale a probe to the excess level of the measured line.
      const std::size_t order = spec.probe_shaft_order;
      const Signature probe = L.ev.TwinSignature(L.fit[0], L.model.With(kind, x0));
      const auto norm = [&](const Signature& s) {
        return order < s.shaft.size() ? s.shaft[order].level() / s.stats.std_dev : 0.0;
      };
      const double am = norm(L.fit[0].measured), a0 = norm(twin_now), ap = norm(probe);
      const double num = am * am - a0 * a0, den = ap * ap - a0 * a0;
      if (den > 0 && num > 0) x0[0] = std::clamp(x0[0] * std::sqrt(num / den), c.lo[0], c.hi[0]);
    }
    double lo = 0, hi = 0;
    SearchBracket(spec, x0[0], CurrentValues(kind, params_now)[0], &lo, &hi);
    x0[0] = std::clamp(x0[0], lo, hi);
    c.lo[0] = lo;
    c.hi[0] = hi;
    double best = 0;
    const std::vector<double> v =
        spec.closed_form
            ? x0
            : internal::SearchBox(rss_at, c.lo, c.hi, x0, o.ranking_evaluations, &best);
    if (spec.closed_form) best = rss_at(v);
    c.score.values = v;
    c.residual = L.ev.Eval(L.fit, L.model.With(kind, v), o.seed, o.ranking_replicates);
    c.score.combined = c.residual.combined();
    c.score.aic = L.Aic(c.residual, L.model.num_params() + static_cast<int>(v.size()));
  });
  std::sort(cands.begin(), cands.end(),
            [](const Candidate& a, const Candidate& b) { return a.score.aic < b.score.aic; });
  return cands;
}

// Two effects the data cannot tell apart: both explain the residual about equally well and
// change it in the same direction (docs/update.md §3.3). Returns the candidate to try: the
// best, or the best distinct one that also helps (the pair may become separable once it is
// in). st->confused_with keeps the best's confusion when no such candidate exists.
std::size_t ChooseSeparable(const Loop& L, const std::vector<Candidate>& cands,
                            const Residual& rank_base, double aic_pre, int step, Step* st,
                            std::vector<std::string>* notes) {
  const UpdateOptions& o = L.o;
  auto confused = [&](std::size_t i) {
    std::vector<EffectKind> out;
    const std::vector<double> di = internal::Difference(cands[i].residual, rank_base);
    for (std::size_t j = 0; j < cands.size(); ++j) {
      if (j == i) continue;
      if (std::abs(cands[j].score.aic - cands[i].score.aic) > o.min_aic_drop) continue;
      if (cands[j].score.aic > aic_pre - o.min_aic_drop) continue;
      if (internal::Cosine(di, internal::Difference(cands[j].residual, rank_base)) >=
          o.identifiability_cosine)
        out.push_back(cands[j].score.effect);
    }
    return out;
  };
  st->confused_with = confused(0);
  if (st->confused_with.empty()) return 0;
  for (std::size_t j = 1; j < cands.size(); ++j) {
    if (cands[j].score.aic > aic_pre - o.min_aic_drop) break;
    if (std::find(st->confused_with.begin(), st->confused_with.end(), cands[j].score.effect) !=
        st->confused_with.end())
      continue;
    if (confused(j).empty()) {
      st->confused_with.clear();
      notes->push_back(std::string("step ") + std::to_string(step + 1) + ": " +
                       EffectName(cands[0].score.effect) +
                       " was deferred (not yet separable); tried " +
                       EffectName(cands[j].score.effect) + " first");
      return j;
    }
  }
  return 0;
}

// The chosen effect refitted with refit_evaluations simulations of twin_replicates twins, in
// the ranking's bracket; closed-form effects keep their values.
std::vector<double> Refit(const Loop& L, const Candidate& best) {
  if (best.spec.closed_form) return best.score.values;
  auto rss_at = [&](const std::vector<double>& x) {
    return L.Rss(best.score.effect, x, L.o.seed, 0);
  };
  double fb = 0;
  return internal::SearchBox(rss_at, best.lo, best.hi, best.score.values, L.o.refit_evaluations,
                             &fb);
}

// 95% intervals: profile likelihood, one parameter at a time with the others at the optimum
// (docs/update.md §3.5); closed-form parameters from the measured line's floor.
std::vector<ParamEstimate> Intervals(const Loop& L, const Candidate& best,
                                     const std::vector<double>& v, double rss_min) {
  const EffectSpec& spec = best.spec;
  std::vector<ParamEstimate> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const ParameterSpec& ps = spec.params[i];
    ParamEstimate pe;
    pe.name = ps.name;
    pe.unit = ps.unit;
    pe.value = v[i];
    if (spec.closed_form) {
      const double half = ClosedFormHalfWidth(spec, i, v, L.fit[0].measured);
      pe.lower95 = std::max(ps.lower, v[i] - half);
      pe.upper95 = std::min(ps.upper, v[i] + half);
      pe.profile_lower95 = pe.lower95;
      pe.profile_upper95 = pe.upper95;
      out.push_back(pe);
      continue;
    }
    auto delta = [&](double x) {
      std::vector<double> w = v;
      w[i] = x;
      return L.n_terms * std::log(std::max(L.Rss(best.score.effect, w, L.o.seed, 0), 1e-12) /
                                  std::max(rss_min, 1e-12));
    };
    for (int side = 0; side < 2; ++side) {
      const double bound = side == 0 ? ps.lower : ps.upper;
      double inside = v[i], outside = bound;
      bool at_bound = false;
      if (std::abs(bound - v[i]) < 1e-15 || delta(bound) <= kChi2_95) {
        at_bound = true;
      } else {
        // First a point near the optimum, so that narrow intervals are found in few steps.
        const double near = v[i] + 0.02 * (bound - v[i]);
        if (delta(near) > kChi2_95)
          outside = near;
        else
          inside = near;
        for (int it = 0; it < L.o.profile_evaluations; ++it) {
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
    out.push_back(pe);
  }
  return out;
}

// The acceptance checks of docs/update.md §3.6 for one step.
struct Judgement {
  bool aic_ok = false, significant = false, hold_ok = false, replicate_ok = true;
  bool identifiable = true;
  bool signature_ok = true;
  double signature_share = 0.0;  // Share of the fit gain in the effect's own groups.
  Residual new_hold;
  std::string note;  // "fit AIC a -> b; held-out ... ; rejected: ..." as reported.
  bool accepted() const { return aic_ok && hold_ok && significant && signature_ok && replicate_ok; }
};

Judgement Judge(const Loop& L, const EffectSpec& spec, const Step& st, const Model& trial,
                const Residual& new_fit, double aic_now) {
  const UpdateOptions& o = L.o;
  Judgement j;
  // The effect must be there: some strength parameter's interval excludes the effect-free
  // value (shape parameters such as the line frequency do not count).
  const std::vector<double> null_values = CurrentValues(
      st.effect, ApplyEffects(L.problem.fit[0].declared, L.model.effects, L.model.values));
  for (std::size_t i = 0; i < st.params.size(); ++i) {
    if (!spec.params[i].strength) continue;
    const ParamEstimate& pe = st.params[i];
    if (null_values[i] < pe.lower95 || null_values[i] > pe.upper95) j.significant = true;
  }
  j.new_hold = L.hold.empty() ? Residual{} : L.ev.Eval(L.hold, trial);
  const double aic_new = L.Aic(new_fit, trial.num_params());
  j.aic_ok = aic_new < aic_now - o.min_aic_drop;
  // "Improves the held-out data by 5%": the share of the held-out residual sum of squares
  // (the quantity every fit minimises) that the effect explains (docs/update.md §3.6).
  auto gain = [](const Residual& before, const Residual& after) {
    return (before.rss() - after.rss()) / std::max(before.rss(), 1e-300);
  };
  const double hold_gain = L.hold.empty() ? kNaN : gain(L.cur_hold, j.new_hold);
  j.hold_ok = L.hold.empty() || hold_gain >= o.min_holdout_improvement;
  // Where the gain comes from: an effect that takes most of it from groups outside its own
  // signature soaks up a mismatch that it does not stand for.
  double own = 0, total = 0;
  for (std::size_t i = 0; i < new_fit.terms.size() && i < L.cur_fit.terms.size(); ++i) {
    const double d = L.cur_fit.terms[i].value * L.cur_fit.terms[i].value -
                     new_fit.terms[i].value * new_fit.terms[i].value;
    total += d;
    if (std::find(spec.explains.begin(), spec.explains.end(), new_fit.terms[i].group) !=
        spec.explains.end())
      own += d;
  }
  j.signature_share = total > 0 ? own / total : 0.0;
  j.signature_ok = o.min_signature_share <= 0 || j.signature_share >= o.min_signature_share;
  // Replicate with another twin seed: an improvement that only fits the twin's own noise
  // realisation (common random numbers make that possible) does not survive it.
  if (j.aic_ok && j.hold_ok && j.significant && j.signature_ok) {
    const std::uint64_t seed2 = o.seed + 0x9E3779B97F4A7C15ULL;
    const Residual f0 = L.ev.Eval(L.fit, L.model, seed2), f1 = L.ev.Eval(L.fit, trial, seed2);
    j.replicate_ok =
        L.Aic(f1, trial.num_params()) < L.Aic(f0, L.model.num_params()) - o.min_aic_drop;
    if (j.replicate_ok && !L.hold.empty()) {
      j.replicate_ok = gain(L.ev.Eval(L.hold, L.model, seed2), L.ev.Eval(L.hold, trial, seed2)) >=
                       o.min_holdout_improvement;
    }
  }
  j.identifiable = st.confused_with.empty() &&
                   std::all_of(st.params.begin(), st.params.end(),
                               [](const ParamEstimate& p) { return p.identifiable; });
  std::ostringstream note;
  note << "fit AIC " << aic_now << " -> " << aic_new << "; held-out combined residual "
       << (L.hold.empty() ? kNaN : L.cur_hold.combined()) << " -> "
       << (L.hold.empty() ? kNaN : j.new_hold.combined()) << " (sum of squares "
       << (hold_gain >= 0 ? "-" : "+") << 100 * std::abs(hold_gain) << "%)";
  if (!j.accepted()) {
    note << "; rejected: "
         << (!j.aic_ok        ? "fit AIC does not drop by " + std::to_string(o.min_aic_drop)
             : !j.significant ? std::string("the 95% interval holds the effect-free value")
             : !j.hold_ok     ? "held-out residual falls by less than " +
                                std::to_string(100 * o.min_holdout_improvement) + "%"
             : !j.signature_ok
                 ? "only " + std::to_string(100 * j.signature_share) +
                       "% of the fit gain lies in the effect's own signature (model mismatch)"
                 : std::string("the gain does not survive a second twin seed"));
  }
  j.note = note.str();
  return j;
}

// Parametric bootstrap of one effect's parameters (docs/update.md §3.5). Each replicate
// simulates pseudo-measured records, as long as the fit records, from the updated twin with a
// fresh seed, and refits the effect against twins with another fresh seed, with the other
// effects held. The spread of the refits includes both realisations, measured and twin.
std::vector<std::vector<double>> Bootstrap(const Loop& L, const Candidate& best,
                                           const std::vector<double>& v) {
  const UpdateOptions& o = L.o;
  const EffectKind effect = best.score.effect;
  const Model trial = L.model.With(effect, v);
  // The records are independent: one thread each, results in record order (seeds from b).
  std::vector<std::vector<double>> out(static_cast<std::size_t>(o.bootstrap_replicates));
  ParallelFor(out.size(), ResolveJobs(o.jobs), [&](std::size_t bi) {
    const int b = static_cast<int>(bi);
    const std::uint64_t measured_seed = o.seed + 0x2545F4914F6CDD1DULL * (2 * b + 1);
    const std::uint64_t twin_seed = o.seed + 0x2545F4914F6CDD1DULL * (2 * b + 2);
    std::vector<Case> pseudo;
    pseudo.reserve(L.problem.fit.size());  // Prepared points into it.
    for (const Case& c : L.problem.fit) {
      Case pc = c;
      twin::SimOptions so;
      so.duration_s = static_cast<double>(c.samples.size()) / c.fs_hz;
      so.discard_s = o.twin_discard_s;
      so.fs_hz = c.fs_hz;
      so.seed = measured_seed;
      const ingest::Recording rec =
          twin::Simulate(ApplyEffects(c.declared, trial.effects, trial.values), so);
      const std::vector<double>& x = rec.channels[rec.ChannelIndex(o.twin_channel)].samples;
      pc.samples.assign(x.begin(),
                        x.begin() + static_cast<long>(std::min(x.size(), c.samples.size())));
      pc.label = c.label + " (bootstrap " + std::to_string(b + 1) + ")";
      pseudo.push_back(std::move(pc));
    }
    std::vector<Prepared> pp;
    for (const Case& c : pseudo) pp.push_back(L.ev.Prepare(c));
    auto rss_at = [&](const std::vector<double>& x) {
      return L.ev.Eval(pp, L.model.With(effect, x), twin_seed).rss();
    };
    double fb = 0;
    out[bi] = internal::SearchBox(rss_at, best.lo, best.hi, v, o.bootstrap_evaluations, &fb);
  });
  return out;
}

// Widens each interval to the hull of the profile interval and value ± t·sd(bootstrap).
void BootstrapIntervals(const Loop& L, const Candidate& best, const std::vector<double>& v,
                        Step* st) {
  const EffectSpec& spec = best.spec;
  if (L.o.bootstrap_replicates <= 0 || spec.closed_form) return;
  L.progress.Report("update: bootstrap of " + std::string(EffectName(st->effect)) + " (" +
                    std::to_string(L.o.bootstrap_replicates) + " pseudo-measured records)");
  const std::vector<std::vector<double>> reps = Bootstrap(L, best, v);
  const int nb = static_cast<int>(reps.size());
  for (std::size_t i = 0; i < st->params.size(); ++i) {
    ParamEstimate& pe = st->params[i];
    double mean = 0, ss = 0;
    for (const auto& r : reps) mean += r[i] / nb;
    for (const auto& r : reps) ss += (r[i] - mean) * (r[i] - mean);
    pe.bootstrap_sd = std::sqrt(ss / std::max(1, nb - 1));
    pe.bootstrap_n = nb;
    const double half = StudentT975(nb) * pe.bootstrap_sd;
    const double lo95 = std::max(spec.params[i].lower, pe.value - half);
    const double hi95 = std::min(spec.params[i].upper, pe.value + half);
    if (lo95 < pe.lower95) {
      pe.lower95 = lo95;
      pe.lower_at_bound = lo95 <= spec.params[i].lower;
    }
    if (hi95 > pe.upper95) {
      pe.upper95 = hi95;
      pe.upper_at_bound = hi95 >= spec.params[i].upper;
    }
  }
}

// One step: rank, choose, refit, intervals, judge, bootstrap. Returns false when the loop
// stops (the verdict's stop reason set), true when an effect was added.
bool RunStep(Loop& L, int step, UpdateResult* result, Stop* stop) {
  const UpdateOptions& o = L.o;
  std::vector<Candidate> cands = RankCandidates(L);
  if (cands.empty()) {
    result->notes.push_back("no applicable effect left to try");
    return false;
  }
  Step st;
  for (const Candidate& c : cands) st.ranking.push_back(c.score);
  // Ranking compares like with like: the current model at the ranking's replicates.
  const Residual rank_base = o.ranking_replicates == o.twin_replicates
                                 ? L.cur_fit
                                 : L.ev.Eval(L.fit, L.model, o.seed, o.ranking_replicates);
  const double aic_pre = L.Aic(rank_base, L.model.num_params());
  const Candidate& best =
      cands[ChooseSeparable(L, cands, rank_base, aic_pre, step, &st, &result->notes)];
  st.effect = best.score.effect;
  st.fit_before = internal::ToMetrics(L.cur_fit, L.model.num_params());
  st.holdout_before = internal::ToMetrics(L.cur_hold, L.model.num_params());
  const double aic_now = L.Aic(L.cur_fit, L.model.num_params());
  {
    std::ostringstream m;
    m << "update: step " << step + 1 << ": best candidate " << EffectName(st.effect)
      << " (ranking AIC " << best.score.aic << " vs " << aic_pre << " now)";
    L.progress.Report(m.str());
  }
  const std::vector<double> v = Refit(L, best);
  const Model trial = L.model.With(st.effect, v);
  const Residual new_fit = L.ev.Eval(L.fit, trial);
  st.params = Intervals(L, best, v, new_fit.rss());
  st.fit_after = internal::ToMetrics(new_fit, trial.num_params());
  Judgement j = Judge(L, best.spec, st, trial, new_fit, aic_now);
  st.holdout_after = internal::ToMetrics(j.new_hold, trial.num_params());
  if (!j.accepted()) {
    st.note = j.note;
    result->steps.push_back(st);
    *stop = {true, VerdictKind::kNoImprovement, ""};
    L.progress.Report("update: " + st.note);
    return false;
  }
  if (!j.identifiable) {
    std::string other;
    for (EffectKind e : st.confused_with) other += std::string(" vs ") + EffectName(e);
    if (other.empty()) other = " (flat profile: " + st.params.front().name + ")";
    st.note = j.note + "; not identifiable" + other;
    result->steps.push_back(st);
    *stop = {true, VerdictKind::kNotIdentifiable, std::string(EffectName(st.effect)) + other};
    L.progress.Report("update: " + st.note);
    return false;
  }
  BootstrapIntervals(L, best, v, &st);
  st.accepted = true;
  st.note = j.note;
  L.progress.Report("update: added " + std::string(EffectName(st.effect)) + ": " + st.note);
  result->steps.push_back(st);
  L.model = trial;
  L.cur_fit = new_fit;
  L.cur_hold = j.new_hold;
  result->added.push_back(st.effect);
  return true;
}

// RMS of each term group of a residual (NaN where the group has no term).
std::vector<double> GroupRms(const Residual& r) {
  std::vector<double> ss(kNumTermGroups, 0.0), n(kNumTermGroups, 0.0);
  for (const Term& t : r.terms) {
    ss[static_cast<int>(t.group)] += t.value * t.value;
    n[static_cast<int>(t.group)] += 1;
  }
  for (int g = 0; g < kNumTermGroups; ++g) ss[g] = n[g] > 0 ? std::sqrt(ss[g] / n[g]) : kNaN;
  return ss;
}

// Hook for the structure identification of issue "Sim-to-real, part 1" (branch `size`): the
// resonance band, sensor gain and noise level are to be identified on the measured record
// before RunUpdate attributes effects, so that the declared twin does not differ from the
// measurement everywhere. Until then, what it would remove shows up here as unexplained.
//
// The residual groups of the final model far above the noise floor: the floor of a group is
// the RMS that two twins of the same model leave between them (the first twin seed set
// against a second one, treated as the measurement), averaged over the replicates.
std::vector<TermGroup> Unexplained(const Loop& L) {
  const std::vector<Prepared>& ps = L.hold.empty() ? L.fit : L.hold;
  const Residual& now = L.hold.empty() ? L.cur_fit : L.cur_hold;
  const std::uint64_t seed2 = L.o.seed + 0x9E3779B97F4A7C15ULL;
  // The twins' detections differ between seeds, so the replicates' terms are pooled per
  // group rather than averaged term by term.
  std::vector<Residual> pairs;
  for (const Prepared& p : ps) {
    for (int r = 0; r < L.o.twin_replicates; ++r) {
      pairs.push_back(ComputeResidual(
          L.ev.TwinSignature(p, L.model, Evaluator::ReplicateSeed(seed2, r)),
          L.ev.TwinSignature(p, L.model, Evaluator::ReplicateSeed(L.o.seed, r)), L.o.residual));
    }
  }
  const std::vector<double> floor = GroupRms(Concatenate(pairs)), level = GroupRms(now);
  std::vector<std::pair<double, TermGroup>> out;
  for (int g = 0; g < kNumTermGroups; ++g) {
    if (!std::isfinite(level[g])) continue;
    const double f = std::isfinite(floor[g]) ? floor[g] : 0.0;
    if (level[g] > L.o.unexplained_factor * std::max(f, 0.1) && level[g] > 0.3)
      out.push_back({level[g], static_cast<TermGroup>(g)});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<TermGroup> groups;
  for (const auto& [v, g] : out) groups.push_back(g);
  return groups;
}

// Final metrics, the headline per record before and after, and the verdict.
void Summarize(const Loop& L, const Stop& stop, UpdateResult* result) {
  if (L.hold.empty()) {
    result->notes.push_back("no held-out data: effects were accepted on the fit AIC alone");
  }
  result->final_fit = internal::ToMetrics(L.cur_fit, L.model.num_params());
  result->final_holdout = internal::ToMetrics(L.cur_hold, L.model.num_params());
  result->twin_after = L.ev.TwinSignature(L.fit[0], L.model);
  for (int held = 0; held < 2; ++held) {
    for (const Prepared& p : held ? L.hold : L.fit) {
      const Residual b = L.ev.Eval({p}, Model{});
      const Residual a = L.ev.Eval({p}, L.model);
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
      ce.shaft_speed_hz = p.c->declared.operating.shaft_speed_hz;
      ce.radial_load_n = p.c->declared.operating.radial_load_n;
      ce.condition_source = p.c->condition_source;
      result->cases.push_back(ce);
    }
  }
  result->unexplained = Unexplained(L);
  result->verdict = MakeVerdict(result->added, stop, result->unexplained);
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
  if (!(min_signature_share >= 0 && min_signature_share <= 1))
    reject("min_signature_share", min_signature_share, "in [0, 1]");
  if (!(unexplained_factor >= 1)) reject("unexplained_factor", unexplained_factor, ">= 1");
  if (jobs < 0 || jobs > 1024) reject("jobs", jobs, "in [0, 1024] (0: every core)");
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
    case ingest::FaultType::kOuterRace:
      p.defect.location = twin::DefectLocation::kOuterRace;
      break;
    case ingest::FaultType::kInnerRace:
      p.defect.location = twin::DefectLocation::kInnerRace;
      break;
    case ingest::FaultType::kBall:
      p.defect.location = twin::DefectLocation::kBall;
      break;
    default:
      p.defect.location = twin::DefectLocation::kNone;
      break;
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
      p.holdout.push_back(MakeCase(in.recording, in.channel, in.fault, in.label + " (second half)",
                                   n / 2, n, resonator_frequency_hz));
      p.holdout.back().condition_source = in.condition_source;
    } else {
      p.fit.push_back(
          MakeCase(in.recording, in.channel, in.fault, in.label, 0, 0, resonator_frequency_hz));
    }
    p.fit.back().condition_source = in.condition_source;
  }
  for (const MeasuredInput& in : holdout) {
    p.holdout.push_back(
        MakeCase(in.recording, in.channel, in.fault, in.label, 0, 0, resonator_frequency_hz));
    p.holdout.back().condition_source = in.condition_source;
  }
  std::string names;
  for (const Case& c : p.holdout) names += (names.empty() ? "" : ", ") + c.label;
  p.holdout_description = holdout.empty()
                              ? "no held-out record given: the second half of each fitted record "
                                "is held out (" +
                                    names + ")"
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

const char* VerdictName(VerdictKind kind) {
  switch (kind) {
    case VerdictKind::kImproved:
      return "improved";
    case VerdictKind::kNoImprovement:
      return "no improvement";
    case VerdictKind::kNotIdentifiable:
      return "not identifiable";
    case VerdictKind::kUnexplainedResidual:
      return "unexplained residual";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& os, const Verdict& v) { return os << v.message; }

UpdateResult RunUpdate(const UpdateProblem& problem, const UpdateOptions& o,
                       const Progress& progress) {
  o.Validate();
  if (problem.fit.empty()) throw ConfigError("UpdateProblem::fit is empty; give a measured record");
  UpdateResult result;
  result.holdout_description = problem.holdout_description;
  std::atomic<long> simulations{0};
  Loop L(problem, o, progress, &simulations);
  for (const Case& c : problem.fit) L.fit.push_back(L.ev.Prepare(c));
  for (const Case& c : problem.holdout) L.hold.push_back(L.ev.Prepare(c));
  L.fs = problem.fit[0].fs_hz;
  result.measured = L.fit[0].measured;

  // Structure identification hook (issue "Sim-to-real, part 1", branch `size`): identify the
  // resonance band, sensor gain and noise level of the measured records here, into each
  // case's declared twin, before the declared twin is first evaluated and effects are ranked.
  L.cur_fit = L.ev.Eval(L.fit, L.model);
  L.cur_hold = L.hold.empty() ? Residual{} : L.ev.Eval(L.hold, L.model);
  result.initial_fit = internal::ToMetrics(L.cur_fit, 0);
  result.initial_holdout = internal::ToMetrics(L.cur_hold, 0);
  result.twin_before = L.ev.TwinSignature(L.fit[0], L.model);
  std::ostringstream msg;
  msg << "update: initial combined residual " << L.cur_fit.combined() << " (fit), "
      << (L.hold.empty() ? kNaN : L.cur_hold.combined()) << " (held out)";
  progress.Report(msg.str());
  L.n_terms = std::max<double>(1.0, static_cast<double>(L.cur_fit.terms.size()));

  Stop stop;
  for (int step = 0; step < o.max_steps; ++step) {
    if (!RunStep(L, step, &result, &stop)) break;
  }
  Summarize(L, stop, &result);
  result.simulations = simulations.load();
  return result;
}

}  // namespace bt::update
