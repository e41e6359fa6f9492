// TwinParameters as JSON: the parameter files of `simulate --params` and the .params.json
// sidecars. Strict: "schema_version" must be kSchemaVersion, every field must be present, and
// unknown keys are rejected (ConfigError naming the key path). Enums are strings.
#pragma once

#include <nlohmann/json.hpp>

#include "twin/twin_parameters.h"

namespace bt::twin {

inline constexpr int kTwinParametersSchemaVersion = 1;

void to_json(nlohmann::json& j, const TwinParameters& p);
/// Throws ConfigError naming the offending key path, then runs p.Validate().
void from_json(const nlohmann::json& j, TwinParameters& p);

}  // namespace bt::twin
