// The undeclared-effect tests' problem: one generated record, the first half fitted and the
// second half held out, each against the same declared twin.
#pragma once

#include <vector>

#include "update/update.h"

namespace bt::testing {

inline update::UpdateProblem FitFirstHalfHoldOutSecond(const std::vector<double>& x, double fs_hz,
                                                       const twin::TwinParameters& declared,
                                                       update::Family family) {
  update::Case c;
  c.fs_hz = fs_hz;
  c.declared = declared;
  c.family = family;
  update::UpdateProblem problem;
  const auto middle = x.begin() + static_cast<long>(x.size() / 2);
  c.label = "first half";
  c.samples.assign(x.begin(), middle);
  problem.fit.push_back(c);
  c.label = "second half";
  c.samples.assign(middle, x.end());
  problem.holdout.push_back(c);
  problem.holdout_description = "second half";
  return problem;
}

}  // namespace bt::testing
