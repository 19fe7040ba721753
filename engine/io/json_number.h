// How esv's JSON files (summary.json, the report's data, regression baselines) write a double:
// NaN and inf are not JSON numbers, so NaN -> null and ±inf -> the strings "inf"/"-inf".
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace esv {

inline nlohmann::json json_number(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

}  // namespace esv
