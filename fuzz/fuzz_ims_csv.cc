// libFuzzer target: the IMS reader (blank-separated, 4 or 8 columns) and GuessFormat.
#include "fuzz/fuzz_ingest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = bt::fuzz::WriteInput("2nd_test/2004.02.12.10.32.39", data, size);
  bt::fuzz::Guarded("GuessFormat", [&] { bt::ingest::GuessFormat(file); });
  bt::fuzz::ReadAndCheck(file, bt::ingest::Format::kIms);
  return 0;
}
