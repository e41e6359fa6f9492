// libFuzzer target: the CWRU .mat reader. matio only reads from a named file, so every input
// is written to a scratch file first (on /dev/shm when available); that write, and matio's own
// open/close, are most of the time per execution (docs/reliability.md).
#include "fuzz/fuzz_ingest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // 105 is in the catalog (12 kHz, inner race), so the catalog branch runs.
  const auto file = bt::fuzz::WriteInput("cwru/105.mat", data, size);
  bt::fuzz::ReadAndCheck(file, bt::ingest::Format::kCwru);
  return 0;
}
