// Robust statistics and the Student-t quantile: the one home for every module (fit, calibrate,
// prognosis, update).
#pragma once

#include <vector>

namespace bt {

/// Median of `values` (mean of the two middle values for an even count). Requires non-empty.
double Median(std::vector<double> values);

/// Median of the finite entries of `values`; NaN when there is none.
double FiniteMedian(std::vector<double> values);

/// 1.4826·median(|x − median(x)|): a consistent estimate of σ for Gaussian data that ignores
/// up to half of the points being outliers. Requires non-empty.
double MadScale(const std::vector<double>& values);

/// The 0.975 quantile of Student's t with `dof` >= 1 degrees of freedom: exact table values
/// for dof <= 10, Abramowitz & Stegun 26.7.5 (Cornish–Fisher, four terms) above, which is within
/// 1e-4 of the table for dof > 10.
double StudentT975(int dof);

}  // namespace bt
