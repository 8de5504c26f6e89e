// NIfTI-1 single files (.nii, .nii.gz). The header is checked here first (so that bad files get
// our messages and niftilib never sees values it would mishandle), then read by niftilib
// (nifti_image_read without data); the voxels are read by volume_io_common, which streams
// them straight into the Volume with progress and cancel.
//
// Choices for what the format leaves open:
//  - spacing = |pixdim[1..3]|, whatever xyzt_units says (only the aspect matters for the world
//    box, RENDERING.md §1); a pixdim of 0 (unknown, as some writers leave it) loads as 1;
//    NaN/Inf is an error.
//  - scl_slope / scl_inter (physical = slope·v + inter, ignored when slope is 0 or (1, 0)):
//    uint8/uint16 keep density v/255, v/65535 (RENDERING.md §1), int16 keeps its stored values
//    (the density (v − lo)/(hi − lo) is the same on the scaled range; a negative slope loads
//    as float32), float data is scaled at load.
//  - int8, int32, uint32 and float64 are converted to float32; other datatypes are rejected.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include <nifti1_io.h>

#include "volume_io_common.h"
#include "vvrt/raycast/error.h"

namespace vvrt::io {

namespace {

constexpr std::size_t kHeaderBytes = 348;

struct NiftiImageDeleter {
  void operator()(nifti_image* image) const { nifti_image_free(image); }
};
using NiftiImagePtr = std::unique_ptr<nifti_image, NiftiImageDeleter>;

// Reads a little- or big-endian field from the raw header.
class RawHeader {
 public:
  RawHeader(const std::array<unsigned char, kHeaderBytes>& bytes, bool swap) : bytes_(bytes), swap_(swap) {}
  std::int32_t i32(std::size_t at) const { return load<std::int32_t>(at); }
  std::int16_t i16(std::size_t at) const { return load<std::int16_t>(at); }
  float f32(std::size_t at) const { return load<float>(at); }

 private:
  template <class T>
  T load(std::size_t at) const {
    unsigned char b[sizeof(T)];
    std::memcpy(b, bytes_.data() + at, sizeof(T));
    if (swap_) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  const std::array<unsigned char, kHeaderBytes>& bytes_;
  bool swap_;
};

bool sourceTypeOfNifti(int datatype, SourceType& out) {
  switch (datatype) {
    case DT_UINT8: out = SourceType::UInt8; return true;
    case DT_UINT16: out = SourceType::UInt16; return true;
    case DT_INT16: out = SourceType::Int16; return true;
    case DT_FLOAT32: out = SourceType::Float32; return true;
    case DT_INT8: out = SourceType::Int8; return true;
    case DT_INT32: out = SourceType::Int32; return true;
    case DT_UINT32: out = SourceType::UInt32; return true;
    case DT_FLOAT64: out = SourceType::Float64; return true;
    default: return false;
  }
}

std::uint32_t byteSwap32(std::int32_t v) { return __builtin_bswap32(static_cast<std::uint32_t>(v)); }

}  // namespace

DataLayout niftiLayout(const std::string& path) {
  // niftilib reports problems on stderr unless told not to; our messages say what is wrong.
  static std::once_flag quiet;
  std::call_once(quiet, [] { nifti_set_debug_level(0); });

  // 1. The raw 348-byte header, decompressed when the file is gzip.
  InputFile file(path, path);
  unsigned char magic[2] = {0, 0};
  const bool gzip = file.read(magic, 2) == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  const bool namedGz = lower(path).ends_with(".gz");
  if (gzip && !namedGz) fail(path, "the file is gzip-compressed: name it .nii.gz");
  std::array<unsigned char, kHeaderBytes> bytes{};
  {
    ByteStream stream(file, 0, gzip, path);
    const std::size_t got = stream.read(reinterpret_cast<std::byte*>(bytes.data()), kHeaderBytes);
    if (got < kHeaderBytes) {
      fail(path,
           "too short for a NIfTI-1 header: " + std::to_string(got) + " bytes, need " + std::to_string(kHeaderBytes));
    }
  }

  // 2. Byte order from sizeof_hdr (348 in the file's order), then the fields we rely on.
  std::int32_t sizeofHdr;
  std::memcpy(&sizeofHdr, bytes.data(), 4);
  bool swap = false;
  if (sizeofHdr != 348) {
    if (byteSwap32(sizeofHdr) == 348u) swap = true;
    else if (sizeofHdr == 540 || byteSwap32(sizeofHdr) == 540u)
      fail(path, "NIfTI-2 files are not supported (only NIfTI-1)");
    else fail(path, "not a NIfTI-1 file: sizeof_hdr is " + std::to_string(sizeofHdr) + ", expected 348");
  }
  const RawHeader h(bytes, swap);
  if (std::memcmp(bytes.data() + 344, "n+1\0", 4) != 0) {
    if (std::memcmp(bytes.data() + 344, "ni1\0", 4) == 0) {
      fail(path, "the header is of a two-file NIfTI pair (magic 'ni1', data in a separate .img): not supported");
    }
    fail(path, "not a NIfTI-1 file: the magic at byte 344 is " +
                   excerpt(std::string_view(reinterpret_cast<const char*>(bytes.data() + 344), 4)) +
                   ", expected 'n+1'");
  }
  const int ndim = h.i16(40);
  if (ndim < 1 || ndim > 7) fail(path, "dim[0] = " + std::to_string(ndim) + " is out of range (1 to 7)");
  if (ndim < 3) fail(path, "dim[0] = " + std::to_string(ndim) + ": a volume needs 3 dimensions");
  for (int i = 1; i <= ndim; ++i) {
    const int n = h.i16(40 + 2 * std::size_t(i));
    if (n < 1) fail(path, "dim[" + std::to_string(i) + "] = " + std::to_string(n) + " must be at least 1");
    if (i >= 4 && n != 1)
      fail(path, "4-D volumes are not supported (dim[" + std::to_string(i) + "] = " + std::to_string(n) + ")");
  }
  const int datatype = h.i16(70);
  SourceType type;
  if (!sourceTypeOfNifti(datatype, type)) {
    fail(path,
         "datatype " + std::to_string(datatype) + " (" + nifti_datatype_string(datatype) +
             ") is not supported (uint8, uint16, int16, float32; int8, int32, uint32 and float64 load as float32)");
  }
  const float voxOffset = h.f32(108);
  // niftilib keeps the offset in an int; the header ends at 348 (352 with the extension flag).
  if (!std::isfinite(voxOffset) || voxOffset < 348.0f || voxOffset > 2147483520.0f) {
    fail(path, "vox_offset " + number(voxOffset) + " is not a byte offset after the header");
  }
  for (int i = 1; i <= 3; ++i) {
    const float p = h.f32(76 + 4 * std::size_t(i));
    if (!std::isfinite(p)) fail(path, "pixdim[" + std::to_string(i) + "] = " + number(p) + " is not finite");
  }

  // 3. niftilib's reading of the header bytes read above (no second open: the path could name
  //    another file by now, and under loadVolumeFromMemory there is no file).
  nifti_1_header header;
  static_assert(sizeof header == kHeaderBytes);
  std::memcpy(&header, bytes.data(), kHeaderBytes);
  NiftiImagePtr image(nifti_convert_nhdr2nim(header, path.c_str()));
  if (!image) fail(path, "niftilib could not read the header");

  DataLayout layout;
  layout.dims = glm::ivec3(image->nx, image->ny, image->nz);
  layout.type = type;
  layout.bigEndian = image->byteorder == 2;  // MSB_FIRST (nifti1_io.c keeps the macro private)
  for (int i = 0; i < 3; ++i) {
    const float p = std::fabs(image->pixdim[i + 1]);
    if (!std::isfinite(p)) fail(path, "pixdim[" + std::to_string(i + 1) + "] is not finite");
    layout.spacing[i] = p == 0.0f ? 1.0f : p;
  }
  const float slope = image->scl_slope, inter = image->scl_inter;
  if (slope != 0.0f && std::isfinite(slope) && std::isfinite(inter) && !(slope == 1.0f && inter == 0.0f)) {
    layout.slope = slope;
    layout.inter = inter;
  }
  layout.dataPath = path;
  layout.dataName = path;
  layout.gzip = gzip;
  layout.byteSkip = static_cast<std::uint64_t>(std::max(image->iname_offset, 0));
  return layout;
}

}  // namespace vvrt::io
