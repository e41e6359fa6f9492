#include "common/progress.h"

#include <cstdio>

namespace bt {

void Progress::Report(const std::string& message) const {
  if (quiet_) return;
  std::fprintf(stderr, "%s\n", message.c_str());
  std::fflush(stderr);
}

void Progress::Step(const std::string& stage, long done, long total) const {
  if (quiet_ || total <= 0) return;
  const long every = total >= 10 ? total / 10 : 1;
  if (done != total && done % every != 0) return;
  std::fprintf(stderr, "%s: %ld/%ld (%.0f%%)\n", stage.c_str(), done, total,
               100.0 * static_cast<double>(done) / static_cast<double>(total));
  std::fflush(stderr);
}

}  // namespace bt
