#include "common/validate.h"

#include <charconv>
#include <cmath>

#include "common/error.h"

namespace bt {

std::string FormatValue(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  BT_DEMAND(result.ec == std::errc());
  return std::string(buf, result.ptr);
}

void RejectOption(std::string_view owner, std::string_view field, double value,
                  std::string_view rule) {
  std::string what;
  what.append(owner).append("::").append(field).append(" = ").append(FormatValue(value));
  what.append("; must be ").append(rule);
  throw ConfigError(what);
}

}  // namespace bt
