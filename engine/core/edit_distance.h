// The Levenshtein distance of two names, for the "did you mean ...?" hint of an unknown key (a
// campaign file's, a map axis's).
#pragma once

#include <cstddef>
#include <string_view>

namespace esv {

std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace esv
