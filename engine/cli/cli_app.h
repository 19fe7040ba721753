// The whole `esv` command line as one function: main() and the Python module (python/) parse
// with the same CLI11 app and run the same commands, so both give the same results.
#pragma once

#include <string>
#include <vector>

namespace esv::cli {

// Runs `esv ARGS...` (args[0] is the program name) and returns its exit status. Bad input,
// command-line parse errors included, is thrown as InputError (one line); a bug as another
// std::exception. --help prints and returns 0.
int run_cli(const std::vector<std::string>& args);

}  // namespace esv::cli
