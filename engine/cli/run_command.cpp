// PLACEHOLDER until its issue lands: registers `esv run` and refuses to run.
#include <fmt/core.h>

#include "cli/commands.h"

namespace esv::cli {

void add_run_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand("run", "(not yet available)");
  cmd->callback([&exit_status] {
    fmt::print(stderr, "esv run: not yet available\n");
    exit_status = 2;
  });
}

}  // namespace esv::cli
