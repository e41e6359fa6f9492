// libFuzzer target: the Paderborn .mat reader (a struct with a 1xN struct array Y). Through a
// scratch file, as for CWRU.
#include "fuzz/fuzz_ingest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = bt::fuzz::WriteInput("paderborn/N15_M07_F10_KA01_1.mat", data, size);
  bt::fuzz::ReadAndCheck(file, bt::ingest::Format::kPaderborn);
  return 0;
}
