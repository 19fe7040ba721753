// Runs one of the report scripts (scripts/report*.py: matplotlib, Agg) on a results folder with
// an argument vector (never a shell): `python script DIR --format FORMAT`, then checks that it
// wrote DIR/report.FORMAT. Shared by the map, falsify and outside reports.
#pragma once

#include <string>

namespace esv::cli {

// python: --python, else $ESV_PYTHON, else /usr/bin/python3. Returns the exit status (0 written,
// 2 plotting failed, with one line on stderr); throws InputError for a missing script or Python.
int run_report_script(const std::string& script, const std::string& dir, const std::string& format,
                      std::string python);

}  // namespace esv::cli
