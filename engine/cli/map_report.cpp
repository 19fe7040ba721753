#include "cli/map_report.h"

#include <filesystem>
#include <utility>

#include "cli/report_script.h"

namespace esv::cli {

namespace fs = std::filesystem;

int report_map_folder(const std::string& dir, const std::string& format, std::string python,
                      const std::string& report_script) {
  const fs::path script = fs::path(report_script).parent_path() / "report_map.py";
  return run_report_script(script.string(), dir, format, std::move(python));
}

}  // namespace esv::cli
