#include "cli/map_report.h"

#include <fmt/core.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "cli/child_process.h"
#include "core/input_error.h"

namespace esv::cli {

namespace fs = std::filesystem;

int report_map_folder(const std::string& dir, const std::string& format, std::string python,
                      const std::string& report_script) {
  const fs::path script = fs::path(report_script).parent_path() / "report_map.py";
  if (!fs::exists(script)) throw InputError(script.string(), "", "map report script not found");
  if (python.empty()) {
    const char* env = std::getenv("ESV_PYTHON");
    python = env && *env ? env : "/usr/bin/python3";
  }
  if (access(python.c_str(), X_OK) != 0)
    throw InputError(python, "--python", "not an executable Python (set --python or ESV_PYTHON)");
  std::string why;
  const int rc = run_child_process({python, script.string(), dir, "--format", format}, why);
  const fs::path written = fs::path(dir) / ("report." + format);
  if (rc != 0 || !fs::exists(written)) {
    fmt::print(stderr, "esv: error: {}: plotting failed ({} {} {})\n", written.string(), python,
               script.string(),
               rc < 0 ? "could not start: " + why : fmt::format("exited with status {}", rc));
    return 2;
  }
  fmt::print("report: {}\n", written.string());
  return 0;
}

}  // namespace esv::cli
