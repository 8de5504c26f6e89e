// `vvrt bench`: placeholder until the speed–accuracy sweep lands.
#include "commands/commands.h"
#include "vvrt/raycast/error.h"

namespace vvrt::cli {
void addBenchCommand(CLI::App& app, Action& action) {
  CLI::App* c = app.add_subcommand("bench", "measure the speed-accuracy trade of a scene (coming)");
  c->callback([&action] { action = []() -> int { throw InputError("bench: not implemented yet"); }; });
}
}  // namespace vvrt::cli
