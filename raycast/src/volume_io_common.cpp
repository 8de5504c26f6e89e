// The part of loading every format shares: size checks before allocation, chunked reading with
// progress and cancel, byte order, type conversion, scaling, NaN/Inf sanitising, value range
// and histogram. The files and byte streams they read live in volume_io_stream.cpp, header
// parsing in the per-format files.
#include "volume_io_common.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>

#include "vvrt/raycast/error.h"

namespace vvrt::io {

namespace {

std::string dimsText(glm::ivec3 d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

std::uint64_t saturatingAdd(std::uint64_t a, std::uint64_t b) {
  return a > std::numeric_limits<std::uint64_t>::max() - b ? std::numeric_limits<std::uint64_t>::max() : a + b;
}

std::uint64_t saturatingMul(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) return std::numeric_limits<std::uint64_t>::max();
  return a * b;
}

// Reverses the bytes of each `width`-byte element in place (file order → native order).
void swapBytes(std::byte* data, std::size_t bytes, std::size_t width) {
  switch (width) {
    case 2:
      for (std::size_t i = 0; i + 2 <= bytes; i += 2) {
        std::uint16_t v;
        std::memcpy(&v, data + i, 2);
        v = static_cast<std::uint16_t>((v >> 8) | (v << 8));
        std::memcpy(data + i, &v, 2);
      }
      return;
    case 4:
      for (std::size_t i = 0; i + 4 <= bytes; i += 4) {
        std::uint32_t v;
        std::memcpy(&v, data + i, 4);
        v = __builtin_bswap32(v);
        std::memcpy(data + i, &v, 4);
      }
      return;
    case 8:
      for (std::size_t i = 0; i + 8 <= bytes; i += 8) {
        std::uint64_t v;
        std::memcpy(&v, data + i, 8);
        v = __builtin_bswap64(v);
        std::memcpy(data + i, &v, 8);
      }
      return;
    default: return;
  }
}

template <class T>
T loadValue(const std::byte* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

// One source voxel (native byte order) as a double, for the converting path.
double sourceValue(SourceType type, const std::byte* p) {
  switch (type) {
    case SourceType::UInt8: return double(loadValue<std::uint8_t>(p));
    case SourceType::UInt16: return double(loadValue<std::uint16_t>(p));
    case SourceType::Int16: return double(loadValue<std::int16_t>(p));
    case SourceType::Float32: return double(loadValue<float>(p));
    case SourceType::Int8: return double(loadValue<std::int8_t>(p));
    case SourceType::Int32: return double(loadValue<std::int32_t>(p));
    case SourceType::UInt32: return double(loadValue<std::uint32_t>(p));
    case SourceType::Float64: return loadValue<double>(p);
    case SourceType::Int64: return double(loadValue<std::int64_t>(p));
    case SourceType::UInt64: return double(loadValue<std::uint64_t>(p));
  }
  return 0.0;
}

// Converts to float32; values beyond float's range become ±Inf and are sanitised later.
float toFloat(double v) {
  if (std::isnan(v)) return std::numeric_limits<float>::quiet_NaN();
  if (v > double(std::numeric_limits<float>::max())) return std::numeric_limits<float>::infinity();
  if (v < double(std::numeric_limits<float>::lowest())) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(v);
}

}  // namespace

std::size_t sourceBytes(SourceType type) {
  switch (type) {
    case SourceType::UInt8:
    case SourceType::Int8: return 1;
    case SourceType::UInt16:
    case SourceType::Int16: return 2;
    case SourceType::Float32:
    case SourceType::Int32:
    case SourceType::UInt32: return 4;
    case SourceType::Float64:
    case SourceType::Int64:
    case SourceType::UInt64: return 8;
  }
  return 1;
}

const char* toString(SourceType type) {
  switch (type) {
    case SourceType::UInt8: return "uint8";
    case SourceType::UInt16: return "uint16";
    case SourceType::Int16: return "int16";
    case SourceType::Float32: return "float32";
    case SourceType::Int8: return "int8";
    case SourceType::Int32: return "int32";
    case SourceType::UInt32: return "uint32";
    case SourceType::Float64: return "float64";
    case SourceType::Int64: return "int64";
    case SourceType::UInt64: return "uint64";
  }
  return "?";
}

SourceType sourceTypeOf(DType type) {
  switch (type) {
    case DType::UInt8: return SourceType::UInt8;
    case DType::UInt16: return SourceType::UInt16;
    case DType::Int16: return SourceType::Int16;
    case DType::Float32: return SourceType::Float32;
  }
  return SourceType::UInt8;
}

void fail(const std::string& where, const std::string& what) { throw VolumeError(where + ": " + what); }

std::string excerpt(std::string_view text, std::size_t maxLength) {
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < maxLength; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (text.size() > maxLength) out += "...";
  return out + "'";
}

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

std::string printable(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) c = '?';
  }
  return out;
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Hints and the shared reader

void applyHints(DataLayout& layout, const VolumeLayoutHints& hints, const std::string& path) {
  if (hints.dims) {
    const glm::ivec3 d = *hints.dims;
    if (d.x < 1 || d.y < 1 || d.z < 1) fail(path, "the given dimensions " + dimsText(d) + " must be at least 1 each");
    layout.dims = d;
  }
  if (hints.dtype) layout.type = sourceTypeOf(*hints.dtype);
  if (hints.bigEndian) layout.bigEndian = *hints.bigEndian;
  if (hints.spacing) {
    const glm::vec3 s = *hints.spacing;
    for (int i = 0; i < 3; ++i) {
      if (!(s[i] > 0.0f) || !std::isfinite(s[i])) {
        fail(path, "the given spacing " + number(s.x) + "," + number(s.y) + "," + number(s.z) +
                       " must be positive and finite");
      }
    }
    layout.spacing = s;
  }
  if (hints.valueRange) {
    const glm::vec2 r = *hints.valueRange;
    if (!std::isfinite(r.x) || !std::isfinite(r.y) || !(r.x < r.y)) {
      fail(path, "the given value range [" + number(r.x) + ", " + number(r.y) + "] must be finite with low < high");
    }
    layout.valueRange = r;
  }
}

void applyHeaderHints(DataLayout& layout, const VolumeLayoutHints& hints, const std::string& path) {
  const std::string ignored =
      "; the header is the authority on the layout (--dims, --dtype and --endian apply to headerless raw files only)";
  if (hints.dims && *hints.dims != layout.dims) {
    fail(path, "the given dimensions " + dimsText(*hints.dims) + " disagree with the header's " +
                   dimsText(layout.dims) + ignored);
  }
  if (hints.dtype && sourceTypeOf(*hints.dtype) != layout.type) {
    fail(path, std::string("the given type ") + toString(sourceTypeOf(*hints.dtype)) + " disagrees with the header's " +
                   toString(layout.type) + ignored);
  }
  if (hints.bigEndian && *hints.bigEndian != layout.bigEndian && sourceBytes(layout.type) > 1) {
    fail(path, std::string("the given byte order ") + (*hints.bigEndian ? "big" : "little") +
                   " disagrees with the header's" + ignored);
  }
  VolumeLayoutHints rest;
  rest.spacing = hints.spacing;
  rest.valueRange = hints.valueRange;
  applyHints(layout, rest, path);
}

Volume readVolumeData(const DataLayout& layout, const std::string& path, const VolumeLoadOptions& options) {
  const glm::ivec3 dims = layout.dims;
  if (dims.x < 1 || dims.y < 1 || dims.z < 1) fail(path, "dimensions must be at least 1 each, got " + dimsText(dims));
  for (int i = 0; i < 3; ++i) {
    // The world box divides by the largest physical side (RENDERING.md §1): keep it finite.
    if (!(layout.spacing[i] > 0.0f) || !std::isfinite(float(dims[i]) * layout.spacing[i])) {
      fail(path, "spacing " + number(layout.spacing[i]) + " along axis " + std::to_string(i) +
                     " gives a non-positive or infinite extent");
    }
  }

  // 1. Sizes, overflow-checked, and compared with the file before anything is allocated.
  const std::size_t srcWidth = sourceBytes(layout.type);
  std::uint64_t voxels = 1;
  for (int i = 0; i < 3; ++i) voxels = saturatingMul(voxels, static_cast<std::uint64_t>(dims[i]));
  const std::uint64_t srcBytes = saturatingMul(voxels, srcWidth);
  const std::string what = dimsText(dims) + " " + toString(layout.type);
  if (srcBytes == std::numeric_limits<std::uint64_t>::max()) fail(path, "dimensions " + what + " overflow");

  // A 4-D file holds `frames` such volumes one after another; the one read is `frame`.
  if (layout.frames < 1 || layout.frame < 0 || layout.frame >= layout.frames) {
    fail(path, "volume " + std::to_string(layout.frame) + " is out of range: the file holds " +
                   std::to_string(layout.frames) + (layout.frames == 1 ? " volume" : " volumes"));
  }
  const std::uint64_t allBytes = saturatingMul(srcBytes, static_cast<std::uint64_t>(layout.frames));
  const std::uint64_t frameOffset = srcBytes * static_cast<std::uint64_t>(layout.frame);
  if (allBytes == std::numeric_limits<std::uint64_t>::max()) {
    fail(path, "dimensions " + what + " times " + std::to_string(layout.frames) + " volumes overflow");
  }
  const std::string allWhat = layout.frames > 1 ? what + " times " + std::to_string(layout.frames) + " volumes" : what;

  InputFile file(layout.dataPath, layout.dataName);
  const std::uint64_t fileSize = file.size();
  std::optional<ByteStream> stream;
  std::uint64_t start = layout.fileOffset;
  if (start > fileSize)
    fail(layout.dataName, "the data would start at byte " + std::to_string(start) + ", beyond the end of the file (" +
                              std::to_string(fileSize) + " bytes)");
  // NRRD's line skip counts lines of the file as it is, before any decompression (teem: the
  // byte skip applies to the decompressed data, the line skip never does).
  if (layout.lineSkip > 0) {
    ByteStream lines(file, start, false, layout.dataName);
    const auto consumed = lines.skipLines(layout.lineSkip);
    if (!consumed)
      fail(layout.dataName, "line skip " + std::to_string(layout.lineSkip) + " goes past the end of the file");
    start += *consumed;
  }
  if (!layout.gzip && !layout.bzip2) {
    if (layout.dataAtEnd) {
      if (fileSize - start < allBytes) {
        fail(layout.dataName, "truncated: " + allWhat + " needs " + std::to_string(allBytes) +
                                  " bytes of voxel data, the file holds " + std::to_string(fileSize - start));
      }
      start = fileSize - allBytes;
    } else {
      start = saturatingAdd(start, layout.byteSkip);
      if (start > fileSize) {
        fail(layout.dataName, "truncated: the voxel data should start at byte " + std::to_string(start) +
                                  " but the file has only " + std::to_string(fileSize) + " bytes");
      }
    }
    const std::uint64_t available = fileSize - start;
    if (layout.exactSize && available != allBytes) {
      fail(layout.dataName, std::string(available < allBytes ? "too short" : "too long") + ": the file has " +
                                std::to_string(available) + " bytes but " + what + " needs " +
                                std::to_string(allBytes) + " (" + std::to_string(srcWidth) + " per voxel)");
    }
    if (available < allBytes) {
      fail(layout.dataName, "truncated: " + allWhat + " needs " + std::to_string(allBytes) +
                                " bytes of voxel data from byte " + std::to_string(start) + ", the file has only " +
                                std::to_string(available));
    }
    stream.emplace(file, start + frameOffset, false, layout.dataName);
  } else {
    const auto compression = layout.bzip2 ? ByteStream::Compression::Bzip2 : ByteStream::Compression::Gzip;
    const std::string kind = layout.bzip2 ? "bzip2" : "gzip";
    const std::uint64_t compressed = fileSize - start;
    const std::uint64_t needed = saturatingAdd(allBytes, layout.byteSkip);
    // Deflate expands at most 1032:1, so a gzip claim beyond that is refused at once; bzip2's
    // run-length stages expand far more, so only the probe below bounds it.
    if (layout.gzip && needed > saturatingAdd(saturatingMul(compressed, kMaxDeflateRatio), 1024)) {
      fail(layout.dataName, "truncated or wrong sizes: " + std::to_string(compressed) +
                                " bytes of gzip data cannot hold the " + std::to_string(needed) + " bytes that " +
                                allWhat + " needs");
    }
    {
      // The ratio bounds a claim only loosely (a 2 MB file may claim 2 GB), so the stream is
      // decompressed once, into a small buffer, to see that it really holds the data before the
      // volume is allocated: memory follows what the file holds, not what it claims.
      ByteStream probe(file, start, compression, layout.dataName);
      const std::uint64_t held = probe.skip(needed);
      if (held < needed) {
        fail(layout.dataName, "truncated: the " + kind + " data holds only " + std::to_string(held) + " of the " +
                                  std::to_string(needed) + " bytes that " +
                                  (layout.byteSkip > 0 ? "the byte skip and " : "") + allWhat +
                                  " need (checked before allocating)");
      }
      if (layout.exactStream) {
        // More data than the header accounts for: the header does not describe this data (a
        // header in front of it that byte skip should skip, other sizes or type). Counted up to
        // a bound, so that a bomb behind a small header costs bounded time.
        const std::uint64_t bound = std::max<std::uint64_t>(needed, std::uint64_t(1) << 20);
        const std::uint64_t extra = probe.skip(bound);
        if (extra > 0) {
          const std::string total =
              extra == bound ? "at least " + std::to_string(needed + extra) : std::to_string(needed + extra);
          fail(layout.dataName,
               "the " + kind + " data holds " + total + " bytes once decompressed, but the header accounts for " +
                   std::to_string(needed) + " (" +
                   (layout.byteSkip > 0 ? "byte skip " + std::to_string(layout.byteSkip) + " + " : "") + allWhat +
                   "): the sizes, type or byte skip are wrong (data behind its own header needs "
                   "'byte skip: N' with N the header's length)");
        }
      }
    }
    stream.emplace(file, start, compression, layout.dataName);
    const std::uint64_t skip = saturatingAdd(layout.byteSkip, frameOffset);
    if (stream->skip(skip) < skip) {
      fail(layout.dataName,
           "byte skip " + std::to_string(layout.byteSkip) + " goes past the end of the " + kind + " data");
    }
  }

  // 2. The stored type. NIfTI scaling (slope·v + inter) is applied to float data; for int16
  //    with a positive slope the affine map leaves the density (v − lo)/(hi − lo) unchanged, so
  //    the voxels stay int16 and only a given range is mapped back to stored units; a negative
  //    slope flips the order and needs float32. uint8/uint16 density is v/255, v/65535
  //    whatever the scaling (RENDERING.md §1).
  const bool scaled = layout.slope != 1.0f || layout.inter != 0.0f;
  DType stored = DType::Float32;
  switch (layout.type) {
    case SourceType::UInt8: stored = DType::UInt8; break;
    case SourceType::UInt16: stored = DType::UInt16; break;
    case SourceType::Int16: stored = (scaled && layout.slope < 0.0f) ? DType::Float32 : DType::Int16; break;
    default: stored = DType::Float32; break;
  }
  const bool convert = sourceTypeOf(stored) != layout.type;
  const bool scaleFloats = scaled && stored == DType::Float32;

  Volume volume;
  try {
    volume = Volume(dims, stored, layout.spacing);
  } catch (const VolumeError& e) {
    fail(path, e.what());
  }

  // 3. The voxels, a chunk at a time: cancel checked before each, progress after each.
  const bool swap = srcWidth > 1 && layout.bigEndian != (std::endian::native == std::endian::big);
  const std::size_t chunkVoxels = (std::size_t(1) << 20) / srcWidth;
  std::vector<std::byte> scratch(convert ? chunkVoxels * srcWidth : 0);
  std::byte* out = volume.data();
  const std::size_t total = static_cast<std::size_t>(voxels);
  for (std::size_t done = 0; done < total;) {
    if (options.cancel != nullptr && options.cancel->load()) fail(path, "loading cancelled");
    const std::size_t n = std::min(chunkVoxels, total - done);
    std::byte* dst = convert ? scratch.data() : out + done * srcWidth;
    const std::size_t got = stream->read(dst, n * srcWidth);
    if (got < n * srcWidth) {
      // Sizes were checked before reading: a short read now means the file shrank under us.
      if (const std::string change = file.changedSinceOpen(); !change.empty())
        fail(layout.dataName, "changed while it was being loaded (" + change + "); load it again once it is complete");
      fail(layout.dataName, "truncated: the voxel data ends after " + std::to_string(done * srcWidth + got) +
                                " of the " + std::to_string(srcBytes) + " bytes that " + what + " needs");
    }
    if (swap) swapBytes(dst, got, srcWidth);
    if (convert) {
      float* f = volume.as<float>() + done;
      for (std::size_t i = 0; i < n; ++i) {
        const double v = sourceValue(layout.type, dst + i * srcWidth);
        f[i] = toFloat(scaleFloats ? double(layout.slope) * v + double(layout.inter) : v);
      }
    } else if (scaleFloats) {
      float* f = volume.as<float>() + done;
      for (std::size_t i = 0; i < n; ++i) f[i] = toFloat(double(layout.slope) * double(f[i]) + double(layout.inter));
    }
    done += n;
    if (options.progress) options.progress(float(double(done) / double(total)));
  }
  // Voxels from a file that was written meanwhile may mix two versions of it.
  if (const std::string change = file.changedSinceOpen(); !change.empty())
    fail(layout.dataName, "changed while it was being loaded (" + change + "); load it again once it is complete");

  // 4. NaN/Inf out, then the value range (RENDERING.md §1), then the histogram.
  try {
    std::optional<glm::vec2> range;
    if (layout.valueRange && (stored == DType::Int16 || stored == DType::Float32)) {
      range = *layout.valueRange;
      if (stored == DType::Int16 && scaled) {
        // Physical → stored units (slope > 0 here, so the order is kept).
        range = glm::vec2((double(range->x) - double(layout.inter)) / double(layout.slope),
                          (double(range->y) - double(layout.inter)) / double(layout.slope));
      }
    }
    if (stored == DType::Float32) {
      if (range) {
        // With a given range "density 0" is its low end, not the data minimum.
        float* f = volume.as<float>();
        std::size_t bad = 0;
        for (std::size_t i = 0; i < total; ++i) {
          if (!std::isfinite(f[i])) {
            f[i] = range->x;
            ++bad;
          }
        }
        volume.sanitizedVoxels = bad;
      } else {
        volume.sanitizedVoxels = 0;
        volume.sanitizeNonFinite();
      }
    }
    if (range) {
      volume.setValueRange(range->x, range->y);
    } else {
      volume.computeValueRange();
    }
  } catch (const VolumeError& e) {
    fail(path, e.what());
  }
  volume.computeHistogram();
  volume.name = path;
  volume.frameCount = layout.frames;
  volume.frame = layout.frame;
  volume.orientation = layout.orientation;
  return volume;
}

void finishVolume(Volume& volume, const VolumeLayoutHints& hints, const std::string& path) {
  try {
    if (hints.spacing) {
      DataLayout layout;
      VolumeLayoutHints only;
      only.spacing = hints.spacing;
      applyHints(layout, only, path);  // validates it
      volume.setSpacing(layout.spacing);
    }
    if (volume.dtype() == DType::Float32) volume.sanitizedVoxels = volume.sanitizeNonFinite();
    if (hints.valueRange && (volume.dtype() == DType::Int16 || volume.dtype() == DType::Float32)) {
      DataLayout layout;
      VolumeLayoutHints only;
      only.valueRange = hints.valueRange;
      applyHints(layout, only, path);
      volume.setValueRange(hints.valueRange->x, hints.valueRange->y);
    } else {
      volume.computeValueRange();
    }
  } catch (const VolumeError& e) {
    const std::string message = e.what();
    if (message.starts_with(path)) throw;
    fail(path, message);
  }
  volume.computeHistogram();
  volume.name = path;
}

}  // namespace vvrt::io
