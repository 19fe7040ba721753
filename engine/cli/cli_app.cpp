#include "cli/cli_app.h"

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/commands.h"
#include "core/input_error.h"

namespace esv::cli {

namespace {

// CLI11 messages can span lines (a list of choices, "Run with --help"): keep the first line.
std::string one_line(std::string text) {
  const auto nl = text.find('\n');
  if (nl != std::string::npos) text.resize(nl);
  return text;
}

}  // namespace

int run_cli(const std::vector<std::string>& args) {
  CLI::App app{"esv: verification of extremum seeking with large delays (Theorems 1/2)"};
  app.require_subcommand(1);
  int status = 0;
  add_bounds_command(app, status);
  add_reproduce_command(app, status);
  add_simulate_command(app, status);
  add_run_command(app, status);
  add_report_command(app, status);
  add_regress_command(app, status);
  add_map_command(app, status);
  add_kernels_command(app, status);
  add_falsify_command(app, status);
  // An unknown command word: CLI11 would only say that a subcommand is required.
  std::string known;
  bool listed = false;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    known += (known.empty() ? "" : ", ") + sub->get_name();
    listed = listed || (args.size() > 1 && sub->get_name() == args[1]);
  }
  if (args.size() > 1 && !args[1].empty() && args[1][0] != '-' && !listed)
    throw InputError("<command line>", "",
                     fmt::format("unknown command \"{}\" (commands: {})", args[1], known));
  std::vector<char*> argv;
  std::vector<std::string> copy = args.empty() ? std::vector<std::string>{"esv"} : args;
  for (std::string& a : copy) argv.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::Success& e) {  // --help: CLI11 prints it, status 0
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line and status 2, as for every other bad input (CLI11's own codes are 100-115).
    throw InputError("<command line>", "", one_line(e.what()) + " (esv --help)");
  }
  std::fflush(stdout);
  return status;
}

}  // namespace esv::cli
