#include "commands/cli.h"

#include <iostream>

namespace vvrt::cli {

int run(int, char**) {
  std::cerr << "vvrt: not built yet\n";
  return 1;
}

int run(const std::vector<std::string>&) { return 1; }

}  // namespace vvrt::cli
