#include "cli/report_script.h"

#include <fmt/core.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "cli/child_process.h"
#include "core/input_error.h"

namespace esv::cli {

namespace fs = std::filesystem;

std::string python_interpreter(const std::string& given) {
  if (!given.empty()) return given;
  const char* env = std::getenv("ESV_PYTHON");
  return env && *env ? env : "/usr/bin/python3";
}

int run_report_script(const std::string& script, const std::string& dir, const std::string& format,
                      std::string python) {
  if (!fs::exists(script)) throw InputError(script, "", "report script not found");
  python = python_interpreter(python);
  if (access(python.c_str(), X_OK) != 0)
    throw InputError(python, "--python", "not an executable Python (set --python or ESV_PYTHON)");
  std::string why;
  const int rc = run_child_process({python, script, dir, "--format", format}, why);
  const fs::path written = fs::path(dir) / ("report." + format);
  // Status 2: the script refused an input file on its one line, naming the file and the field.
  if (rc == 2) return 2;
  if (rc != 0 || !fs::exists(written)) {
    fmt::print(stderr, "esv: error: {}: plotting failed ({} {} {})\n", written.string(), python,
               script,
               rc < 0 ? "could not start: " + why : fmt::format("exited with status {}", rc));
    return 2;
  }
  fmt::print("report: {}\n", written.string());
  return 0;
}

}  // namespace esv::cli
