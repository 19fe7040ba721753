// The check every results-path option of the command line shares (--out, report's DIR): a path
// may be anything the file system takes except control characters (core/safe_name.h).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "core/safe_name.h"

namespace esv::cli {

inline CLI::Validator results_path_check() {
  return CLI::Validator(
      [](std::string& path) {
        const auto why = unsafe_path_reason(path);
        return why ? *why : std::string();
      },
      "PATH");
}

// An option given with an empty value ("--family ''"): refused, since CLI11 would read it as
// the default or as not given.
inline CLI::Validator non_empty() {
  return CLI::Validator(
      [](std::string& value) { return value.empty() ? std::string("is empty") : std::string(); },
      "");
}

}  // namespace esv::cli
