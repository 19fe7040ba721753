// esv: verify and benchmark extremum-seeking controllers with large delays.
#include <fmt/core.h>

#include <exception>
#include <filesystem>
#include <ios>
#include <string>
#include <vector>

#include "cli/cli_app.h"
#include "core/input_error.h"

namespace {

// An error is one line on stderr whatever text it quotes (a value from a file, a path): a line
// break in it is printed as \n.
std::string one_line(const std::string& text) {
  std::string s;
  for (const char c : text)
    s += c == '\n' ? std::string("\\n") : c == '\r' ? "\\r" : std::string(1, c);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return esv::cli::run_cli(std::vector<std::string>(argv, argv + argc));
  } catch (const esv::InputError& e) {
    fmt::print(stderr, "esv: error: {}\n", one_line(e.what()));
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the system refuses (too long, a loop of links, no permission) is the user's input.
    fmt::print(stderr, "esv: error: {}: {}\n", one_line(e.path1().string()),
               one_line(e.code().message()));
    return 2;
  } catch (const std::ios_base::failure& e) {
    // A file that cannot be read (the readers refuse the known cases by name first).
    fmt::print(stderr, "esv: error: <input>: a file could not be read: {}\n", one_line(e.what()));
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "esv: internal error: {}\n", e.what());
    return 3;
  }
}
