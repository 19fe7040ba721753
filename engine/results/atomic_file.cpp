#include "results/atomic_file.h"

#include <fstream>

#include "core/input_error.h"

namespace esv {

namespace fs = std::filesystem;

void replace_file_atomically(const fs::path& path,
                             const std::function<void(const std::string& temporary)>& fill,
                             const std::string& key) {
  const fs::path tmp = path.string() + ".tmp";
  fill(tmp.string());
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw InputError(path.string(), key, "cannot write: " + ec.message());
}

void write_file_atomically(const fs::path& path, std::string_view text, const std::string& key) {
  replace_file_atomically(
      path,
      [&](const std::string& tmp) {
        std::ofstream out(tmp, std::ios::trunc | std::ios::binary);
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.flush();
        if (!out) throw InputError(path.string(), key, "cannot write");
      },
      key);
}

}  // namespace esv
