// What a window or headless screenshot shows besides the contract's default background, for the
// tests that check "something was drawn" without a reference image.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace vvrt::test {

// Pixels of an RGB8 image that are not the background (0.68 → 173 in 8 bits) by more than a
// rounding step.
inline std::size_t nonBackgroundPixels(const std::vector<std::uint8_t>& rgb) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    bool other = false;
    for (std::size_t c = 0; c < 3; ++c) other = other || std::abs(int(rgb[i + c]) - 173) > 2;
    n += other ? 1u : 0u;
  }
  return n;
}

}  // namespace vvrt::test
