// libFuzzer target: LoadCalibration (`generate --from FILE.json`), which reads the file, parses
// it and runs CalibrationFromJson. Every bad document must be a DataError; an accepted one
// must convert back to JSON without throwing.
#include "calibrate/calibration_json.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = bt::fuzz::WriteInput("results/xjtu_2_5.json", data, size);
  bt::fuzz::Guarded("LoadCalibration", [&] {
    const bt::calibrate::Calibration c = bt::calibrate::LoadCalibration(file);
    (void)bt::calibrate::ToJson(c).dump();
  });
  return 0;
}
