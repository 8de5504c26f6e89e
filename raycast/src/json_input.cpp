// JSON input files with bounded size and depth (json_input.h).
#include "json_input.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include "vvrt/raycast/error.h"

namespace vvrt::json_input {

namespace {

// The library's message without its "[json.exception.parse_error.101] " prefix.
std::string libraryReason(const nlohmann::json::exception& e) {
  std::string msg = e.what();
  if (const auto p = msg.find("] "); p != std::string::npos) msg = msg.substr(p + 2);
  for (char& c : msg) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = '?';
  }
  return msg;
}

// The depth of the deepest array/object, scanning outside strings; stops at the first place
// deeper than kMaxDepth and reports its line.
void checkDepth(const std::string& text, const std::string& where) {
  int depth = 0, line = 1;
  bool inString = false, escaped = false;
  for (const char c : text) {
    if (c == '\n') ++line;
    if (inString) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') inString = false;
      continue;
    }
    if (c == '"') inString = true;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth) {
        throw SceneError(where + ":" + std::to_string(line) + ": nested deeper than " + std::to_string(kMaxDepth) +
                         " levels (the limit, docs/limits.md)");
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

}  // namespace

std::string readFile(const std::string& path, const std::string& what) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw SceneError(path + ": cannot open the " + what + " (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw SceneError(path + ": is a directory, not a " + what);
  }
  std::string text;
  char buffer[1 << 16];
  while (true) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      const int err = errno;
      ::close(fd);
      throw SceneError(path + ": cannot read the " + what + " (" + std::strerror(err) + ")");
    }
    if (got == 0) break;
    text.append(buffer, std::size_t(got));
    if (text.size() > kMaxFileBytes) {
      ::close(fd);
      throw SceneError(path + ": larger than " + std::to_string(kMaxFileBytes) + " bytes, the limit for a " + what +
                       " (docs/limits.md)");
    }
  }
  ::close(fd);
  return text;
}

nlohmann::json parse(const std::string& text, const std::string& where) {
  if (text.size() > kMaxFileBytes) {
    throw SceneError(where + ": larger than " + std::to_string(kMaxFileBytes) + " bytes, the limit (docs/limits.md)");
  }
  checkDepth(text, where);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::out_of_range& e) {
    // Numbers such as 1e400 that no double holds.
    throw SceneError(where + ": a number is out of range (" + libraryReason(e) + ")");
  } catch (const nlohmann::json::exception& e) {
    throw SceneError(where + ": not valid JSON (" + libraryReason(e) + ")");
  }
}

ObjectReader::ObjectReader(const nlohmann::json& object, std::string where, std::string path, const char* whole)
    : object_(object), where_(std::move(where)), path_(std::move(path)) {
  if (!object_.is_object()) fail(path_.empty() ? whole : path_, "must be an object");
}

bool ObjectReader::has(const std::string& key) {
  seen_.insert(key);
  return object_.contains(key);
}

const nlohmann::json& ObjectReader::at(const std::string& key) {
  seen_.insert(key);
  return object_[key];
}

void ObjectReader::integer(const std::string& key, int& out, int lo, int hi) {
  if (!has(key)) return;
  out = checkedInteger(at(key), field(key), lo, hi);
}

int ObjectReader::checkedInteger(const nlohmann::json& v, const std::string& name, int lo, int hi) const {
  const std::string range = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  if (!v.is_number_integer()) fail(name, "must be " + range);
  // The file's value as 64 bits (unsigned when non-negative), compared before any narrowing.
  const bool inRange = v.is_number_unsigned()
                           ? v.get<std::uint64_t>() <= std::uint64_t(hi) && std::int64_t(v.get<std::uint64_t>()) >= lo
                           : v.get<std::int64_t>() >= lo && v.get<std::int64_t>() <= hi;
  if (!inRange) fail(name, "must be " + range + ", got " + v.dump());
  return int(v.get<std::int64_t>());
}

void ObjectReader::boolean(const std::string& key, bool& out) {
  if (!has(key)) return;
  const nlohmann::json& v = at(key);
  if (!v.is_boolean()) fail(field(key), "must be true or false");
  out = v.get<bool>();
}

void ObjectReader::string(const std::string& key, std::string& out) {
  if (!has(key)) return;
  const nlohmann::json& v = at(key);
  if (!v.is_string()) fail(field(key), "must be a string");
  out = v.get<std::string>();
}

void ObjectReader::finish() const {
  for (auto it = object_.begin(); it != object_.end(); ++it)
    if (!seen_.count(it.key())) fail(field(it.key()), "is not a known field");
}

void ObjectReader::fail(const std::string& name, const std::string& what) const {
  throw SceneError(where_ + ": field '" + name + "' " + what);
}

std::string resolvePath(const std::string& p, const std::string& baseDir) {
  if (p.empty() || p.rfind("builtin:", 0) == 0 || p.rfind("preset:", 0) == 0 || baseDir.empty()) return p;
  const std::filesystem::path path(p);
  if (path.is_absolute()) return p;
  return (std::filesystem::path(baseDir) / path).lexically_normal().string();
}

}  // namespace vvrt::json_input
