#include "common/error.h"

#include <cstdio>
#include <cstdlib>

namespace bt {

void DemandFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "bearingtwin internal error: BT_DEMAND(%s) failed at %s:%d\n", condition,
               file, line);
  std::abort();
}

}  // namespace bt
