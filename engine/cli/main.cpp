// esv: verify and benchmark extremum-seeking controllers with large delays.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <string>

#include "cli/commands.h"
#include "core/input_error.h"

namespace {

// CLI11 messages can span lines (a list of choices, "Run with --help"): keep the first line.
std::string one_line(std::string text) {
  const auto nl = text.find('\n');
  if (nl != std::string::npos) text.resize(nl);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"esv: verification of extremum seeking with large delays (Theorems 1/2)"};
  app.require_subcommand(1);
  int status = 0;
  esv::cli::add_bounds_command(app, status);
  esv::cli::add_reproduce_command(app, status);
  esv::cli::add_simulate_command(app, status);
  esv::cli::add_run_command(app, status);
  esv::cli::add_report_command(app, status);
  esv::cli::add_regress_command(app, status);
  esv::cli::add_map_command(app, status);
  esv::cli::add_kernels_command(app, status);
  esv::cli::add_falsify_command(app, status);
  // An unknown command word: CLI11 would only say that a subcommand is required.
  std::string known;
  bool listed = false;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    known += (known.empty() ? "" : ", ") + sub->get_name();
    listed = listed || (argc > 1 && sub->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !listed) {
    fmt::print(stderr, "esv: error: <command line>: unknown command \"{}\" (commands: {})\n",
               argv[1], known);
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help: CLI11 prints it, status 0
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line and status 2, as for every other bad input (CLI11's own codes are 100-115).
    fmt::print(stderr, "esv: error: <command line>: {} (esv --help)\n", one_line(e.what()));
    return 2;
  } catch (const esv::InputError& e) {
    fmt::print(stderr, "esv: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "esv: internal error: {}\n", e.what());
    return 3;
  }
  return status;
}
