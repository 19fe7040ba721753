// What `esv falsify` reports of the computed worst ΔD (search/bilevel_search.h): the bracket per
// coordinate in falsify.json ("computed" beside "search" and "random" of the asymptotic
// objective) and its terminal lines.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "search/bilevel_search.h"

namespace esv {

// counterexamples[i]: the file name ΔD*_i's judged case was saved as ("" when none).
nlohmann::json worst_delay_json(const BilevelOutcome& b,
                                const std::vector<std::string>& counterexamples);
std::vector<std::string> worst_delay_lines(const BilevelOutcome& b);

}  // namespace esv
