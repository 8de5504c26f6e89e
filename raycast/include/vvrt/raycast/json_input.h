// Reading a JSON input file (scene, transfer function, raw sidecar, exhibit config) with the
// limits of docs/limits.md checked before the JSON library sees the text, so that a hostile file
// can neither exhaust memory (size) nor the stack (nesting depth), and every parse failure names
// the file in our words rather than the library's.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace vvrt::json_input {

constexpr std::size_t kMaxFileBytes = std::size_t(1) << 20;  // 1 MiB: a scene or TF is a few KiB
constexpr int kMaxDepth = 32;                                // the deepest valid scene needs 4

// Reads at most kMaxFileBytes of `path` (a FIFO or device is read only that far); throws
// SceneError "PATH: is a directory", "PATH: cannot open (strerror)", "PATH: larger than ...".
// `what` says what the file is for ("scene file").
std::string readFile(const std::string& path, const std::string& what);

// Parses `text` after checking its nesting depth; `where` names the source in messages. Throws
// SceneError naming `where` (and the line for a nesting or syntax error).
nlohmann::json parse(const std::string& text, const std::string& where);

}  // namespace vvrt::json_input
