#include "ingest/recording.h"

#include <cmath>

#include "common/error.h"
#include "common/validate.h"

namespace bt::ingest {

void BearingGeometry::Validate() const {
  const std::string owner = "BearingGeometry(" + id + ")";
  if (!(ball_diameter_m > 0) || !std::isfinite(ball_diameter_m))
    RejectOption(owner, "ball_diameter_m", ball_diameter_m, "> 0");
  if (!(pitch_diameter_m > ball_diameter_m) || !std::isfinite(pitch_diameter_m))
    RejectOption(owner, "pitch_diameter_m", pitch_diameter_m, "> ball_diameter_m");
  if (num_balls < 3) RejectOption(owner, "num_balls", num_balls, ">= 3");
  if (!(contact_angle_rad >= 0 && contact_angle_rad < M_PI / 2))
    RejectOption(owner, "contact_angle_rad", contact_angle_rad, "in [0, pi/2)");
}

const char* FaultTypeName(FaultType f) {
  switch (f) {
    case FaultType::kNone:
      return "none";
    case FaultType::kOuterRace:
      return "outer";
    case FaultType::kInnerRace:
      return "inner";
    case FaultType::kBall:
      return "ball";
    case FaultType::kCage:
      return "cage";
    case FaultType::kCombined:
      return "combined";
    case FaultType::kUnknown:
      break;
  }
  return "unknown";
}

FaultType ParseFaultType(const std::string& name) {
  for (FaultType f :
       {FaultType::kNone, FaultType::kOuterRace, FaultType::kInnerRace, FaultType::kBall,
        FaultType::kCage, FaultType::kCombined, FaultType::kUnknown}) {
    if (name == FaultTypeName(f)) return f;
  }
  throw ConfigError("unknown fault type '" + name +
                    "'; expected one of none, outer, inner, ball, cage, combined, unknown");
}

std::size_t Recording::ChannelIndex(const std::string& name) const {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i].name == name) return i;
  std::string have;
  for (const auto& c : channels) have += (have.empty() ? "" : ", ") + c.name;
  throw DataError("'" + source_file + "': no channel named '" + name + "' (channels: " + have +
                  ")");
}

}  // namespace bt::ingest
