// PNG and frames.jsonl writing for the runtime's dumps.
#include "vvrt/tests/xr_runtime/frame_dump.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

// The implementation lives here, static, so that this library exports none of stb's symbols
// (a client such as vvrt links its own copy).
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace vvrt::xrrt {

std::string dumpDirectory() {
  const char* dir = std::getenv("VVRT_XR_DUMP_DIR");
  return dir ? std::string(dir) : std::string();
}

bool writePngAtomically(const std::string& path, uint32_t width, uint32_t height, const std::vector<uint8_t>& rgba,
                        std::string& error) {
  if (rgba.size() != size_t(width) * height * 4) {
    error = "internal: pixel buffer size does not match " + std::to_string(width) + "x" + std::to_string(height);
    return false;
  }
  // Alpha is dropped: an opaque-blend headset shows colour only.
  std::vector<uint8_t> rgb(size_t(width) * height * 3);
  for (size_t i = 0, n = size_t(width) * height; i < n; ++i) {
    std::memcpy(&rgb[i * 3], &rgba[i * 4], 3);
  }
  const std::string temporary = path + ".tmp" + std::to_string(getpid());
  if (!stbi_write_png(temporary.c_str(), int(width), int(height), 3, rgb.data(), int(width * 3))) {
    error = "cannot write " + temporary;
    std::remove(temporary.c_str());
    return false;
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    error = "cannot rename " + temporary + " to " + path + ": " + std::strerror(errno);
    std::remove(temporary.c_str());
    return false;
  }
  return true;
}

bool appendLine(const std::string& path, const std::string& line, std::string& error) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = "cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  const std::string text = line + "\n";
  const ssize_t written = ::write(fd, text.data(), text.size());
  const int writeErrno = errno;
  ::close(fd);
  if (written != ssize_t(text.size())) {
    error = "cannot append to " + path + ": " + (written < 0 ? std::strerror(writeErrno) : "short write");
    return false;
  }
  return true;
}

}  // namespace vvrt::xrrt
