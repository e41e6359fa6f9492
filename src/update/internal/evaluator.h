// The update loop's model of the twin and its one costly operation: simulate the twin of a
// model for a measured case and compare the signatures (docs/update.md §3.1).
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "update/update.h"

namespace bt::update::internal {

/// The effects added so far, with their parameter values (in each spec's order).
struct Model {
  std::vector<EffectKind> effects;
  std::vector<std::vector<double>> values;
  int num_params() const;
  Model With(EffectKind e, const std::vector<double>& v) const;
};

/// The measured side of a case: its signature in its own kurtogram band.
struct Prepared {
  const Case* c = nullptr;
  Signature measured;
};

/// The reported metrics of a residual (docs/update.md §1.3); AIC with num_params parameters.
Metrics ToMetrics(const Residual& r, int num_params);

/// Term-wise a − b (same measured signature, so the same terms).
std::vector<double> Difference(const Residual& a, const Residual& b);
double Cosine(const std::vector<double>& a, const std::vector<double>& b);

/// Simulates twins and computes residuals; counts the simulations in *sims.
class Evaluator {
 public:
  Evaluator(const UpdateOptions& o, std::atomic<long>* sims) : o_(o), sims_(sims) {}

  /// The measured signature of a case, in the band chosen on the measured record.
  Prepared Prepare(const Case& c) const;

  /// The twin's signature for a case under a model, with one seed (default: options.seed).
  Signature TwinSignature(const Prepared& p, const Model& m) const;
  Signature TwinSignature(const Prepared& p, const Model& m, std::uint64_t seed) const;

  /// The residual of the cases under a model, averaged over `replicates` twin seeds derived
  /// from `seed` (0: options.twin_replicates), concatenated over the cases.
  Residual Eval(const std::vector<Prepared>& ps, const Model& m) const;
  Residual Eval(const std::vector<Prepared>& ps, const Model& m, std::uint64_t seed,
                int replicates = 0) const;

  /// Replicate r of a seed; replicate 0 is the seed itself.
  static std::uint64_t ReplicateSeed(std::uint64_t seed, int r);

 private:
  const UpdateOptions& o_;
  std::atomic<long>* sims_;
};

}  // namespace bt::update::internal
