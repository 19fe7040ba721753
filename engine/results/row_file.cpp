#include "results/row_file.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/input_error.h"

namespace esv {

std::string csv_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

RowFileWriter RowFileWriter::open_new(const std::string& path, std::string_view head,
                                      const std::string& key) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(path, key, std::string("cannot write: ") + std::strerror(errno));
  RowFileWriter w(f, path, key);
  if (std::fwrite(head.data(), 1, head.size(), f) != head.size() || std::fflush(f) != 0)
    throw InputError(path, key, "cannot write the header");
  return w;
}

RowFileWriter RowFileWriter::open_resume(const std::string& path, std::uintmax_t valid_bytes,
                                         const std::string& key) {
  std::error_code ec;
  std::filesystem::resize_file(path, valid_bytes, ec);
  if (ec) throw InputError(path, key, "cannot cut the torn last row: " + ec.message());
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (!f) throw InputError(path, key, std::string("cannot append: ") + std::strerror(errno));
  return RowFileWriter(f, path, key);
}

RowFileWriter::RowFileWriter(RowFileWriter&& o) noexcept
    : f_(o.f_), path_(std::move(o.path_)), key_(std::move(o.key_)) {
  o.f_ = nullptr;
}

RowFileWriter::~RowFileWriter() {
  if (f_) std::fclose(f_);
}

void RowFileWriter::append(std::string_view text) {
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size() || std::fflush(f_) != 0)
    throw InputError(path_, key_, "cannot write a row");
}

}  // namespace esv
