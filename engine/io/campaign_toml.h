// A campaign given as data (the Python module's dict, as JSON) written as campaign-file TOML, so
// that it is read and validated by the same code as a file (io/campaign_file.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace esv {

// Tables become TOML tables, arrays arrays, numbers integers or floats as they are, strings and
// booleans themselves. A null, or a value TOML cannot hold, is an InputError naming `where` and
// the key's path.
std::string campaign_toml_from_json(const nlohmann::json& campaign, const std::string& where);

}  // namespace esv
