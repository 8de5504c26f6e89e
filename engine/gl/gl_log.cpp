// The logger's state: one sink and one level for the process, behind a mutex (GL debug
// callbacks may arrive from a driver thread when output is not synchronous).
#include "vvrt/engine/gl/gl_log.h"

#include <atomic>
#include <cstdio>
#include <utility>

namespace vvrt::gl {
namespace {

std::mutex& sinkMutex() {
  static std::mutex mutex;
  return mutex;
}
LogSink& sinkSlot() {
  static LogSink sink;
  return sink;
}
std::atomic<LogLevel> g_minimumLevel{LogLevel::Info};

void writeToStderr(LogLevel level, std::string_view message) {
  std::fprintf(stderr, "[vvrt %.*s] %.*s\n", int(toString(level).size()), toString(level).data(), int(message.size()),
               message.data());
}

}  // namespace

std::string_view toString(LogLevel level) {
  switch (level) {
    case LogLevel::Debug: return "debug";
    case LogLevel::Info: return "info";
    case LogLevel::Warning: return "warning";
    case LogLevel::Error: return "error";
  }
  return "?";
}

void log(LogLevel level, std::string_view message) {
  if (level < g_minimumLevel.load()) return;
  std::lock_guard lock(sinkMutex());
  if (sinkSlot()) {
    sinkSlot()(level, message);
  } else {
    writeToStderr(level, message);
  }
}

void setLogLevel(LogLevel minimum) { g_minimumLevel.store(minimum); }
LogLevel logLevel() { return g_minimumLevel.load(); }

LogSink setLogSink(LogSink sink) {
  std::lock_guard lock(sinkMutex());
  return std::exchange(sinkSlot(), std::move(sink));
}

LogCapture::LogCapture(LogLevel minimum) : previousLevel_(logLevel()) {
  // The sink runs under the logger's mutex; it takes only its own.
  previousSink_ = setLogSink([this](LogLevel level, std::string_view message) {
    std::lock_guard lock(mutex_);
    records_.push_back({level, std::string(message)});
  });
  setLogLevel(minimum);
}

LogCapture::~LogCapture() {
  setLogSink(std::move(previousSink_));
  setLogLevel(previousLevel_);
}

std::vector<LogCapture::Record> LogCapture::records() const {
  std::lock_guard lock(mutex_);
  return records_;
}

std::string LogCapture::text() const {
  std::lock_guard lock(mutex_);
  std::string out;
  for (const Record& record : records_) {
    out += toString(record.level);
    out += ": ";
    out += record.message;
    out += '\n';
  }
  return out;
}

bool LogCapture::contains(std::string_view needle, LogLevel minimum) const {
  std::lock_guard lock(mutex_);
  for (const Record& record : records_) {
    if (record.level >= minimum && record.message.find(needle) != std::string::npos) return true;
  }
  return false;
}

std::size_t LogCapture::count(LogLevel minimum) const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const Record& record : records_) n += record.level >= minimum ? 1 : 0;
  return n;
}

void LogCapture::clear() {
  std::lock_guard lock(mutex_);
  records_.clear();
}

}  // namespace vvrt::gl
