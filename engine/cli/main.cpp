// esv: verify and benchmark extremum-seeking controllers with large delays.
#include <fmt/core.h>

#include <exception>
#include <string>
#include <vector>

#include "cli/cli_app.h"
#include "core/input_error.h"

int main(int argc, char** argv) {
  try {
    return esv::cli::run_cli(std::vector<std::string>(argv, argv + argc));
  } catch (const esv::InputError& e) {
    fmt::print(stderr, "esv: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "esv: internal error: {}\n", e.what());
    return 3;
  }
}
