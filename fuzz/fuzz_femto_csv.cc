// libFuzzer target: the FEMTO CSV reader (6 columns, ',' or ';', clock columns), its ListRun
// (which parses the clock of each file's first line) and GuessFormat.
#include "fuzz/fuzz_ingest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = bt::fuzz::WriteInput("Bearing1_1/acc_00001.csv", data, size);
  bt::fuzz::Guarded("GuessFormat", [&] { bt::ingest::GuessFormat(file); });
  bt::fuzz::Guarded("FemtoReader::ListRun", [&] {
    const auto refs =
        bt::ingest::MakeReader(bt::ingest::Format::kFemto)->ListRun(file.parent_path());
    bt::fuzz::Check(refs.size() == 1 && refs[0].time_s == 0,
                    "ListRun of one file must give time 0");
  });
  bt::fuzz::ReadAndCheck(file, bt::ingest::Format::kFemto);
  return 0;
}
