// Writes a full-size synthetic XJTU-SY-like run-to-failure run for the calibrate benchmark:
//   bench_calibrate_make_run DIR [NUM_SNAPSHOTS] [SNAPSHOT_LENGTH]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "calibrate/generate.h"
#include "common/error.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIR [NUM_SNAPSHOTS=339] [SNAPSHOT_LENGTH=32768]\n", argv[0]);
    return 2;
  }
  bt::calibrate::SyntheticRun s;  // UER204, 37.5 Hz, 11 kN, outer race, 25.6 kHz: Bearing2_5.
  s.num_snapshots = argc > 2 ? std::atol(argv[2]) : 339;
  s.snapshot_length = argc > 3 ? std::atol(argv[3]) : 32768;
  const double life = s.interval_s * (s.num_snapshots - 1);
  s.onset_s = 0.45 * life;
  s.initial_width_m = 0.15e-3;
  s.rate_per_s = std::log(1.0e-3 / s.initial_width_m) / (life - s.onset_s);
  s.max_width_m = 1.2e-3;
  try {
    bt::calibrate::WriteSyntheticRun(s, argv[1], 2, bt::Progress(false));
  } catch (const bt::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return static_cast<int>(e.exit_code());
  }
  return 0;
}
