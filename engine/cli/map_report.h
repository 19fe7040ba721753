// `esv report DIR` for a map folder (DIR/map.json, written by `esv map`): runs
// scripts/report_map.py beside scripts/report.py (an argument vector, never a shell), which draws
// DIR/report/map_*.png and writes DIR/report.md or DIR/report.html.
#pragma once

#include <string>

namespace esv::cli {

// Returns the exit status (0 written, 2 plotting failed or bad input). `report_script`: the path
// of scripts/report.py (report_map.py is looked up in its folder).
int report_map_folder(const std::string& dir, const std::string& format, std::string python,
                      const std::string& report_script);

}  // namespace esv::cli
