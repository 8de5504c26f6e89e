// TIFF stacks through libtiff: a multi-page TIFF (one page per slice, as ImageJ/Fiji and
// microscopes write them) or a folder of numbered single-page TIFFs (µCT reconstructions:
// slice_0000.tif, slice_0001.tif, ...). docs/formats.md:
//  - grey pixels of 8 or 16 bits (unsigned or signed), 32-bit unsigned, signed or float, 64-bit
//    float; any compression libtiff decodes; strips or tiles. Colour, palette and 1-bit images
//    are refused by name. uint8, uint16, int16 and float32 are stored as they are, the others
//    converted to float32 (the density of RENDERING.md §1 from their range).
//  - every page (or file) must have the size and pixel type of the first.
//  - a folder's files are ordered by the last number in their names; a number missing from the
//    sequence is "missing slice N", a name without a number or two files with one number are
//    messages too.
//  - TIFF says nothing about the distance between slices, so spacing comes from a sidecar
//    PATH.json beside the file or the folder ({"spacing": [x, y, z]}, optionally "range"), or
//    from --spacing; without either it is 1,1,1.
// Files are read through the loaders' file layer (InputFile) by libtiff's client procs, so the
// same code reads from memory (fuzzing) and from disk; libtiff's allocations are bounded and its
// messages become ours.
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <tiffio.h>

#include "json_input.h"
#include "volume_io_common.h"
#include "vvrt/raycast/error.h"

namespace vvrt::io {

namespace {

constexpr std::size_t kMaxFolderFiles = 100000;
constexpr int kMaxPages = 1 << 16;
constexpr int kMaxSide = 1 << 16;
// The most libtiff may allocate at once (a strip, a tile, a directory's arrays).
constexpr tmsize_t kMaxTiffAlloc = tmsize_t(1) << 28;

// libtiff's callbacks over an InputFile.
struct Handle {
  InputFile* file;
  std::uint64_t pos = 0;
  std::string firstError;
};

tmsize_t readProc(thandle_t h, void* dst, tmsize_t n) {
  auto* handle = static_cast<Handle*>(h);
  if (n <= 0) return 0;
  try {
    handle->file->seek(handle->pos);
    const std::size_t got = handle->file->read(dst, static_cast<std::size_t>(n));
    handle->pos += got;
    return static_cast<tmsize_t>(got);
  } catch (const VolumeError&) {
    return -1;
  }
}
tmsize_t writeProc(thandle_t, void*, tmsize_t) { return -1; }
toff_t seekProc(thandle_t h, toff_t offset, int whence) {
  auto* handle = static_cast<Handle*>(h);
  std::uint64_t base = 0;
  if (whence == SEEK_CUR) base = handle->pos;
  else if (whence == SEEK_END) base = handle->file->size();
  if (offset > std::numeric_limits<std::uint64_t>::max() - base) return toff_t(-1);
  handle->pos = base + offset;
  return handle->pos;
}
int closeProc(thandle_t) { return 0; }
toff_t sizeProc(thandle_t h) { return static_cast<Handle*>(h)->file->size(); }
int mapProc(thandle_t, void**, toff_t*) { return 0; }
void unmapProc(thandle_t, void*, toff_t) {}

int errorHandler(TIFF*, void* user, const char* module, const char* fmt, va_list ap) {
  auto* handle = static_cast<Handle*>(user);
  if (handle->firstError.empty()) {
    char buffer[512];
    std::vsnprintf(buffer, sizeof buffer, fmt, ap);
    handle->firstError = printable(std::string(module != nullptr ? module : "") + ": " + buffer);
  }
  return 1;  // handled: nothing on stderr
}
int warningHandler(TIFF*, void*, const char*, const char*, va_list) { return 1; }

// An open TIFF file that closes itself.
class TiffFile {
 public:
  TiffFile(const std::string& path) : path_(path), file_(path, path) {
    handle_.file = &file_;
    TIFFOpenOptions* opts = TIFFOpenOptionsAlloc();
    TIFFOpenOptionsSetMaxSingleMemAlloc(opts, kMaxTiffAlloc);
    TIFFOpenOptionsSetErrorHandlerExtR(opts, errorHandler, &handle_);
    TIFFOpenOptionsSetWarningHandlerExtR(opts, warningHandler, &handle_);
    tiff_ = TIFFClientOpenExt(path.c_str(), "rm", &handle_, readProc, writeProc, seekProc, closeProc, sizeProc, mapProc,
                              unmapProc, opts);
    TIFFOpenOptionsFree(opts);
    if (tiff_ == nullptr) fail(path, "libtiff cannot open it as TIFF" + why());
  }
  ~TiffFile() {
    if (tiff_ != nullptr) TIFFClose(tiff_);
  }
  TiffFile(const TiffFile&) = delete;
  TiffFile& operator=(const TiffFile&) = delete;
  TIFF* get() const { return tiff_; }
  std::string why() const { return handle_.firstError.empty() ? "" : " (" + handle_.firstError + ")"; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  InputFile file_;
  Handle handle_;
  TIFF* tiff_ = nullptr;
};

// One page's layout.
struct Page {
  std::uint32_t width = 0, height = 0;
  std::uint16_t bits = 0, format = SAMPLEFORMAT_UINT;
  SourceType type = SourceType::UInt8;
  std::string description;
  bool operator==(const Page& o) const {
    return width == o.width && height == o.height && bits == o.bits && format == o.format;
  }
};

std::string pageText(const Page& p) {
  return std::to_string(p.width) + "x" + std::to_string(p.height) + " " + toString(p.type);
}

Page readPage(const TiffFile& tiff, const std::string& where) {
  TIFF* t = tiff.get();
  Page p;
  std::uint16_t samples = 1, photometric = PHOTOMETRIC_MINISBLACK;
  TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &p.width);
  TIFFGetField(t, TIFFTAG_IMAGELENGTH, &p.height);
  TIFFGetFieldDefaulted(t, TIFFTAG_BITSPERSAMPLE, &p.bits);
  TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &samples);
  TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLEFORMAT, &p.format);
  TIFFGetField(t, TIFFTAG_PHOTOMETRIC, &photometric);
  char* description = nullptr;
  if (TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &description) == 1 && description != nullptr)
    p.description = printable(std::string(description).substr(0, 200));
  if (p.width < 1 || p.height < 1 || p.width > std::uint32_t(kMaxSide) || p.height > std::uint32_t(kMaxSide)) {
    fail(where, "a page of " + std::to_string(p.width) + "x" + std::to_string(p.height) + " pixels is outside 1 to " +
                    std::to_string(kMaxSide) + " per side");
  }
  if (samples != 1 || photometric == PHOTOMETRIC_RGB || photometric == PHOTOMETRIC_PALETTE ||
      photometric == PHOTOMETRIC_YCBCR || photometric == PHOTOMETRIC_SEPARATED) {
    fail(where, "holds colour pixels (" + std::to_string(samples) +
                    " samples per pixel); a volume needs one grey value per pixel (save the stack as 8-bit, "
                    "16-bit or 32-bit grey)");
  }
  const auto unsupported = [&] {
    fail(where, std::to_string(p.bits) + "-bit " +
                    (p.format == SAMPLEFORMAT_IEEEFP ? "float"
                     : p.format == SAMPLEFORMAT_INT  ? "signed"
                                                     : "unsigned") +
                    " pixels are not supported (8, 16 and 32-bit integers, 32 and 64-bit floats are)");
  };
  switch (p.format) {
    case SAMPLEFORMAT_UINT:
    case SAMPLEFORMAT_VOID:
      p.format = SAMPLEFORMAT_UINT;
      if (p.bits == 8) p.type = SourceType::UInt8;
      else if (p.bits == 16) p.type = SourceType::UInt16;
      else if (p.bits == 32) p.type = SourceType::UInt32;
      else unsupported();
      break;
    case SAMPLEFORMAT_INT:
      if (p.bits == 8) p.type = SourceType::Int8;
      else if (p.bits == 16) p.type = SourceType::Int16;
      else if (p.bits == 32) p.type = SourceType::Int32;
      else unsupported();
      break;
    case SAMPLEFORMAT_IEEEFP:
      if (p.bits == 32) p.type = SourceType::Float32;
      else if (p.bits == 64) p.type = SourceType::Float64;
      else unsupported();
      break;
    default: unsupported();
  }
  return p;
}

DType storedTypeOf(SourceType type) {
  switch (type) {
    case SourceType::UInt8: return DType::UInt8;
    case SourceType::UInt16: return DType::UInt16;
    case SourceType::Int16: return DType::Int16;
    default: return DType::Float32;
  }
}

template <class T>
T loadAs(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

// One source value (native order: libtiff swaps) into the stored type at `out`[i].
void store(SourceType type, const unsigned char* src, std::byte* out, std::size_t i) {
  switch (type) {
    case SourceType::UInt8: reinterpret_cast<std::uint8_t*>(out)[i] = src[0]; return;
    case SourceType::UInt16: std::memcpy(out + 2 * i, src, 2); return;
    case SourceType::Int16: std::memcpy(out + 2 * i, src, 2); return;
    case SourceType::Float32: std::memcpy(out + 4 * i, src, 4); return;
    case SourceType::Int8: reinterpret_cast<float*>(out)[i] = float(loadAs<std::int8_t>(src)); return;
    case SourceType::Int32: reinterpret_cast<float*>(out)[i] = float(loadAs<std::int32_t>(src)); return;
    case SourceType::UInt32: reinterpret_cast<float*>(out)[i] = float(loadAs<std::uint32_t>(src)); return;
    case SourceType::Float64: {
      // Beyond float's range is ±Inf (sanitised to density 0 later), never an overflowing cast.
      const double v = loadAs<double>(src);
      float f = std::numeric_limits<float>::quiet_NaN();
      if (v > double(std::numeric_limits<float>::max())) f = std::numeric_limits<float>::infinity();
      else if (v < double(std::numeric_limits<float>::lowest())) f = -std::numeric_limits<float>::infinity();
      else if (!std::isnan(v)) f = float(v);
      reinterpret_cast<float*>(out)[i] = f;
      return;
    }
    default: return;
  }
}

// Decodes the current page into slice `out` (width·height values of the stored type).
void readPagePixels(const TiffFile& tiff, const Page& page, const std::string& where, std::byte* out) {
  TIFF* t = tiff.get();
  const std::size_t width = sourceBytes(page.type);
  const auto fault = [&](const std::string& what) { fail(where, what + tiff.why()); };
  if (TIFFIsTiled(t)) {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(t, TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(t, TIFFTAG_TILELENGTH, &th);
    const tmsize_t tileBytes = TIFFTileSize(t);
    if (tw == 0 || th == 0 || tileBytes <= 0 || std::uint64_t(tileBytes) < std::uint64_t(tw) * th * width)
      fault("has broken tile sizes");
    std::vector<unsigned char> tile(static_cast<std::size_t>(tileBytes));
    for (std::uint32_t y0 = 0; y0 < page.height; y0 += th) {
      for (std::uint32_t x0 = 0; x0 < page.width; x0 += tw) {
        if (TIFFReadTile(t, tile.data(), x0, y0, 0, 0) < 0) fault("a tile cannot be decoded");
        for (std::uint32_t y = y0; y < std::min(page.height, y0 + th); ++y) {
          for (std::uint32_t x = x0; x < std::min(page.width, x0 + tw); ++x) {
            store(page.type, tile.data() + (std::size_t(y - y0) * tw + (x - x0)) * width, out,
                  std::size_t(y) * page.width + x);
          }
        }
      }
    }
    return;
  }
  const tmsize_t lineBytes = TIFFScanlineSize(t);
  if (lineBytes <= 0 || std::uint64_t(lineBytes) < std::uint64_t(page.width) * width) fault("has broken row sizes");
  std::vector<unsigned char> line(static_cast<std::size_t>(lineBytes));
  for (std::uint32_t y = 0; y < page.height; ++y) {
    if (TIFFReadScanline(t, line.data(), y, 0) < 0) fault("row " + std::to_string(y) + " cannot be decoded");
    for (std::uint32_t x = 0; x < page.width; ++x)
      store(page.type, line.data() + std::size_t(x) * width, out, std::size_t(y) * page.width + x);
  }
}

// The last run of digits in a file name (without its extension), or -1.
long long lastNumber(const std::string& path) {
  const std::string stem = std::filesystem::path(path).stem().string();
  std::size_t end = stem.size();
  while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
  if (end == 0) return -1;
  std::size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
  if (end - begin > 15) return -1;
  return std::stoll(stem.substr(begin, end - begin));
}

bool hasTiffName(const std::string& path) {
  const std::string name = lower(path);
  return name.ends_with(".tif") || name.ends_with(".tiff");
}

// The files of a numbered stack, in order.
std::vector<std::string> stackFiles(const std::string& folder) {
  std::vector<std::pair<long long, std::string>> numbered;
  for (const std::string& f : filesInFolder(folder, kMaxFolderFiles)) {
    if (!hasTiffName(f)) continue;
    const long long n = lastNumber(f);
    if (n < 0) {
      fail(folder, "the TIFF file " + excerpt(std::filesystem::path(f).filename().string(), 60) +
                       " has no number in its name; a folder of slices needs numbered names (slice_0000.tif, ...)");
    }
    numbered.emplace_back(n, f);
  }
  if (numbered.empty()) fail(folder, "holds no .tif or .tiff files");
  std::sort(numbered.begin(), numbered.end());
  for (std::size_t i = 1; i < numbered.size(); ++i) {
    const auto name = [](const std::string& p) { return std::filesystem::path(p).filename().string(); };
    if (numbered[i].first == numbered[i - 1].first) {
      fail(folder, "two TIFF files have the number " + std::to_string(numbered[i].first) + ": " +
                       name(numbered[i - 1].second) + " and " + name(numbered[i].second));
    }
    if (numbered[i].first != numbered[i - 1].first + 1) {
      const long long missing = numbered[i].first - numbered[i - 1].first - 1;
      fail(folder, "missing slice" + std::string(missing > 1 ? "s " : " ") + std::to_string(numbered[i - 1].first + 1) +
                       (missing > 1 ? " to " + std::to_string(numbered[i].first - 1) : std::string()) + ": " +
                       name(numbered[i - 1].second) + " is followed by " + name(numbered[i].second));
    }
  }
  std::vector<std::string> out;
  for (auto& [n, f] : numbered) out.push_back(std::move(f));
  return out;
}

// The sidecar PATH.json: spacing and range.
void applySidecar(const std::string& path, VolumeLayoutHints& hints) {
  std::string base = path;
  while (base.size() > 1 && base.ends_with('/')) base.pop_back();
  const std::string sidecar = base + ".json";
  if (!fileExists(sidecar)) return;
  nlohmann::json doc;
  try {
    doc = json_input::parse(readWholeFile(sidecar, sidecar, json_input::kMaxFileBytes), sidecar);
  } catch (const SceneError& e) {
    throw VolumeError(e.what());
  }
  if (!doc.is_object()) fail(sidecar, "the sidecar must be a JSON object such as {\"spacing\": [0.5, 0.5, 2]}");
  for (const auto& [key, value] : doc.items()) {
    if (key == "spacing") {
      if (!value.is_array() || value.size() != 3 || !value[0].is_number() || !value[1].is_number() ||
          !value[2].is_number())
        fail(sidecar, "field \"spacing\" must be an array of 3 positive numbers");
      const glm::vec3 s(value[0].get<float>(), value[1].get<float>(), value[2].get<float>());
      for (int i = 0; i < 3; ++i) {
        if (!(s[i] > 0.0f) || !std::isfinite(s[i]))
          fail(sidecar, "field \"spacing\" must hold positive finite numbers");
      }
      if (!hints.spacing) hints.spacing = s;  // --spacing wins
    } else if (key == "range") {
      if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number())
        fail(sidecar, "field \"range\" must be an array [low, high] of 2 numbers");
      const glm::vec2 r(value[0].get<float>(), value[1].get<float>());
      if (!std::isfinite(r.x) || !std::isfinite(r.y) || !(r.x < r.y))
        fail(sidecar, "field \"range\" must be finite with low < high");
      if (!hints.valueRange) hints.valueRange = r;
    } else {
      fail(sidecar, "unknown field " + excerpt(key) + " (known: spacing, range)");
    }
  }
}

// The slices of a stack: (file, page) pairs, and the layout of the first.
struct Stack {
  std::vector<std::string> files;  // one per slice (a folder), or the one multi-page file
  int pages = 0;                   // slices
  Page first;
};

Stack openStack(const std::string& path) {
  Stack stack;
  if (isFolder(path)) {
    stack.files = stackFiles(path);
    stack.pages = int(std::min<std::size_t>(stack.files.size(), std::size_t(kMaxPages) + 1));
    if (stack.files.size() > std::size_t(kMaxPages))
      fail(path, "holds more than " + std::to_string(kMaxPages) + " TIFF slices");
    TiffFile first(stack.files.front());
    stack.first = readPage(first, stack.files.front());
    return stack;
  }
  stack.files = {path};
  TiffFile tiff(path);
  stack.first = readPage(tiff, path);
  int pages = 1;
  while (TIFFReadDirectory(tiff.get()) == 1) {
    if (++pages > kMaxPages) fail(path, "holds more than " + std::to_string(kMaxPages) + " pages");
  }
  stack.pages = pages;
  return stack;
}

}  // namespace

bool isTiffFile(const std::string& path) {
  if (hasTiffName(path)) return true;
  try {
    InputFile file(path, path);
    unsigned char magic[4];
    if (file.read(magic, 4) != 4) return false;
    return (magic[0] == 'I' && magic[1] == 'I' && (magic[2] == 42 || magic[2] == 43) && magic[3] == 0) ||
           (magic[0] == 'M' && magic[1] == 'M' && magic[2] == 0 && (magic[3] == 42 || magic[3] == 43));
  } catch (const VolumeError&) {
    return false;
  }
}

bool isTiffFolder(const std::string& path) {
  // A folder with TIFF files and no DICOM file among the first few is a TIFF stack.
  bool tiff = false;
  std::size_t looked = 0;
  for (const std::string& f : filesInFolder(path, kMaxFolderFiles)) {
    if (hasTiffName(f)) tiff = true;
    else if (looked++ < 8 && isDicomFile(f)) return false;
  }
  return tiff;
}

Volume loadTiff(const std::string& path, const VolumeLoadOptions& options) {
  if (options.hints.frame && *options.hints.frame != 0) {
    fail(path, "volume " + std::to_string(*options.hints.frame) +
                   " is out of range: a TIFF stack holds only volume 0 (it is 3-D)");
  }
  VolumeLayoutHints hints = options.hints;
  applySidecar(path, hints);
  const Stack stack = openStack(path);
  const glm::ivec3 dims(int(stack.first.width), int(stack.first.height), stack.pages);
  {
    DataLayout layout;
    layout.dims = dims;
    layout.type = stack.first.type;
    VolumeLayoutHints checked = hints;
    checked.spacing.reset();
    checked.valueRange.reset();
    applyHeaderHints(layout, checked, path);
  }
  // Memory follows what the files hold, not what a header claims: no codec libtiff has expands
  // more than a few thousand to one (deflate 1032:1, LZW about 2700:1).
  std::uint64_t held = 0;
  for (const std::string& f : stack.files) held += checkReadableFile(f, f);
  const std::uint64_t claimed =
      std::uint64_t(dims.x) * std::uint64_t(dims.y) * std::uint64_t(dims.z) * sourceBytes(stack.first.type);
  if (claimed > held * 4096 + (std::uint64_t(1) << 24)) {
    fail(path, std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z) + " " +
                   toString(stack.first.type) + " (" + std::to_string(claimed) + " bytes) cannot come from " +
                   std::to_string(held) + " bytes of TIFF; the header's sizes are wrong");
  }
  const DType type = storedTypeOf(stack.first.type);
  Volume volume;
  try {
    volume = Volume(dims, type);
  } catch (const VolumeError& e) {
    fail(path, e.what());
  }
  const std::size_t sliceBytes = std::size_t(dims.x) * std::size_t(dims.y) * bytesPerVoxel(type);
  const auto check = [&](const Page& page, const std::string& where) {
    if (!(page == stack.first)) {
      fail(where, "is " + pageText(page) + " where the first slice is " + pageText(stack.first) +
                      "; every slice of a stack must have one size and type");
    }
  };
  if (stack.files.size() == 1 && !isFolder(path)) {
    TiffFile tiff(path);
    for (int z = 0; z < stack.pages; ++z) {
      if (options.cancel != nullptr && options.cancel->load()) fail(path, "loading cancelled");
      if (z > 0 && TIFFReadDirectory(tiff.get()) != 1)
        fail(path, "page " + std::to_string(z) + " cannot be read" + tiff.why());
      const std::string where = path + " (page " + std::to_string(z) + ")";
      const Page page = readPage(tiff, where);
      check(page, where);
      readPagePixels(tiff, page, where, volume.data() + std::size_t(z) * sliceBytes);
      if (options.progress) options.progress(float(z + 1) / float(stack.pages));
    }
  } else {
    for (int z = 0; z < stack.pages; ++z) {
      if (options.cancel != nullptr && options.cancel->load()) fail(path, "loading cancelled");
      const std::string& file = stack.files[std::size_t(z)];
      TiffFile tiff(file);
      const Page page = readPage(tiff, file);
      check(page, file);
      if (TIFFNumberOfDirectories(tiff.get()) > 1)
        fail(file, "has several pages; a folder of slices needs one page per file");
      readPagePixels(tiff, page, file, volume.data() + std::size_t(z) * sliceBytes);
      if (options.progress) options.progress(float(z + 1) / float(stack.pages));
    }
  }
  finishVolume(volume, hints, path);
  return volume;
}

VolumeFileInfo inspectTiff(const std::string& path, const VolumeLoadOptions& options) {
  VolumeLayoutHints hints = options.hints;
  applySidecar(path, hints);
  const Stack stack = openStack(path);
  VolumeFileInfo info;
  info.format = "TIFF";
  info.dims = glm::ivec3(int(stack.first.width), int(stack.first.height), stack.pages);
  info.type = toString(stack.first.type);
  info.spacing = hints.spacing.value_or(glm::vec3(1.0f));
  info.description = stack.first.description;
  return info;
}

}  // namespace vvrt::io
