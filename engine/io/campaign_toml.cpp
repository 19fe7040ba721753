#include "io/campaign_toml.h"

#include <toml++/toml.h>

#include <cmath>
#include <sstream>

#include "core/input_error.h"

namespace esv {

namespace {

// One value at `path` (for messages); tables only as array elements' parents are refused: a
// campaign file has no arrays of tables.
template <class Insert>
void convert(const nlohmann::json& v, const std::string& where, const std::string& path,
             const Insert& insert);

toml::array to_array(const nlohmann::json& a, const std::string& where, const std::string& path) {
  toml::array out;
  for (std::size_t k = 0; k < a.size(); ++k)
    convert(a[k], where, path + "[" + std::to_string(k) + "]",
            [&](auto&& node) { out.push_back(std::forward<decltype(node)>(node)); });
  return out;
}

toml::table to_table(const nlohmann::json& o, const std::string& where, const std::string& path) {
  toml::table out;
  for (const auto& [key, value] : o.items()) {
    const std::string at = path.empty() ? key : path + "." + key;
    convert(value, where, at,
            [&](auto&& node) { out.insert_or_assign(key, std::forward<decltype(node)>(node)); });
  }
  return out;
}

template <class Insert>
void convert(const nlohmann::json& v, const std::string& where, const std::string& path,
             const Insert& insert) {
  switch (v.type()) {
    case nlohmann::json::value_t::object:
      if (path.find('[') != std::string::npos)
        throw InputError(where, path, "a table inside an array is not a campaign value");
      insert(to_table(v, where, path));
      return;
    case nlohmann::json::value_t::array:
      insert(to_array(v, where, path));
      return;
    case nlohmann::json::value_t::boolean:
      insert(v.get<bool>());
      return;
    case nlohmann::json::value_t::string:
      insert(v.get<std::string>());
      return;
    case nlohmann::json::value_t::number_integer:
      insert(v.get<std::int64_t>());
      return;
    case nlohmann::json::value_t::number_unsigned: {
      const auto u = v.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(INT64_MAX))
        throw InputError(where, path, "integer above 2^63 - 1");
      insert(static_cast<std::int64_t>(u));
      return;
    }
    case nlohmann::json::value_t::number_float: {
      const double d = v.get<double>();
      if (!std::isfinite(d)) throw InputError(where, path, "must be finite");
      insert(d);
      return;
    }
    default:
      throw InputError(where, path, "has no value (None/null)");
  }
}

}  // namespace

std::string campaign_toml_from_json(const nlohmann::json& campaign, const std::string& where) {
  if (!campaign.is_object()) throw InputError(where, "", "a campaign must be a table (a dict)");
  std::ostringstream out;
  out << toml::toml_formatter(to_table(campaign, where, ""));
  return out.str() + "\n";
}

}  // namespace esv
