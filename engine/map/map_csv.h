// map.csv: one row per grid point, every figure of map_point.h. Line 1 is "# esv map v2 <identity>"
// (the campaign, the design and the case count: a resume must match it), line 2 the column names.
// Numbers are written by csv_number (results/row_file.h: 17 significant digits, so they read back
// to the same double; a figure that is not there is `nan`), a whole number that is not there is an
// empty field, and text fields hold no comma or quote. Rows are appended as points
// finish (any order) and flushed; finish_map_csv() rewrites the file sorted by point, so the file
// is the same for any thread count and after a resume.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "judge/map_point.h"
#include "results/row_file.h"

namespace esv::map {

std::vector<std::string> map_columns(int n);
std::string format_row(const MapRow& row, int n);

// A row read back: column name -> field text.
struct CsvRow {
  std::int64_t point = -1;
  std::string line;  // without the newline
  std::map<std::string, std::string> field;
  double number(const std::string& column) const;  // NaN when empty or absent
};

struct MapCsvFile {
  std::string identity;
  std::vector<CsvRow> rows;        // complete rows only, in file order
  std::uintmax_t valid_bytes = 0;  // length of the part that holds them (a torn last line after)
};

// Reads path; throws InputError when it is not a map.csv of `n` channels.
MapCsvFile read_map_csv(const std::string& path, int n);

// Appends rows (opens new with the header, or a resume: cuts a torn last line first).
class MapCsvWriter {
 public:
  static MapCsvWriter open_new(const std::string& path, const std::string& identity, int n);
  static MapCsvWriter open_resume(const std::string& path, std::uintmax_t valid_bytes);
  void write_line(const std::string& line);  // appends line + '\n' and flushes

 private:
  explicit MapCsvWriter(RowFileWriter file) : file_(std::move(file)) {}
  RowFileWriter file_;
};

// Rewrites path with its rows sorted by point (atomically: a temporary file, then rename).
void finish_map_csv(const std::string& path, const MapCsvFile& file, int n);

}  // namespace esv::map
