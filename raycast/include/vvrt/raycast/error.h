// Errors a user can cause (bad files, bad scene fields). Each message names what and where;
// the CLI prints it and exits non-zero. Programming errors use VVRT_CHECK instead.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace vvrt {

// Bad input: a file or value the user gave. what() is a complete, user-facing sentence.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A volume that cannot be read or represented (truncated, wrong dims, too large, ...).
class VolumeError : public InputError {
 public:
  using InputError::InputError;
};

// A scene or transfer-function file (or CLI value) with a wrong field.
class SceneError : public InputError {
 public:
  using InputError::InputError;
};

[[noreturn]] void checkFailed(const char* expr, const char* file, int line, const std::string& msg);

}  // namespace vvrt

// Programming errors: fatal, prints the expression and the values given.
#define VVRT_CHECK(cond, msg)                                               \
  do {                                                                      \
    if (!(cond)) {                                                          \
      std::ostringstream vvrt_check_os_;                                    \
      vvrt_check_os_ << msg;                                                \
      ::vvrt::checkFailed(#cond, __FILE__, __LINE__, vvrt_check_os_.str()); \
    }                                                                       \
  } while (0)
