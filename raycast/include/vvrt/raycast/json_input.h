// Reading a JSON input file (scene, transfer function, raw sidecar, exhibit config) with the
// limits of docs/limits.md checked before the JSON library sees the text, so that a hostile file
// can neither exhaust memory (size) nor the stack (nesting depth), and every parse failure names
// the file in our words rather than the library's.
#pragma once

#include <cstddef>
#include <set>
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

// One JSON object read field by field, strictly: a wrong type or a value out of range names the
// field's path, and a field nobody read is unknown (finish()). The scene files and the exhibit's
// config read with it; each adds its own typed readers (floats and vectors, seconds and keys).
class ObjectReader {
 public:
  // `whole`: what a top-level value that is no object is called ("the scene", "the config").
  ObjectReader(const nlohmann::json& object, std::string where, std::string path, const char* whole = "the file");

  // null is present (and then the wrong type), not absent: a wrong value never passes silently.
  bool has(const std::string& key);
  const nlohmann::json& at(const std::string& key);
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& where() const { return where_; }

  // An integer in [lo, hi], checked on the 64-bit value the file holds so nothing wraps.
  void integer(const std::string& key, int& out, int lo, int hi);
  int checkedInteger(const nlohmann::json& v, const std::string& name, int lo, int hi) const;
  void boolean(const std::string& key, bool& out);
  void string(const std::string& key, std::string& out);

  // Call when done: any field not read is unknown.
  void finish() const;
  // Throws SceneError "WHERE: field 'NAME' WHAT".
  [[noreturn]] void fail(const std::string& name, const std::string& what) const;

 private:
  const nlohmann::json& object_;
  std::string where_;
  std::string path_;
  std::set<std::string> seen_;
};

// A path from a file, relative to `baseDir` (the file's folder); `builtin:`, `preset:`, an
// absolute path and an empty one are kept as they are.
std::string resolvePath(const std::string& p, const std::string& baseDir);

}  // namespace vvrt::json_input
