// Machine-readable form of a Guarantee (esv bounds --json; reused by the later issues).
#pragma once

#include <nlohmann/json.hpp>

#include "bounds/guarantee.h"

namespace esv {

// Optional values are null when absent; +inf never appears (absent bounds are null).
nlohmann::json to_json(const Guarantee& g, bool with_trace);

}  // namespace esv
