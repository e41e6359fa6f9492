#include "fit/internal/initial_guess.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include <nlopt.hpp>

#include "common/error.h"
#include "fit/internal/degradation_model.h"

namespace bt::fit::internal {
namespace {

// Smallest amplitude a start may have (ỹ is O(1)); keeps a = ln(amplitude) finite.
constexpr double kMinAmplitude = 1e-12;

}  // namespace

double ProfileAtRate(const ScaledData& data, bool has_offset, double k, WorkingPoint* point) {
  BT_DEMAND(data.tau.size() == data.y.size() && data.y.size() == data.inv_w.size());
  // Weighted normal equations for y ≈ φ·1 + c·b, b = exp(kτ), weights v = 1/w².
  double s11 = 0, s1b = 0, sbb = 0, s1y = 0, sby = 0;
  for (std::size_t i = 0; i < data.y.size(); ++i) {
    const double v = data.inv_w[i] * data.inv_w[i];
    const double b = std::exp(k * data.tau[i]);
    s11 += v;
    s1b += v * b;
    sbb += v * b * b;
    s1y += v * data.y[i];
    sby += v * b * data.y[i];
  }
  double c = 0.0, phi = 0.0;
  if (has_offset) {
    const double det = s11 * sbb - s1b * s1b;
    if (det > 1e-12 * s11 * sbb) {
      c = (s11 * sby - s1b * s1y) / det;
      phi = (sbb * s1y - s1b * sby) / det;
    }
    if (!(c > kMinAmplitude)) {  // Non-positive (or degenerate) amplitude: offset only.
      c = kMinAmplitude;
      phi = (s1y - c * s1b) / s11;
    }
  } else {
    c = sbb > 0 ? sby / sbb : 0.0;
    c = std::max(c, kMinAmplitude);
  }
  point->a = std::log(c);
  point->k = k;
  point->phi = phi;
  double ssr = 0.0;
  for (std::size_t i = 0; i < data.y.size(); ++i) {
    const double r = (data.y[i] - phi - c * std::exp(k * data.tau[i])) * data.inv_w[i];
    ssr += r * r;
  }
  return ssr;
}

std::optional<WorkingPoint> LogLinearGuess(const ScaledData& data, bool has_offset) {
  double phi0 = 0.0;
  if (has_offset) {
    const auto [lo, hi] = std::minmax_element(data.y.begin(), data.y.end());
    phi0 = *lo - 0.05 * (*hi - *lo) - 1e-9;
  }
  double n = 0, st = 0, sl = 0, stt = 0, stl = 0;
  for (std::size_t i = 0; i < data.y.size(); ++i) {
    if (!(data.y[i] > phi0)) continue;
    const double l = std::log(data.y[i] - phi0);
    n += 1;
    st += data.tau[i];
    sl += l;
    stt += data.tau[i] * data.tau[i];
    stl += data.tau[i] * l;
  }
  const double det = n * stt - st * st;
  if (n < 2 || !(det > 0)) return std::nullopt;
  WorkingPoint point;
  point.k = std::clamp((n * stl - st * sl) / det, -kMaxExponent / 2, kMaxExponent / 2);
  point.a = (sl - point.k * st) / n;
  point.phi = phi0;
  if (!std::isfinite(point.a)) return std::nullopt;
  return point;
}

std::optional<WorkingPoint> DirectSearchRate(const ScaledData& data, bool has_offset,
                                             double k_bound) {
  struct Context {
    const ScaledData* data;
    bool has_offset;
  } context{&data, has_offset};
  auto objective = [](unsigned /*n*/, const double* x, double* /*grad*/, void* raw) {
    const auto* ctx = static_cast<const Context*>(raw);
    WorkingPoint unused;
    const double ssr = ProfileAtRate(*ctx->data, ctx->has_offset, x[0], &unused);
    return std::isfinite(ssr) ? ssr : std::numeric_limits<double>::max();
  };
  try {
    nlopt::opt opt(nlopt::GN_DIRECT_L, 1);
    opt.set_lower_bounds(std::vector<double>{-k_bound});
    opt.set_upper_bounds(std::vector<double>{k_bound});
    opt.set_min_objective(objective, &context);
    opt.set_maxeval(300);
    opt.set_xtol_abs(1e-6 * k_bound);
    std::vector<double> x{0.1 * k_bound};
    double best = 0.0;
    opt.optimize(x, best);
    WorkingPoint point;
    ProfileAtRate(data, has_offset, x[0], &point);
    return point;
  } catch (const std::exception&) {
    return std::nullopt;  // The other starts still run; NLopt failing is not fatal.
  }
}

}  // namespace bt::fit::internal
