// PNG in and out (stb), written through replaceFile (output_file.h), and image error statistics.
#include "vvrt/raycast/image.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

// stb's declarations only (no warnings of their own): its implementation is compiled in
// stb_image_impl.cpp.
#include <stb_image.h>
#include <stb_image_write.h>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/output_file.h"

namespace vvrt {

std::uint8_t toByte(float v) {
  if (!(v > 0.0f)) return 0;  // also NaN
  if (v >= 1.0f) return 255;
  return static_cast<std::uint8_t>(std::floor(v * 255.0f + 0.5f));
}

std::vector<std::uint8_t> toRgb8(const Image& image) {
  std::vector<std::uint8_t> rgb(image.pixels.size() * 3);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    for (int c = 0; c < 3; ++c) rgb[3 * i + std::size_t(c)] = toByte(image.pixels[i][c]);
  }
  return rgb;
}

namespace {
void appendToString(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
}
}  // namespace

void writeFileAtomic(const std::string& path, const std::string& contents) { replaceFile(path, contents); }

void writePngRgb8(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  std::string png;
  if (stbi_write_png_to_func(appendToString, &png, width, height, 3, rgb.data(), width * 3) == 0) {
    throw InputError(path + ": cannot encode the PNG (" + std::to_string(width) + "x" + std::to_string(height) + ")");
  }
  replaceFile(path, png);
}

void writePng(const std::string& path, const Image& image) {
  writePngRgb8(path, image.width, image.height, toRgb8(image));
}

std::vector<std::uint8_t> readPngRgb8(const std::string& path, int& width, int& height) {
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &width, &height, &channels, 3);
  if (!data) throw InputError(path + ": cannot read the PNG (" + stbi_failure_reason() + ")");
  std::vector<std::uint8_t> rgb(data, data + std::size_t(width) * std::size_t(height) * 3);
  stbi_image_free(data);
  return rgb;
}

ImageError compareImages(const Image& test, const Image& reference) {
  VVRT_CHECK(test.width == reference.width && test.height == reference.height,
             "image sizes differ: " << test.width << "x" << test.height << " vs " << reference.width << "x"
                                    << reference.height);
  ImageError e;
  e.pixels = test.pixels.size();
  double sq = 0;
  for (std::size_t i = 0; i < test.pixels.size(); ++i) {
    bool over = false;
    for (int c = 0; c < 3; ++c) {
      const double a = std::clamp(double(test.pixels[i][c]), 0.0, 1.0);
      const double b = std::clamp(double(reference.pixels[i][c]), 0.0, 1.0);
      const double d = std::abs(a - b);
      sq += d * d;
      e.maxAbs = std::max(e.maxAbs, d);
      over = over || std::abs(int(toByte(test.pixels[i][c])) - int(toByte(reference.pixels[i][c]))) > 1;
    }
    if (over) ++e.pixelsOver1;
  }
  e.rmse = e.pixels ? std::sqrt(sq / double(3 * e.pixels)) : 0.0;
  e.psnr = e.rmse > 0 ? 20.0 * std::log10(1.0 / e.rmse) : std::numeric_limits<double>::infinity();
  return e;
}

}  // namespace vvrt
