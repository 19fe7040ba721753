// Every file of a results folder that is rewritten whole (summary.json, map.json, a merged
// cases.csv, a counterexample, JUnit XML, ...) is written to a temporary beside it, flushed and
// renamed over it: a reader, a crash or a SIGKILL never sees a torn file.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace esv {

// `text` as the whole of `path`. InputError(path, key, "cannot write...") when it cannot.
void write_file_atomically(const std::filesystem::path& path, std::string_view text,
                           const std::string& key);

// The same with the content written by `fill(temporary path)` (e.g. a row writer of its own).
void replace_file_atomically(const std::filesystem::path& path,
                             const std::function<void(const std::string& temporary)>& fill,
                             const std::string& key);

}  // namespace esv
