// Registration of each `vvrt` subcommand. Each adds its flags to `app` and sets `action` to the
// function that runs it (returning the exit code).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

#include "vvrt/raycast/error.h"

namespace vvrt::cli {

// A command line that is wrong in itself (a flag value that does not parse, is out of range, or
// contradicts another flag): exit code 2, like CLI11's own parse errors. A file that is wrong,
// or a path the system refuses, stays an InputError: exit code 1 (docs/cli.md).
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

using Action = std::function<int()>;

void addRenderCommand(CLI::App& app, Action& action);
void addTraceCommand(CLI::App& app, Action& action);
void addBenchCommand(CLI::App& app, Action& action);
void addExportCommand(CLI::App& app, Action& action);   // export.cpp: the teaching scene as glTF
void addExhibitCommand(CLI::App& app, Action& action);  // exhibit.cpp
// The top-level flags of `vvrt` itself: with no subcommand it opens the desktop window.
void addDesktopFlags(CLI::App& app, Action& action);

}  // namespace vvrt::cli
