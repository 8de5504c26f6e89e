// NIfTI-1 and NIfTI-2 single files (.nii, .nii.gz). The header is checked here first (so that
// bad files get our messages and niftilib never sees values it would mishandle), then read by
// niftilib's NIfTI-2 library, which reads both versions (nifti_image_read without data, 64-bit
// fields, the qform and sform matrices); the voxels are read by volume_io_common, which streams
// them straight into the Volume with progress and cancel.
//
// Choices for what the format leaves open (docs/formats.md):
//  - spacing = |pixdim[1..3]|, whatever xyzt_units says (only the aspect matters for the world
//    box, RENDERING.md §1); a pixdim of 0 (unknown, as some writers leave it) loads as 1;
//    NaN/Inf is an error.
//  - scl_slope / scl_inter (physical = slope·v + inter, ignored when slope is 0 or (1, 0)):
//    uint8/uint16 keep density v/255, v/65535 (RENDERING.md §1), int16 keeps its stored values
//    (the density (v − lo)/(hi − lo) is the same on the scaled range; a negative slope loads
//    as float32), float data is scaled at load.
//  - int8, int32, uint32, int64, uint64 and float64 are converted to float32; the datatypes that
//    are no scalar (complex, RGB, RGBA), 1-bit and 128-bit floats are refused by name.
//  - 4-D (dim[4] > 1, fMRI and other series): one volume, VolumeLayoutHints::frame (0 unless
//    given); dim[5..7] > 1 (vectors, tensors per voxel) is refused.
//  - orientation: the sform when sform_code > 0, else the qform when qform_code > 0, else none
//    (nibabel's choice); NIfTI's x, y, z are RAS already.
#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include <nifti2_io.h>

#include "volume_io_common.h"
#include "vvrt/raycast/error.h"

namespace vvrt::io {

namespace {

constexpr std::size_t kHeader1Bytes = 348;
constexpr std::size_t kHeader2Bytes = 540;

struct NiftiImageDeleter {
  void operator()(nifti_image* image) const { nifti_image_free(image); }
};
using NiftiImagePtr = std::unique_ptr<nifti_image, NiftiImageDeleter>;

// Reads a little- or big-endian field from the raw header.
class RawHeader {
 public:
  RawHeader(const std::array<unsigned char, kHeader2Bytes>& bytes, bool swap) : bytes_(bytes), swap_(swap) {}
  std::int64_t i64(std::size_t at) const { return load<std::int64_t>(at); }
  std::int32_t i32(std::size_t at) const { return load<std::int32_t>(at); }
  std::int16_t i16(std::size_t at) const { return load<std::int16_t>(at); }
  float f32(std::size_t at) const { return load<float>(at); }
  double f64(std::size_t at) const { return load<double>(at); }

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
  const std::array<unsigned char, kHeader2Bytes>& bytes_;
  bool swap_;
};

// The scalar datatypes, and for the others why not.
bool sourceTypeOfNifti(int datatype, SourceType& out, std::string& whyNot) {
  switch (datatype) {
    case DT_UINT8: out = SourceType::UInt8; return true;
    case DT_UINT16: out = SourceType::UInt16; return true;
    case DT_INT16: out = SourceType::Int16; return true;
    case DT_FLOAT32: out = SourceType::Float32; return true;
    case DT_INT8: out = SourceType::Int8; return true;
    case DT_INT32: out = SourceType::Int32; return true;
    case DT_UINT32: out = SourceType::UInt32; return true;
    case DT_INT64: out = SourceType::Int64; return true;
    case DT_UINT64: out = SourceType::UInt64; return true;
    case DT_FLOAT64: out = SourceType::Float64; return true;
    case DT_BINARY: whyNot = "1-bit voxels are not supported (save the mask as uint8)"; return false;
    case DT_COMPLEX64:
    case DT_COMPLEX128:
    case DT_COMPLEX256:
      whyNot = "complex voxels have no single density (save the magnitude or the real part)";
      return false;
    case DT_RGB24:
    case DT_RGBA32: whyNot = "colour (RGB/RGBA) voxels are not scalar densities"; return false;
    case DT_FLOAT128: whyNot = "128-bit floats are not supported (save as float64 or float32)"; return false;
    default: whyNot = "is not a NIfTI datatype code"; return false;
  }
}

std::uint32_t byteSwap32(std::int32_t v) { return __builtin_bswap32(static_cast<std::uint32_t>(v)); }

const char* xformName(int code) {
  switch (code) {
    case NIFTI_XFORM_SCANNER_ANAT: return "scanner";
    case NIFTI_XFORM_ALIGNED_ANAT: return "aligned";
    case NIFTI_XFORM_TALAIRACH: return "talairach";
    case NIFTI_XFORM_MNI_152: return "mni152";
    case 5: return "template";  // NIFTI_XFORM_TEMPLATE_OTHER, NIfTI-1's later addition
    default: return "unknown code";
  }
}

// The orientation a 4x4 (i,j,k) → (x,y,z) matrix gives: unit columns and the translation; false
// when a column has zero or non-finite length (an unset or broken matrix).
bool orientationFrom(const nifti_dmat44& m, const std::string& source, VolumeOrientation& out) {
  VolumeOrientation o;
  for (int i = 0; i < 3; ++i) {
    const double x = m.m[0][i], y = m.m[1][i], z = m.m[2][i];
    const double length = std::sqrt(x * x + y * y + z * z);
    if (!(length > 0.0) || !std::isfinite(length)) return false;
    o.axes[i] = glm::vec3(float(x / length), float(y / length), float(z / length));
  }
  o.origin = glm::vec3(float(m.m[0][3]), float(m.m[1][3]), float(m.m[2][3]));
  if (!std::isfinite(o.origin.x) || !std::isfinite(o.origin.y) || !std::isfinite(o.origin.z)) return false;
  o.known = true;
  o.space = "RAS";
  o.source = source;
  out = o;
  return true;
}

}  // namespace

DataLayout niftiLayout(const std::string& path) {
  // niftilib reports problems on stderr unless told not to; our messages say what is wrong.
  static std::once_flag quiet;
  std::call_once(quiet, [] { nifti_set_debug_level(0); });

  // 1. The raw header (348 bytes for NIfTI-1, 540 for NIfTI-2), decompressed when gzip.
  InputFile file(path, path);
  unsigned char magic[2] = {0, 0};
  const bool gzip = file.read(magic, 2) == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  const bool namedGz = lower(path).ends_with(".gz");
  if (gzip && !namedGz) fail(path, "the file is gzip-compressed: name it .nii.gz");
  std::array<unsigned char, kHeader2Bytes> bytes{};
  std::size_t got = 0;
  {
    ByteStream stream(file, 0, gzip, path);
    got = stream.read(reinterpret_cast<std::byte*>(bytes.data()), kHeader2Bytes);
  }
  if (got < 4) fail(path, "too short for a NIfTI header: " + std::to_string(got) + " bytes");

  // 2. Version and byte order from sizeof_hdr (348 or 540 in the file's order).
  std::int32_t sizeofHdr;
  std::memcpy(&sizeofHdr, bytes.data(), 4);
  bool swap = false;
  int version = 0;
  if (sizeofHdr == 348 || byteSwap32(sizeofHdr) == 348u) version = 1;
  else if (sizeofHdr == 540 || byteSwap32(sizeofHdr) == 540u) version = 2;
  else fail(path, "not a NIfTI file: sizeof_hdr is " + std::to_string(sizeofHdr) + ", expected 348 (or 540)");
  swap = sizeofHdr != 348 && sizeofHdr != 540;
  const std::size_t headerBytes = version == 1 ? kHeader1Bytes : kHeader2Bytes;
  const std::string versionName = version == 1 ? "NIfTI-1" : "NIfTI-2";
  if (got < headerBytes) {
    fail(path, "too short for a " + versionName + " header: " + std::to_string(got) + " bytes, need " +
                   std::to_string(headerBytes));
  }
  const RawHeader h(bytes, swap);
  if (version == 1) {
    if (std::memcmp(bytes.data() + 344, "n+1\0", 4) != 0) {
      if (std::memcmp(bytes.data() + 344, "ni1\0", 4) == 0) {
        fail(path, "the header is of a two-file NIfTI pair (magic 'ni1', data in a separate .img): not supported");
      }
      fail(path, "not a NIfTI-1 file: the magic at byte 344 is " +
                     excerpt(std::string_view(reinterpret_cast<const char*>(bytes.data() + 344), 4)) +
                     ", expected 'n+1'");
    }
  } else {
    if (std::memcmp(bytes.data() + 4, "n+2\0\r\n\032\n", 8) != 0) {
      if (std::memcmp(bytes.data() + 4, "ni2\0", 4) == 0) {
        fail(path, "the header is of a two-file NIfTI pair (magic 'ni2', data in a separate .img): not supported");
      }
      fail(path, "not a NIfTI-2 file: the magic at byte 4 is " +
                     excerpt(std::string_view(reinterpret_cast<const char*>(bytes.data() + 4), 8)) +
                     ", expected 'n+2' and the line-ending check bytes");
    }
  }
  // The fields we rely on, at each version's offsets.
  auto dim = [&](int i) -> std::int64_t {
    return version == 1 ? h.i16(40 + 2 * std::size_t(i)) : h.i64(16 + 8 * std::size_t(i));
  };
  auto pixdim = [&](int i) -> double {
    return version == 1 ? double(h.f32(76 + 4 * std::size_t(i))) : h.f64(104 + 8 * std::size_t(i));
  };
  const std::int64_t ndim = dim(0);
  if (ndim < 1 || ndim > 7) fail(path, "dim[0] = " + std::to_string(ndim) + " is out of range (1 to 7)");
  if (ndim < 3) fail(path, "dim[0] = " + std::to_string(ndim) + ": a volume needs 3 dimensions");
  int frames = 1;
  for (int i = 1; i <= ndim; ++i) {
    const std::int64_t n = dim(i);
    if (n < 1) fail(path, "dim[" + std::to_string(i) + "] = " + std::to_string(n) + " must be at least 1");
    if (n > INT_MAX) fail(path, "dim[" + std::to_string(i) + "] = " + std::to_string(n) + " is beyond 2147483647");
    if (i == 4) frames = int(n);
    if (i >= 5 && n != 1) {
      fail(path, "dim[" + std::to_string(i) + "] = " + std::to_string(n) +
                     ": several values per voxel (vectors, tensors) are not a scalar volume; vvrt reads 3-D volumes "
                     "and 4-D series of them");
    }
  }
  const int datatype = version == 1 ? h.i16(70) : h.i16(12);
  SourceType type;
  std::string whyNot;
  if (!sourceTypeOfNifti(datatype, type, whyNot)) {
    fail(path, "datatype " + std::to_string(datatype) + " (" + nifti_datatype_string(datatype) + "): " + whyNot +
                   " (uint8, uint16, int16 and float32 load as they are; int8, int32, uint32, int64, uint64 and "
                   "float64 as float32)");
  }
  // niftilib keeps a NIfTI-1 offset in a float; the header ends at 348 (352 with the extension
  // flag), a NIfTI-2 one at 540 (544).
  const double voxOffset = version == 1 ? double(h.f32(108)) : double(h.i64(168));
  if (!std::isfinite(voxOffset) || voxOffset < double(headerBytes) || voxOffset > 2147483520.0 * 4096.0) {
    fail(path, "vox_offset " + number(voxOffset) + " is not a byte offset after the header");
  }
  for (int i = 1; i <= 3; ++i) {
    const double p = pixdim(i);
    if (!std::isfinite(p) || std::fabs(p) > double(std::numeric_limits<float>::max())) {
      fail(path, "pixdim[" + std::to_string(i) + "] = " + number(p) + " is not finite");
    }
  }

  // 3. niftilib's reading of the header bytes read above (no second open: the path could name
  //    another file by now, and under loadVolumeFromMemory there is no file).
  NiftiImagePtr image;
  if (version == 1) {
    nifti_1_header header;
    static_assert(sizeof header == kHeader1Bytes);
    std::memcpy(&header, bytes.data(), kHeader1Bytes);
    image.reset(nifti_convert_n1hdr2nim(header, path.c_str()));
  } else {
    nifti_2_header header;
    static_assert(sizeof header == kHeader2Bytes);
    std::memcpy(&header, bytes.data(), kHeader2Bytes);
    image.reset(nifti_convert_n2hdr2nim(header, path.c_str()));
  }
  if (!image) fail(path, "niftilib could not read the header");

  DataLayout layout;
  layout.dims = glm::ivec3(int(image->nx), int(image->ny), int(image->nz));
  layout.type = type;
  layout.bigEndian = image->byteorder == 2;  // MSB_FIRST (nifti2_io.c keeps the macro private)
  for (int i = 0; i < 3; ++i) {
    const auto p = static_cast<float>(std::fabs(image->pixdim[i + 1]));
    if (!std::isfinite(p)) fail(path, "pixdim[" + std::to_string(i + 1) + "] is not finite");
    layout.spacing[i] = p == 0.0f ? 1.0f : p;
  }
  const auto slope = static_cast<float>(image->scl_slope), inter = static_cast<float>(image->scl_inter);
  if (slope != 0.0f && std::isfinite(slope) && std::isfinite(inter) && !(slope == 1.0f && inter == 0.0f)) {
    layout.slope = slope;
    layout.inter = inter;
  }
  layout.frames = frames;
  if (image->sform_code > 0) {
    (void)orientationFrom(image->sto_xyz, versionName + " sform (" + xformName(image->sform_code) + ")",
                          layout.orientation);
  }
  if (!layout.orientation.known && image->qform_code > 0) {
    (void)orientationFrom(image->qto_xyz, versionName + " qform (" + xformName(image->qform_code) + ")",
                          layout.orientation);
  }
  layout.dataPath = path;
  layout.dataName = path;
  layout.gzip = gzip;
  layout.byteSkip = static_cast<std::uint64_t>(std::max<std::int64_t>(image->iname_offset, 0));
  return layout;
}

}  // namespace vvrt::io
