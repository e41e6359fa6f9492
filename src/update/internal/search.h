// Bounded derivative-free searches of the update loop (docs/update.md §3.2, §3.4). Each
// evaluation is a twin simulation, so both return the best point seen whatever happens.
#pragma once

#include <functional>
#include <vector>

namespace bt::update::internal {

/// Golden-section search for the minimum of f on [lo, hi] with `evals` evaluations; also
/// evaluates `x0` (the data-driven estimate) and returns the best point seen. Robust to the
/// non-smooth objective that a residual of simulations is.
double GoldenSearch(const std::function<double(double)>& f, double lo, double hi, double x0,
                    int evals, double* best_f);

/// Bounded minimisation in the box (NLopt BOBYQA on coordinates scaled to [0, 1]); returns the
/// best point seen, whatever NLopt's return code.
std::vector<double> BoxSearch(const std::function<double(const std::vector<double>&)>& f,
                              const std::vector<double>& lo, const std::vector<double>& hi,
                              std::vector<double> x0, int evals, double* best_f);

/// Minimises f over the box with `evals` evaluations from x0: golden section for one
/// parameter, BoxSearch for more.
std::vector<double> SearchBox(const std::function<double(const std::vector<double>&)>& f,
                              const std::vector<double>& lo, const std::vector<double>& hi,
                              const std::vector<double>& x0, int evals, double* best_f);

}  // namespace bt::update::internal
