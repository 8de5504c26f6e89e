// JSON input files with bounded size and depth (json_input.h).
#include "json_input.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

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

}  // namespace vvrt::json_input
