// Runs one of the report scripts (scripts/report*.py: matplotlib, Agg) on a results folder with
// an argument vector (never a shell): `python script DIR --format FORMAT`, then checks that it
// wrote DIR/report.FORMAT. Shared by the map, falsify and outside reports.
#pragma once

#include <string>

namespace esv::cli {

// The Python that runs esv's scripts: `given` (--python) when not empty, else $ESV_PYTHON when set
// and not empty, else /usr/bin/python3 (Debian's, with the packages scripts/setup.sh installs).
std::string python_interpreter(const std::string& given);

// python: python_interpreter(python). Returns the exit status (0 written,
// 2 plotting failed, with one line on stderr); throws InputError for a missing script or Python.
int run_report_script(const std::string& script, const std::string& dir, const std::string& format,
                      std::string python);

}  // namespace esv::cli
