// The `vvrt` command line (CLI11): `render`, `trace`, `bench`. Each command returns the process
// exit code; user errors print one message naming the file or flag and return non-zero.
#pragma once

#include <string>
#include <vector>

namespace vvrt::cli {

int run(int argc, char** argv);
// Convenience for tests: runs the command line given as words (without the program name).
int run(const std::vector<std::string>& args);

}  // namespace vvrt::cli
