#pragma once
namespace bt::calibrate::internal {
/// docs/calibration.schema.json, embedded at build time (src/calibrate/CMakeLists.txt).
extern const char kCalibrationSchemaText[];
}  // namespace bt::calibrate::internal
