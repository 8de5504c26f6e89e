// Builders for small volume files in every format the loaders read (headerless raw + sidecar,
// NRRD, NIfTI-1), shared by the unit tests, the seeded mutation test and the libFuzzer target.
// Everything is built byte by byte with an explicit byte order, so a test can write big-endian
// files on a little-endian machine and damage any field it likes.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <zlib.h>

namespace vvrt::testfiles {

// Appends v in the given byte order.
template <class T>
void append(std::string& out, T v, bool bigEndian) {
  static_assert(std::is_trivially_copyable_v<T>);
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  const bool nativeBig = std::endian::native == std::endian::big;
  if (bigEndian != nativeBig) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  out.append(b, sizeof(T));
}

template <class T>
std::string bytesOf(const std::vector<T>& values, bool bigEndian) {
  std::string out;
  out.reserve(values.size() * sizeof(T));
  for (const T& v : values) append(out, v, bigEndian);
  return out;
}

// Values that use every byte of the type, so a wrong byte order or offset cannot go unnoticed;
// the extremes of each type are among them.
template <class T>
std::vector<T> pattern(std::size_t n) {
  std::vector<T> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (std::is_floating_point_v<T>) {
      v[i] = static_cast<T>((double(i) - double(n) / 3.0) * 1.2345 + (i % 7 == 0 ? 1e6 : 0.0));
    } else {
      using U = std::make_unsigned_t<T>;
      v[i] = static_cast<T>(static_cast<U>(i * 40503u + 0x0102u));
    }
  }
  if (n >= 2 && !std::is_floating_point_v<T>) {
    v[0] = std::numeric_limits<T>::lowest();
    v[n - 1] = std::numeric_limits<T>::max();
  }
  return v;
}

inline void writeFile(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A gzip stream (RFC 1952) of data, as NRRD's gzip encoding and .nii.gz hold.
inline std::string gzipped(std::string_view data) {
  z_stream zs{};
  if (deflateInit2(&zs, Z_BEST_SPEED, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw std::runtime_error("deflateInit2 failed");
  }
  std::string out(deflateBound(&zs, static_cast<uLong>(data.size())) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int ret = deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  if (ret != Z_STREAM_END) throw std::runtime_error("deflate failed");
  return out;
}

// The fields of a NIfTI-1 header that the loader reads; the rest stays zero.
struct NiftiSpec {
  std::array<std::int16_t, 8> dim{3, 1, 1, 1, 1, 1, 1, 1};
  std::int16_t datatype = 2;  // DT_UINT8
  std::int16_t bitpix = 8;
  std::array<float, 8> pixdim{1, 1, 1, 1, 1, 1, 1, 1};
  float voxOffset = 352.0f;
  float slope = 0.0f;
  float inter = 0.0f;
  bool bigEndian = false;
  std::int32_t sizeofHdr = 348;
  std::string magic = std::string("n+1\0", 4);
};

// The 348-byte header plus the 4 extension bytes (no extensions): 352 bytes.
inline std::string niftiHeader(const NiftiSpec& s) {
  std::string h;
  const bool be = s.bigEndian;
  append(h, s.sizeofHdr, be);                     // 0 sizeof_hdr
  h.append(32, '\0');                             // 4 data_type, 14 db_name, 32 extents
  h.append(2, '\0');                              // 36 session_error
  h += 'r';                                       // 38 regular
  h += '\0';                                      // 39 dim_info
  for (std::int16_t d : s.dim) append(h, d, be);  // 40 dim[8]
  h.append(12, '\0');                             // 56 intent_p1..p3
  append(h, std::int16_t(0), be);                 // 68 intent_code
  append(h, s.datatype, be);                      // 70 datatype
  append(h, s.bitpix, be);                        // 72 bitpix
  append(h, std::int16_t(0), be);                 // 74 slice_start
  for (float p : s.pixdim) append(h, p, be);      // 76 pixdim[8]
  append(h, s.voxOffset, be);                     // 108 vox_offset
  append(h, s.slope, be);                         // 112 scl_slope
  append(h, s.inter, be);                         // 116 scl_inter
  h.append(348 - 120 - 4, '\0');                  // 120 ... 344
  std::string magic = s.magic;
  magic.resize(4, '\0');
  h += magic;         // 344 magic
  h.append(4, '\0');  // 348 extension flag: none
  return h;
}

}  // namespace vvrt::testfiles
