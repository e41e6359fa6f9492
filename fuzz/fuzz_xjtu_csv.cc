// libFuzzer target: the XJTU-SY CSV reader (header + 2 columns), and GuessFormat on the file.
// The folders mimic the real layout so that the condition and bearing lookups run too.
#include "fuzz/fuzz_ingest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = bt::fuzz::WriteInput("35Hz12kN/Bearing1_1/7.csv", data, size);
  bt::fuzz::Guarded("GuessFormat", [&] { bt::ingest::GuessFormat(file); });
  bt::fuzz::ReadAndCheck(file, bt::ingest::Format::kXjtu);
  return 0;
}
