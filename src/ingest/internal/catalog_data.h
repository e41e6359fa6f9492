// The parsed catalog, for the readers (CWRU rates and nominal speeds, Paderborn bearing codes).
#pragma once

#include <nlohmann/json.hpp>

namespace bt::ingest::internal {

/// The whole datasets/catalog.json, parsed once. ConfigError if it cannot be found or parsed.
const nlohmann::json& CatalogJson();

}  // namespace bt::ingest::internal
