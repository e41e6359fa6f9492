#include "common/json_schema.h"

#include <cmath>
#include <set>

#include "common/error.h"

namespace bt {
namespace {

using nlohmann::json;

bool IsType(const json& v, const std::string& type) {
  if (type == "object") return v.is_object();
  if (type == "array") return v.is_array();
  if (type == "string") return v.is_string();
  if (type == "boolean") return v.is_boolean();
  if (type == "null") return v.is_null();
  if (type == "integer") {
    if (v.is_number_integer()) return true;
    if (!v.is_number_float()) return false;
    // A float counts as an integer only when integral and inside the 32-bit range: the loaders
    // read integer fields into int, and casting a larger double is undefined behaviour (found by
    // fuzz_calibration_json: 4.09444e+36, docs/reliability.md finding 7).
    const double d = v.get<double>();
    return std::isfinite(d) && std::abs(d) <= 2147483647.0 && std::trunc(d) == d;
  }
  if (type == "number") return v.is_number();
  throw ConfigError("JSON schema: unknown type '" + type + "'");
}

class Validator {
 public:
  explicit Validator(const json& root) : root_(root) {}

  void Check(const json& schema, const json& v, const std::string& path) {
    static const std::set<std::string> kKnown = {
        "$schema", "$id",         "$defs",      "$ref",
        "title",   "description", "type",       "enum",
        "const",   "required",    "properties", "additionalProperties",
        "items",   "minItems",    "minimum",    "exclusiveMinimum",
        "maximum", "examples",    "default"};
    if (schema.is_boolean()) {
      if (!schema.get<bool>()) errors_.push_back(path + ": no value allowed here");
      return;
    }
    for (auto it = schema.begin(); it != schema.end(); ++it)
      if (!kKnown.count(it.key()))
        throw ConfigError("JSON schema: unsupported keyword '" + it.key() + "' at " + path);
    if (schema.contains("$ref")) {
      const std::string ref = schema.at("$ref").get<std::string>();
      const std::string prefix = "#/$defs/";
      if (ref.rfind(prefix, 0) != 0)
        throw ConfigError("JSON schema: unsupported $ref '" + ref + "'");
      Check(root_.at("$defs").at(ref.substr(prefix.size())), v, path);
    }
    if (schema.contains("type")) {
      const json& t = schema.at("type");
      bool ok = false;
      std::string names;
      if (t.is_string()) {
        ok = IsType(v, t.get<std::string>());
        names = t.get<std::string>();
      } else {
        for (const auto& one : t) {
          ok = ok || IsType(v, one.get<std::string>());
          names += (names.empty() ? "" : "|") + one.get<std::string>();
        }
      }
      if (!ok) {
        errors_.push_back(path + ": expected " + names + ", found " + v.type_name());
        return;
      }
    }
    if (schema.contains("enum")) {
      bool found = false;
      for (const auto& e : schema.at("enum")) found = found || e == v;
      if (!found)
        errors_.push_back(path + ": " + v.dump() + " is not one of " + schema.at("enum").dump());
    }
    if (schema.contains("const") && schema.at("const") != v)
      errors_.push_back(path + ": must be " + schema.at("const").dump() + ", found " + v.dump());
    if (v.is_number()) {
      const double x = v.get<double>();
      if (schema.contains("minimum") && x < schema.at("minimum").get<double>())
        errors_.push_back(path + ": " + v.dump() + " < minimum " + schema.at("minimum").dump());
      if (schema.contains("exclusiveMinimum") && x <= schema.at("exclusiveMinimum").get<double>())
        errors_.push_back(path + ": " + v.dump() + " <= exclusiveMinimum " +
                          schema.at("exclusiveMinimum").dump());
      if (schema.contains("maximum") && x > schema.at("maximum").get<double>())
        errors_.push_back(path + ": " + v.dump() + " > maximum " + schema.at("maximum").dump());
    }
    if (v.is_object()) {
      if (schema.contains("required"))
        for (const auto& r : schema.at("required"))
          if (!v.contains(r.get<std::string>()))
            errors_.push_back(path + ": missing required property '" + r.get<std::string>() + "'");
      const json* props = schema.contains("properties") ? &schema.at("properties") : nullptr;
      for (auto it = v.begin(); it != v.end(); ++it) {
        const std::string child = path + "/" + it.key();
        if (props && props->contains(it.key())) {
          Check(props->at(it.key()), it.value(), child);
        } else if (schema.contains("additionalProperties")) {
          Check(schema.at("additionalProperties"), it.value(), child);
        }
      }
    }
    if (v.is_array()) {
      if (schema.contains("minItems") && v.size() < schema.at("minItems").get<std::size_t>())
        errors_.push_back(path + ": " + std::to_string(v.size()) + " items < minItems " +
                          schema.at("minItems").dump());
      if (schema.contains("items"))
        for (std::size_t i = 0; i < v.size(); ++i)
          Check(schema.at("items"), v[i], path + "/" + std::to_string(i));
    }
  }

  std::vector<std::string> errors_;

 private:
  const json& root_;
};

}  // namespace

std::vector<std::string> ValidateJsonSchema(const nlohmann::json& schema,
                                            const nlohmann::json& instance) {
  Validator v(schema);
  v.Check(schema, instance, "");
  return v.errors_;
}

}  // namespace bt
