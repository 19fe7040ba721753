// Reading campaign files (TOML, version 1). The only place that knows toml++.
// Strict by design: an unknown key, a wrong type, a missing key, a dimension mismatch, a non-finite
// number or an out-of-range value is an InputError naming file, key and reason. The mathematical
// assumptions (A1, A5, definiteness, k_i h̄_i < 0, feasibility) are checked by bounds/.
#pragma once

#include <string>

#include "core/campaign_spec.h"

namespace esv {

// Reads and validates `path`. Throws InputError.
CampaignSpec load_campaign(const std::string& path);

// Same, from text; `file_name` is used in messages and for the default campaign name.
CampaignSpec parse_campaign(const std::string& text, const std::string& file_name);

}  // namespace esv
