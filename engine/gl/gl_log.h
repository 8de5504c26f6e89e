// A tiny leveled logger for the engine: GL debug output, shader errors and context creation
// report through it. It owns where messages go (stderr by default, or a sink a test or the UI
// installs) and the level below which they are dropped. It does not format or rate-limit.
#pragma once

#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace vvrt::gl {

enum class LogLevel { Debug, Info, Warning, Error };
std::string_view toString(LogLevel level);

using LogSink = std::function<void(LogLevel level, std::string_view message)>;

// Sends `message` to the sink when `level` is at or above the minimum level.
void log(LogLevel level, std::string_view message);
// Messages below `minimum` are dropped (default Info: GL notifications are Debug).
void setLogLevel(LogLevel minimum);
LogLevel logLevel();
// Installs a sink and returns the previous one; an empty sink restores the stderr default.
LogSink setLogSink(LogSink sink);

// Records every message while it lives (and lowers the level to `minimum`), then restores the
// previous sink and level. For tests: `LogCapture capture; ...; EXPECT_TRUE(capture.contains(..))`.
class LogCapture {
 public:
  struct Record {
    LogLevel level;
    std::string message;
  };

  explicit LogCapture(LogLevel minimum = LogLevel::Debug);
  ~LogCapture();
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  std::vector<Record> records() const;
  // All messages, one a line, each prefixed with its level ("error: ...").
  std::string text() const;
  // True when one message at `minimum` or above contains `needle`.
  bool contains(std::string_view needle, LogLevel minimum = LogLevel::Debug) const;
  std::size_t count(LogLevel minimum = LogLevel::Debug) const;
  void clear();

 private:
  mutable std::mutex mutex_;
  std::vector<Record> records_;
  LogSink previousSink_;
  LogLevel previousLevel_;
};

}  // namespace vvrt::gl

// Streams `expr` into a message, built only when `level` passes the filter:
//   VVRT_LOG(LogLevel::Warning, "shader '" << name << "' failed");
#define VVRT_LOG(level, expr)                       \
  do {                                              \
    if ((level) >= ::vvrt::gl::logLevel()) {        \
      std::ostringstream vvrt_log_os_;              \
      vvrt_log_os_ << expr;                         \
      ::vvrt::gl::log((level), vvrt_log_os_.str()); \
    }                                               \
  } while (0)
