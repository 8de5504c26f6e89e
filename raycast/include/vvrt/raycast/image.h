// A float RGB image and its PNG form (RENDERING.md §7: round(clamp(P,0,1)·255), halves up).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace vvrt {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> pixels;  // row-major, row 0 at the top

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(std::size_t(w) * std::size_t(h), glm::vec3(0.0f)) {}
  glm::vec3& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  const glm::vec3& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

// 8-bit channel value of a display value (clamp, ×255, round half up).
std::uint8_t toByte(float v);
std::vector<std::uint8_t> toRgb8(const Image& image);
// Writes through replaceFile (output_file.h): atomically, only over a regular file, keeping its
// mode. Throws InputError naming the path and the OS reason.
void writePng(const std::string& path, const Image& image);
void writePngRgb8(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);
// Reads an 8-bit RGB(A) PNG (for tests and comparisons); throws InputError.
std::vector<std::uint8_t> readPngRgb8(const std::string& path, int& width, int& height);
// Writes text through replaceFile (output_file.h). Throws InputError naming the path.
void writeFileAtomic(const std::string& path, const std::string& contents);

// Error statistics of `test` against `reference` (same size), per channel over all pixels.
struct ImageError {
  double rmse = 0;
  double maxAbs = 0;
  double psnr = 0;              // dB, against a peak of 1 (inf when identical)
  std::size_t pixelsOver1 = 0;  // pixels with any channel off by more than 1/255 (8-bit values)
  std::size_t pixels = 0;
};
ImageError compareImages(const Image& test, const Image& reference);

}  // namespace vvrt
