// How esv's JSON files (summary.json, counterexamples, the report's data, regression baselines)
// write a double, and read it back: NaN and inf are not JSON numbers, so NaN -> null and ±inf ->
// the strings "inf"/"-inf".
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace esv {

inline nlohmann::json json_number(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

// The double json_number() wrote: null -> NaN, "inf"/"-inf" -> ±inf; anything else but a number
// throws nlohmann::json::type_error (as get<double>() does).
inline double number_from_json(const nlohmann::json& j) {
  if (j.is_null()) return NAN;
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    if (s == "inf") return INFINITY;
    if (s == "-inf") return -INFINITY;
  }
  return j.get<double>();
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
