// The exhibit's size-capped log file (exhibit_log.h).
#include "vvrt/app/commands/exhibit_log.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

namespace vvrt::cli {

namespace fs = std::filesystem;

RotatingLog::RotatingLog(std::string path, std::uint64_t maxBytes, int keep)
    : path_(std::move(path)), maxBytes_(std::max<std::uint64_t>(maxBytes, 1024)), keep_(std::max(1, keep)) {
  open();
}

RotatingLog::~RotatingLog() {
  if (file_) std::fclose(file_);
}

void RotatingLog::open() {
  std::error_code ec;
  if (const fs::path parent = fs::path(path_).parent_path(); !parent.empty()) fs::create_directories(parent, ec);
  file_ = std::fopen(path_.c_str(), "a");
  if (!file_) {
    if (!failed_) std::cerr << "vvrt exhibit: cannot write the log " << path_ << " (" << std::strerror(errno) << ")\n";
    failed_ = true;
    return;
  }
  std::fseek(file_, 0, SEEK_END);
  const long at = std::ftell(file_);
  size_ = at > 0 ? std::uint64_t(at) : 0;
}

void RotatingLog::rotate() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
  std::error_code ec;
  fs::remove(path_ + "." + std::to_string(keep_), ec);
  for (int i = keep_ - 1; i >= 1; --i)
    fs::rename(path_ + "." + std::to_string(i), path_ + "." + std::to_string(i + 1), ec);
  fs::rename(path_, path_ + ".1", ec);
  open();
}

void RotatingLog::write(const std::string& line) {
  if (file_ && size_ > 0 && size_ + line.size() + 1 > maxBytes_) rotate();
  if (!file_) return;
  std::fputs(line.c_str(), file_);
  std::fputc('\n', file_);
  std::fflush(file_);  // a crash loses no line: the log is what the technician reads after one
  size_ += line.size() + 1;
}

}  // namespace vvrt::cli
