// PLACEHOLDER until its issue lands: registers `esv reproduce` and refuses to run.
#include <fmt/core.h>

#include "cli/commands.h"

namespace esv::cli {

void add_reproduce_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand("reproduce", "(not yet available)");
  cmd->callback([&exit_status] {
    fmt::print(stderr, "esv reproduce: not yet available\n");
    exit_status = 2;
  });
}

}  // namespace esv::cli
