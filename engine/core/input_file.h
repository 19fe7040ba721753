// A file that esv reads back (a results folder's files, a counterexample, a baseline): a folder or
// a device in its place is bad input, refused with one line before a stream reads it (reading a
// folder through std::ifstream throws from inside the library; a FIFO would block).
#pragma once

#include <filesystem>
#include <string>

#include "core/input_error.h"

namespace esv {

// InputError(path, key) when `path` exists but is not a regular file; a missing path is left to
// the caller's own message.
inline void require_regular_file(const std::string& path, const std::string& key = "") {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw InputError(path, key, "is not a regular file (a folder or a device?)");
}

}  // namespace esv
