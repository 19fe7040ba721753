#include "map/map_parts.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "core/input_error.h"

namespace esv::map {

namespace fs = std::filesystem;

namespace {

// DIR/map.csv (when present) after every DIR/rank-*/map.csv, the parts sorted by name.
std::vector<fs::path> map_csv_files(const fs::path& dir, bool merged_too) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (fs::is_directory(dir, ec))
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (e.is_directory() && name.rfind("rank-", 0) == 0 && fs::exists(e.path() / "map.csv"))
        out.push_back(e.path() / "map.csv");
    }
  std::sort(out.begin(), out.end());
  if (merged_too && fs::exists(dir / "map.csv")) out.push_back(dir / "map.csv");
  return out;
}

MapCsvFile read_checked(const fs::path& csv, const std::string& identity, int n) {
  MapCsvFile f = read_map_csv(csv.string(), n);
  if (f.identity != identity)
    throw InputError(csv.string(), "--resume",
                     "was written for another map (" + f.identity + "), not " + identity);
  return f;
}

}  // namespace

void prepare_map_parts_folder(const std::string& dir, bool resume, bool force) {
  if (resume) return;
  const fs::path d(dir);
  const auto files = map_csv_files(d, true);
  if (files.empty()) return;
  if (!force)
    throw InputError(files.back().string(), "--out",
                     "a map already exists; use --resume to continue or --force to replace");
  for (const auto& f : files) {
    std::error_code ec;
    if (f.parent_path() == d)
      fs::remove(f, ec);
    else
      fs::remove_all(f.parent_path(), ec);
    if (ec) throw InputError(f.string(), "--force", "cannot remove the old map: " + ec.message());
  }
  std::error_code ec;
  fs::remove(d / "map.json", ec);
}

std::set<std::int64_t> map_points_done(const std::string& dir, const std::string& identity, int n) {
  std::set<std::int64_t> done;
  for (const auto& csv : map_csv_files(dir, true))
    for (const auto& r : read_checked(csv, identity, n).rows) done.insert(r.point);
  return done;
}

MapCsvFile merge_map_parts(const std::string& dir, const std::string& identity, int n) {
  MapCsvFile all;
  all.identity = identity;
  for (const auto& csv : map_csv_files(dir, true)) {
    MapCsvFile f = read_checked(csv, identity, n);
    for (auto& r : f.rows) all.rows.push_back(std::move(r));
  }
  const std::string merged = (fs::path(dir) / "map.csv").string();
  finish_map_csv(merged, all, n);  // point order, one row per point (the first one read)
  return read_map_csv(merged, n);
}

}  // namespace esv::map
