// A file of rows that a command appends to as its work finishes and that a resume continues
// (cases.csv, map.csv): begun with its head (the identity line and the column names), each row
// flushed as it is written (a SIGKILL loses at most the row being written), a resume cut back to
// the rows read whole (a torn last row dropped) before it appends.
//
// csv_number() is how every such file writes a double: 17 significant digits (it reads back to
// the same double), NaN (a figure that is not there) as `nan`, ±inf as `inf` and `-inf`; strtod,
// Python's float() and pandas read all three.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace esv {

std::string csv_number(double v);

class RowFileWriter {
 public:
  // Creates (or replaces) `path` holding `head`; errors are InputError(path, key, ...), `key`
  // naming the setting that chose the folder.
  static RowFileWriter open_new(const std::string& path, std::string_view head,
                                const std::string& key);
  // Cuts `path` to its first `valid_bytes` and appends after them.
  static RowFileWriter open_resume(const std::string& path, std::uintmax_t valid_bytes,
                                   const std::string& key);
  RowFileWriter(RowFileWriter&& other) noexcept;
  RowFileWriter(const RowFileWriter&) = delete;
  RowFileWriter& operator=(const RowFileWriter&) = delete;
  RowFileWriter& operator=(RowFileWriter&&) = delete;
  ~RowFileWriter();
  void append(std::string_view text);  // as given (rows end in '\n'), then fflush

 private:
  RowFileWriter(std::FILE* f, std::string path, std::string key)
      : f_(f), path_(std::move(path)), key_(std::move(key)) {}
  std::FILE* f_ = nullptr;
  std::string path_, key_;
};

}  // namespace esv
