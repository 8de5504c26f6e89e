// Runs the `vvrt` command line in-process with std::cout and std::cerr captured, for the app's
// tests (the exit code and both streams, as a user sees them).
#pragma once

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "vvrt/app/commands/cli.h"

namespace vvrt::test {

struct CliResult {
  int code = 0;
  std::string out, err;
};

// Runs `vvrt ARGS...`; the streams are restored even when the command throws.
inline CliResult runCli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  std::streambuf* oldOut = std::cout.rdbuf(out.rdbuf());
  std::streambuf* oldErr = std::cerr.rdbuf(err.rdbuf());
  CliResult r;
  try {
    r.code = cli::run(args);
  } catch (...) {
    std::cout.rdbuf(oldOut);
    std::cerr.rdbuf(oldErr);
    throw;
  }
  std::cout.rdbuf(oldOut);
  std::cerr.rdbuf(oldErr);
  r.out = out.str();
  r.err = err.str();
  return r;
}

}  // namespace vvrt::test
