// JPEG decoding for glTF textures through libjpeg-turbo, bounded for hostile files: the size is
// checked from the header before any pixel is decoded, a progressive file may have at most
// kMaxJpegScans scans (a many-scan file is libjpeg's known way to take minutes), and a corrupt
// stream libjpeg would only warn about is refused.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vvrt {

inline constexpr int kMaxJpegScans = 256;

// True when bytes start like a JPEG (the SOI marker).
bool looksLikeJpeg(const std::uint8_t* bytes, std::size_t size);

// Decodes to RGBA8 (alpha 255), refusing images wider or taller than maxSide or whose RGBA8
// pixels would exceed maxBytes. On failure returns false and says why in *error.
bool decodeJpeg(const std::uint8_t* bytes, std::size_t size, int maxSide, std::size_t maxBytes, int& width, int& height,
                std::vector<std::uint8_t>& rgba, std::string* error);

}  // namespace vvrt
