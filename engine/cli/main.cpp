// esv: verify and benchmark extremum-seeking controllers with large delays.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "cli/commands.h"
#include "core/input_error.h"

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
  esv::cli::add_falsify_command(app, status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const esv::InputError& e) {
    fmt::print(stderr, "esv: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "esv: internal error: {}\n", e.what());
    return 3;
  }
  return status;
}
