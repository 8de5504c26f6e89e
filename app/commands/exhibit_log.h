// The exhibit's log file (`vvrt exhibit --log FILE`, docs/exhibit.md): every line also goes to
// stderr (journald keeps it under systemd); the file is capped in size by rotation — when a line
// would take it past the cap, FILE becomes FILE.1 (FILE.1 becomes FILE.2, … up to `keep` old
// files, the oldest dropped) and a new FILE begins. A file that cannot be written is said once on
// stderr and the exhibit goes on: a full disk must not stop it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace vvrt::cli {

class RotatingLog {
 public:
  RotatingLog(std::string path, std::uint64_t maxBytes, int keep);
  ~RotatingLog();
  RotatingLog(const RotatingLog&) = delete;
  RotatingLog& operator=(const RotatingLog&) = delete;

  void write(const std::string& line);  // one line, without its newline
  const std::string& path() const { return path_; }

 private:
  void open();
  void rotate();
  std::string path_;
  std::uint64_t maxBytes_;
  int keep_;
  std::FILE* file_ = nullptr;
  std::uint64_t size_ = 0;
  bool failed_ = false;
};

}  // namespace vvrt::cli
