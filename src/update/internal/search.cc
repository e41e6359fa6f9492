#include "update/internal/search.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

namespace bt::update::internal {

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

std::vector<double> SearchBox(const std::function<double(const std::vector<double>&)>& f,
                              const std::vector<double>& lo, const std::vector<double>& hi,
                              const std::vector<double>& x0, int evals, double* best_f) {
  if (x0.size() != 1) return BoxSearch(f, lo, hi, x0, evals, best_f);
  return {GoldenSearch([&](double x) { return f({x}); }, lo[0], hi[0], x0[0], evals, best_f)};
}

}  // namespace bt::update::internal
