// Option checks, the one way every Options::Validate() reports a bad field:
//   ConfigError("Struct::field = value; must be rule")
// with the value in its shortest exact form (1e-07, not std::to_string's 0.000000).
#pragma once

#include <string>
#include <string_view>

namespace bt {

/// `v` in the shortest form that reads back to the same double ("1e-07", "0.1", "900", "nan").
std::string FormatValue(double v);

/// Throws ConfigError("<owner>::<field> = <value>; must be <rule>").
[[noreturn]] void RejectOption(std::string_view owner, std::string_view field, double value,
                               std::string_view rule);

/// RejectOption(owner, field, value, rule) unless `ok`.
inline void RequireOption(bool ok, std::string_view owner, std::string_view field, double value,
                          std::string_view rule) {
  if (!ok) RejectOption(owner, field, value, rule);
}

}  // namespace bt
