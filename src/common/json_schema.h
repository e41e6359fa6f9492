// A small JSON Schema validator for the subset of draft 2020-12 that bearingtwin's own schemas
// use (docs/*.schema.json): type, enum, const, required, properties, additionalProperties (bool),
// items, minItems, minimum, exclusiveMinimum, maximum, pattern-free strings, $ref to "#/$defs/x".
// It lets tests and loaders check exported files against the published schema itself, rather
// than against a second hand-written copy of it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace bt {

/// Returns the violations of `instance` against `schema`, each as "<json pointer>: <rule>".
/// Empty means valid. Unsupported keywords in the schema are a ConfigError (so that a schema
/// never silently checks less than it says).
std::vector<std::string> ValidateJsonSchema(const nlohmann::json& schema,
                                            const nlohmann::json& instance);

}  // namespace bt
