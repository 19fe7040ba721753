// JSON that esv reads back from a file (a counterexample, summary.json, falsify.json, a baseline,
// the falsify journal): nesting deeper than kMaxJsonDepth is bad input, refused while parsing,
// because destroying a deeper document recurses once per level and would overflow the stack.
#pragma once

#include <istream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/input_error.h"

namespace esv {

inline constexpr int kMaxJsonDepth = 512;

// Parses `in` (nlohmann::json::parse_error on malformed text, as json::parse does); InputError
// naming `path` when the nesting is deeper than kMaxJsonDepth.
template <class Source>
nlohmann::json parse_json_input(Source&& in, const std::string& path) {
  return nlohmann::json::parse(
      std::forward<Source>(in), [&path](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
        if (depth > kMaxJsonDepth)
          throw InputError(path, "",
                           "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        return true;
      });
}

}  // namespace esv
