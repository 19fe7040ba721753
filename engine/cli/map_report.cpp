#include "cli/map_report.h"

#include <fmt/core.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "core/input_error.h"

extern char** environ;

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
  std::vector<std::string> argv{python, script.string(), dir, "--format", format};
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  std::fflush(stdout);
  pid_t pid = 0;
  int status = 0;
  int rc = 127;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, args.data(), environ) == 0) {
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  const fs::path written = fs::path(dir) / ("report." + format);
  if (rc != 0 || !fs::exists(written)) {
    fmt::print(stderr, "esv: error: {}: plotting failed ({} {} exited with status {})\n",
               written.string(), python, script.string(), rc);
    return 2;
  }
  fmt::print("report: {}\n", written.string());
  return 0;
}

}  // namespace esv::cli
