// `esv kernels`: the simulation kernels built into this executable, whether this CPU runs each,
// and which one `--kernel auto` picks (ESV_KERNEL included).
#include <fmt/core.h>

#include <stdexcept>

#include "cli/commands.h"
#include "core/input_error.h"
#include "sim/batched_kernel.h"

namespace esv::cli {

void add_kernels_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand(
      "kernels", "list the simulation kernels (one per instruction set) and the one auto picks");
  cmd->callback([&exit_status] {
    fmt::print("{}", describe_kernels());
    try {
      fmt::print("auto picks: {}\n", choose_kernel("auto").name());
    } catch (const std::invalid_argument& e) {
      throw InputError("ESV_KERNEL", "--kernel", e.what());
    }
    exit_status = 0;
  });
}

}  // namespace esv::cli
