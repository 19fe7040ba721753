// How esv's JSON files (summary.json, the report's data, regression baselines) write a double:
// NaN and inf are not JSON numbers, so NaN -> null and ±inf -> the strings "inf"/"-inf".
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

namespace esv {

inline nlohmann::json json_number(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

// An array of json_number()s.
inline nlohmann::json json_numbers(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const double x : v) a.push_back(json_number(x));
  return a;
}
inline nlohmann::json json_numbers(const Eigen::VectorXd& v) {
  return json_numbers(std::vector<double>(v.data(), v.data() + v.size()));
}

}  // namespace esv
