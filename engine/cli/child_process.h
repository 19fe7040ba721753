// Runs a helper program (the plotting script) from an argument vector: no shell ever sees the
// arguments, so a campaign name or a path cannot be read as a command.
#pragma once

#include <string>
#include <vector>

namespace esv::cli {

// Spawns argv[0] (an absolute path) with argv and waits for it. Returns its exit status, 128 + the
// signal number when a signal ended it, or -1 when it could not be started (errno-style reason
// in `error`).
int run_child_process(const std::vector<std::string>& argv, std::string& error);

}  // namespace esv::cli
