// Registration of each `vvrt` subcommand. Each adds its flags to `app` and sets `action` to the
// function that runs it (returning the exit code).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace vvrt::cli {

using Action = std::function<int()>;

void addRenderCommand(CLI::App& app, Action& action);
void addTraceCommand(CLI::App& app, Action& action);
void addBenchCommand(CLI::App& app, Action& action);
// The top-level flags of `vvrt` itself: with no subcommand it opens the desktop window.
void addDesktopFlags(CLI::App& app, Action& action);

}  // namespace vvrt::cli
