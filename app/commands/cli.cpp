// `vvrt`: the subcommands, and the one place where a user error becomes a message and an exit
// code (2 for bad flags, 1 for bad input files or values).
#include "vvrt/app/commands/cli.h"

#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "vvrt/app/commands/commands.h"
#include "vvrt/app/commands/terminal_text.h"
#include "vvrt/raycast/error.h"

namespace vvrt::cli {

int run(int argc, char** argv) {
  CLI::App app{"VVRT — Virtual Volume Raycaster: how volume raycasting turns a voxel grid into an image"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", std::string("vvrt ") + VVRT_VERSION);
  Action action;
  addDesktopFlags(app, action);
  addRenderCommand(app, action);
  addTraceCommand(app, action);
  addBenchCommand(app, action);
  addExportCommand(app, action);
  addExhibitCommand(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are successes; every other parse error is bad usage (docs/cli.md).
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "vvrt: " << terminalSafe(e.what()) << "\nRun with --help for more information.\n";
    return 2;
  }
  // Every message may quote a file name or file contents: printed terminal-safe.
  try {
    return action ? action() : 2;
  } catch (const UsageError& e) {
    std::cerr << "vvrt: " << terminalSafe(e.what()) << "\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "vvrt: " << terminalSafe(e.what()) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "vvrt: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "vvrt: " << terminalSafe(e.what()) << "\n";
    return 1;
  }
}

int run(const std::vector<std::string>& args) {
  std::vector<std::string> words{"vvrt"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  return run(int(argv.size()), argv.data());
}

}  // namespace vvrt::cli
