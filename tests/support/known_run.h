// A short XJTU-like twin run whose degradation is known by construction: healthy for 15 min,
// then a spall growing exponentially from 0.3 mm to 1 mm over the remaining 24 min
// (40 snapshots a minute apart). Shared by the calibrate and close-loop tests.
#pragma once

#include <cmath>

#include "calibrate/generate.h"

namespace bt::test_support {

inline calibrate::SyntheticRun KnownShortRun() {
  calibrate::SyntheticRun s;
  s.snapshot_length = 8192;
  s.num_snapshots = 40;
  s.interval_s = 60;
  s.onset_s = 15 * 60;
  s.initial_width_m = 0.3e-3;
  s.rate_per_s = std::log(1.0 / 0.3) / (24 * 60.0);
  s.max_width_m = 1.5e-3;
  s.noise_std_g = 0.5;
  s.seed = 11;
  return s;
}

}  // namespace bt::test_support
