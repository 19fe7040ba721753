// What a campaign name and a results path may contain. A name becomes a folder (results/<name>)
// and appears in file names, so it is restricted to a portable set that no shell, path or CSV
// parser gives a meaning to; a path given by the user (--out, [output].dir) may be anything the
// file system takes except control characters (a newline in a path breaks every line-based log).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace esv {

inline constexpr std::size_t kMaxNameLength = 100;

// Why `name` is not a safe campaign name, or nothing when it is: 1 to 100 characters of
// [A-Za-z0-9._-], starting with a letter or digit (so never ".", ".." or a hidden/option-like
// name).
inline std::optional<std::string> unsafe_name_reason(std::string_view name) {
  if (name.empty()) return "must not be empty";
  if (name.size() > kMaxNameLength)
    return "has " + std::to_string(name.size()) + " characters (at most " +
           std::to_string(kMaxNameLength) + ")";
  auto alnum = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
  };
  if (!alnum(name.front())) return "must start with a letter or a digit";
  for (char c : name)
    if (!alnum(c) && c != '.' && c != '_' && c != '-')
      return "may contain only letters, digits, '.', '_' and '-' (it names the results folder)";
  return std::nullopt;
}

// Why `path` is not acceptable as a results folder, or nothing: non-empty, no control character.
inline std::optional<std::string> unsafe_path_reason(std::string_view path) {
  if (path.empty()) return "must not be empty";
  for (char c : path)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      return "must not contain control characters (newline, tab, ...)";
  return std::nullopt;
}

// `text` for a one-line message: control characters as \xNN, cut after 120 characters.
inline std::string printable(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (char c : text.substr(0, 120)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += c;
    }
  }
  if (text.size() > 120) out += "...";
  return out;
}

}  // namespace esv
