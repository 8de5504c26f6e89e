// Volume storage and the stored-value → density map (RENDERING.md §1).
#include "vvrt/raycast/volume.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <new>

#include "vvrt/raycast/error.h"

namespace vvrt {

void checkFailed(const char* expr, const char* file, int line, const std::string& msg) {
  std::cerr << "VVRT_CHECK failed: " << expr << " at " << file << ":" << line;
  if (!msg.empty()) std::cerr << ": " << msg;
  std::cerr << std::endl;
  std::abort();
}

const char* toString(DType type) {
  switch (type) {
    case DType::UInt8: return "uint8";
    case DType::UInt16: return "uint16";
    case DType::Int16: return "int16";
    case DType::Float32: return "float32";
  }
  return "?";
}

bool parseDType(const std::string& text, DType& out) {
  if (text == "uint8" || text == "u8") {
    out = DType::UInt8;
    return true;
  }
  if (text == "uint16" || text == "u16") {
    out = DType::UInt16;
    return true;
  }
  if (text == "int16" || text == "i16") {
    out = DType::Int16;
    return true;
  }
  if (text == "float32" || text == "f32" || text == "float") {
    out = DType::Float32;
    return true;
  }
  return false;
}

std::size_t bytesPerVoxel(DType type) {
  switch (type) {
    case DType::UInt8: return 1;
    case DType::UInt16:
    case DType::Int16: return 2;
    case DType::Float32: return 4;
  }
  return 1;
}

Volume::Volume(glm::ivec3 dims, DType type, glm::vec3 spacing) : dims_(dims), dtype_(type) {
  if (dims.x < 1 || dims.y < 1 || dims.z < 1) {
    throw VolumeError("volume dimensions must be at least 1 each, got " + std::to_string(dims.x) + "x" +
                      std::to_string(dims.y) + "x" + std::to_string(dims.z));
  }
  // Overflow-checked product: the size in bytes must fit in size_t (and in a sane limit).
  std::size_t count = 1;
  for (int i = 0; i < 3; ++i) {
    const auto n = static_cast<std::size_t>(dims[i]);
    if (count > std::numeric_limits<std::size_t>::max() / n) {
      throw VolumeError("volume dimensions overflow: " + std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" +
                        std::to_string(dims.z));
    }
    count *= n;
  }
  const std::size_t bpv = bytesPerVoxel(type);
  if (count > std::numeric_limits<std::size_t>::max() / bpv) {
    throw VolumeError("volume too large: " + std::to_string(count) + " voxels");
  }
  // Indices in the tracer are computed in size_t but texture sizes and glm::ivec3 hold ints.
  constexpr std::size_t kMaxBytes = std::size_t(1) << 36;  // 64 GiB: beyond any machine we target
  if (count * bpv > kMaxBytes) {
    throw VolumeError("volume too large: " + std::to_string(count * bpv) + " bytes (limit " +
                      std::to_string(kMaxBytes) + ")");
  }
  voxelCount_ = count;
  try {
    storage_.assign(count * bpv, std::byte{0});
  } catch (const std::bad_alloc&) {
    throw VolumeError("not enough memory for a volume of " + std::to_string(count * bpv) + " bytes");
  }
  setSpacing(spacing);
  if (type == DType::Int16) valueRange_ = {-32768.0f, 32767.0f};
  updateDensityMap();
}

void Volume::setSpacing(glm::vec3 spacing) {
  for (int i = 0; i < 3; ++i) {
    if (!(spacing[i] > 0.0f) || !std::isfinite(spacing[i])) {
      throw VolumeError("volume spacing must be positive and finite, got " + std::to_string(spacing.x) + "," +
                        std::to_string(spacing.y) + "," + std::to_string(spacing.z));
    }
  }
  spacing_ = spacing;
}

void Volume::setValueRange(float lo, float hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    throw VolumeError("value range must be finite, got [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  valueRange_ = {lo, hi};
  updateDensityMap();
}

void Volume::updateDensityMap() {
  switch (dtype_) {
    case DType::UInt8:
      densityScale_ = 1.0f / 255.0f;
      densityOffset_ = 0.0f;
      return;
    case DType::UInt16:
      densityScale_ = 1.0f / 65535.0f;
      densityOffset_ = 0.0f;
      return;
    case DType::Int16:
    case DType::Float32: {
      const float lo = valueRange_.x, hi = valueRange_.y;
      // A constant volume (hi == lo) maps to density 0 everywhere rather than dividing by 0.
      const float width = hi - lo;
      if (!(width > 0.0f) || !std::isfinite(1.0f / width)) {
        densityScale_ = 0.0f;
        densityOffset_ = 0.0f;
      } else {
        densityScale_ = 1.0f / width;
        densityOffset_ = -lo / width;
      }
      return;
    }
  }
}

void Volume::computeValueRange() {
  if (dtype_ != DType::Int16 && dtype_ != DType::Float32) return;
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  if (dtype_ == DType::Int16) {
    const auto* v = as<std::int16_t>();
    for (std::size_t i = 0; i < voxelCount_; ++i) {
      lo = std::min(lo, float(v[i]));
      hi = std::max(hi, float(v[i]));
    }
  } else {
    const auto* v = as<float>();
    for (std::size_t i = 0; i < voxelCount_; ++i) {
      if (!std::isfinite(v[i])) continue;
      lo = std::min(lo, v[i]);
      hi = std::max(hi, v[i]);
    }
  }
  if (lo > hi) lo = hi = 0.0f;  // no finite voxel at all
  setValueRange(lo, hi);
}

std::size_t Volume::sanitizeNonFinite() {
  if (dtype_ != DType::Float32) return 0;
  auto* v = as<float>();
  // The replacement must be the low end of the *final* range, which is computed from the finite
  // voxels: find their minimum first.
  float lo = std::numeric_limits<float>::max();
  std::size_t bad = 0;
  for (std::size_t i = 0; i < voxelCount_; ++i) {
    if (std::isfinite(v[i])) lo = std::min(lo, v[i]);
    else ++bad;
  }
  if (bad == 0) return 0;
  if (lo == std::numeric_limits<float>::max()) lo = 0.0f;
  for (std::size_t i = 0; i < voxelCount_; ++i) {
    if (!std::isfinite(v[i])) v[i] = lo;
  }
  sanitizedVoxels += bad;
  return bad;
}

float Volume::density(int x, int y, int z) const {
  const std::size_t i = index(x, y, z);
  float stored = 0.0f;
  switch (dtype_) {
    case DType::UInt8: stored = float(as<std::uint8_t>()[i]); break;
    case DType::UInt16: stored = float(as<std::uint16_t>()[i]); break;
    case DType::Int16: stored = float(as<std::int16_t>()[i]); break;
    case DType::Float32: stored = as<float>()[i]; break;
  }
  return std::clamp(stored * densityScale_ + densityOffset_, 0.0f, 1.0f);
}

void Volume::setDensity(int x, int y, int z, float d) {
  const std::size_t i = index(x, y, z);
  d = std::clamp(d, 0.0f, 1.0f);
  switch (dtype_) {
    case DType::UInt8: as<std::uint8_t>()[i] = static_cast<std::uint8_t>(std::lround(d * 255.0f)); break;
    case DType::UInt16: as<std::uint16_t>()[i] = static_cast<std::uint16_t>(std::lround(d * 65535.0f)); break;
    case DType::Int16: {
      const float v = valueRange_.x + d * (valueRange_.y - valueRange_.x);
      as<std::int16_t>()[i] = static_cast<std::int16_t>(std::clamp(std::lround(v), -32768L, 32767L));
      break;
    }
    case DType::Float32: as<float>()[i] = valueRange_.x + d * (valueRange_.y - valueRange_.x); break;
  }
}

glm::vec3 Volume::worldExtent() const {
  const glm::vec3 E = glm::vec3(dims_) * spacing_;
  const float m = std::max(E.x, std::max(E.y, E.z));
  return E / m;
}

float Volume::voxelSize() const {
  const glm::vec3 e = worldExtent();
  const glm::vec3 h = e / glm::vec3(dims_);
  return std::min(h.x, std::min(h.y, h.z));
}

void Volume::computeHistogram() {
  histogram_.assign(256, 0);
  auto bin = [](float d) { return std::min(255, static_cast<int>(d * 256.0f)); };
  const float s = densityScale_, o = densityOffset_;
  auto dens = [s, o](float v) { return std::clamp(v * s + o, 0.0f, 1.0f); };
  switch (dtype_) {
    case DType::UInt8: {
      const auto* v = as<std::uint8_t>();
      for (std::size_t i = 0; i < voxelCount_; ++i) ++histogram_[v[i]];  // v/255·256 → bin v
      break;
    }
    case DType::UInt16: {
      const auto* v = as<std::uint16_t>();
      for (std::size_t i = 0; i < voxelCount_; ++i) ++histogram_[std::size_t(bin(dens(float(v[i]))))];
      break;
    }
    case DType::Int16: {
      const auto* v = as<std::int16_t>();
      for (std::size_t i = 0; i < voxelCount_; ++i) ++histogram_[std::size_t(bin(dens(float(v[i]))))];
      break;
    }
    case DType::Float32: {
      const auto* v = as<float>();
      for (std::size_t i = 0; i < voxelCount_; ++i) ++histogram_[std::size_t(bin(dens(v[i])))];
      break;
    }
  }
}

}  // namespace vvrt
