// One function per `esv` subcommand; each lives in its own file in this folder. A command sets
// exit_status (0 ok, 1 checks failed, 2 bad input) instead of calling exit(), so main cleans up.
#pragma once

#include <CLI/CLI.hpp>

namespace esv::cli {

void add_bounds_command(CLI::App& app, int& exit_status);
void add_reproduce_command(CLI::App& app, int& exit_status);
void add_simulate_command(CLI::App& app, int& exit_status);
void add_run_command(CLI::App& app, int& exit_status);
void add_report_command(CLI::App& app, int& exit_status);
void add_regress_command(CLI::App& app, int& exit_status);
void add_falsify_command(CLI::App& app, int& exit_status);
void add_kernels_command(CLI::App& app, int& exit_status);
void add_map_command(CLI::App& app, int& exit_status);

}  // namespace esv::cli
