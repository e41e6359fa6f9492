// The one artifact type of ingest: a recording of one snapshot (or one record) of a bearing.
//
// Measured data and twin data are both Recordings, so every later stage (features, fit,
// calibration, update) treats them by the same code path.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace bt::ingest {

/// Rolling-bearing geometry. SI units; angles in radians.
struct BearingGeometry {
  std::string id;                  ///< Catalog id, e.g. "6205", "uer204"; empty if ad hoc.
  double ball_diameter_m = 0.0;    ///< d.
  double pitch_diameter_m = 0.0;   ///< D.
  int num_balls = 0;               ///< n.
  double contact_angle_rad = 0.0;  ///< φ.
  void Validate() const;           ///< Throws ConfigError naming the bad field.
};

/// Operating condition of a snapshot. Zero means "unknown".
struct OperatingCondition {
  double shaft_speed_hz = 0.0;  ///< f_r = rpm / 60.
  double radial_load_n = 0.0;
};

/// Fault label, as declared by a dataset or a simulation.
enum class FaultType { kUnknown, kNone, kOuterRace, kInnerRace, kBall, kCage, kCombined };

/// "none", "outer", "inner", "ball", "cage", "combined", "unknown".
const char* FaultTypeName(FaultType f);
/// Inverse of FaultTypeName; throws ConfigError listing the accepted names.
FaultType ParseFaultType(const std::string& name);

struct Channel {
  std::string name;        ///< e.g. "horizontal", "DE", "vibration_1".
  std::string unit = "g";  ///< Acceleration unit of `samples`.
  std::vector<double> samples;
};

struct Recording {
  std::vector<Channel> channels;
  double sample_rate_hz = 0.0;
  double time_s = 0.0;  ///< Start of this snapshot within its run (0 for one-off records).
  OperatingCondition condition;
  BearingGeometry bearing;  ///< Empty id when unknown.
  FaultType fault = FaultType::kUnknown;
  std::string source_file;  ///< Path the samples came from ("" for twin output in memory).
  std::vector<std::string>
      warnings;  ///< Non-fatal issues found while reading (e.g. short snapshot).

  std::size_t num_samples() const { return channels.empty() ? 0 : channels.front().samples.size(); }
  double duration_s() const { return sample_rate_hz > 0 ? num_samples() / sample_rate_hz : 0.0; }
  /// Index of the channel called `name`; throws DataError naming the source file if absent.
  std::size_t ChannelIndex(const std::string& name) const;
};

}  // namespace bt::ingest
