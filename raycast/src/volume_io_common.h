// Private to the loaders (volume_io*.cpp): the layout every format parser produces, the byte
// streams (plain file, gzip inflate) and the one routine that turns a layout into a Volume.
// Each parser only reads its header; sizes, allocation, byte order, progress and cancel live
// here so that every format gets the same checks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/volume.h"
#include "vvrt/raycast/volume_io.h"

namespace vvrt::io {

// Types as found in files. The first four are stored as they are; the others are converted to
// float32 at load (docs/formats.md: the density of RENDERING.md §1 from their value range).
enum class SourceType { UInt8, UInt16, Int16, Float32, Int8, Int32, UInt32, Float64, Int64, UInt64 };

std::size_t sourceBytes(SourceType type);
const char* toString(SourceType type);
SourceType sourceTypeOf(DType type);

// Where the voxels are and how they are laid out.
struct DataLayout {
  glm::ivec3 dims{0};
  SourceType type = SourceType::UInt8;
  bool bigEndian = false;
  glm::vec3 spacing{1.0f};
  std::optional<glm::vec2> valueRange;  // in physical units (after scaling), when given

  std::string dataPath;          // the file holding the voxels
  std::string dataName;          // how messages name it ("a.raw" or "a.raw (data file of a.nhdr)")
  std::uint64_t fileOffset = 0;  // where the (possibly compressed) data stream starts in the file
  bool gzip = false;             // the stream is gzip (or zlib) compressed
  bool bzip2 = false;            // the stream is bzip2 compressed (NRRD "encoding: bzip2")
  std::uint64_t lineSkip = 0;    // NRRD "line skip": lines to skip in the file, before decompression
  std::uint64_t byteSkip = 0;    // bytes to skip in the (decompressed) stream after the lines
  bool dataAtEnd = false;        // NRRD "byte skip: -1": the voxels are the last bytes of the file
  bool exactSize = false;        // headerless raw: the file holds exactly the voxels, nothing more
  // NRRD: a compressed stream must hold exactly byte skip + the voxels; more means the header
  // does not describe the data (a misaligned read would render garbage).
  bool exactStream = false;

  // Several volumes one after another (4-D): `frames` of them, `frame` the one to read.
  int frames = 1;
  int frame = 0;
  VolumeOrientation orientation;

  // NIfTI scl_slope / scl_inter: physical value = slope·stored + inter.
  float slope = 1.0f;
  float inter = 0.0f;
};

// "PATH: what" as a VolumeError.
[[noreturn]] void fail(const std::string& where, const std::string& what);
// A short printable excerpt of untrusted text for messages: control bytes become '?', long
// text is cut.
std::string excerpt(std::string_view text, std::size_t maxLength = 40);

// Throws "PATH: no such file" (or "is a directory", "cannot open") unless the path names a
// readable regular file; returns its size.
std::uint64_t checkReadableFile(const std::string& path, const std::string& name);

// A number for messages ("0.5", "1e+20"), not std::to_string's fixed six decimals.
std::string number(double value);
// Untrusted text for messages with control and non-ASCII bytes replaced by '?'.
std::string printable(std::string_view text);

// While a MemoryFileScope lives, the loaders on this thread read the given files instead of the
// disk (loadVolumeFromMemory): checkReadableFile, fileExists and InputFile look them up there.
class MemoryFileScope {
 public:
  explicit MemoryFileScope(const MemoryFiles& files);
  ~MemoryFileScope();
  MemoryFileScope(const MemoryFileScope&) = delete;
  MemoryFileScope& operator=(const MemoryFileScope&) = delete;

 private:
  const MemoryFiles* previous_;
};
// The files of the innermost MemoryFileScope on this thread; null: the disk.
const MemoryFiles* memoryFiles();
// Whether `path` names something (on disk, or in memory while a MemoryFileScope lives).
bool fileExists(const std::string& path);

// Whether `path` names a folder (on disk, or in memory: some file's path starts with "PATH/").
bool isFolder(const std::string& path);
// The regular files directly in `folder` (not below), as paths "FOLDER/NAME", sorted by name;
// at most `limit` of them, else a VolumeError naming the folder. From memory while a
// MemoryFileScope lives.
std::vector<std::string> filesInFolder(const std::string& folder, std::size_t limit);
// The whole file, at most `limit` bytes (else a VolumeError naming it); through InputFile, so
// from memory while a MemoryFileScope lives.
std::string readWholeFile(const std::string& path, const std::string& name, std::uint64_t limit);

// Lowercased copy (ASCII).
std::string lower(std::string_view text);

// A FILE* that closes itself.
class InputFile {
 public:
  InputFile(const std::string& path, const std::string& name);  // throws VolumeError
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  std::uint64_t size() const { return size_; }
  // Empty while the open file is as it was when opened; else what changed ("it had 10 bytes
  // when opened and has 4 now", "it was modified while being read"), for a message. A file that
  // is deleted or renamed over while open is not a change: its bytes stay readable as opened.
  std::string changedSinceOpen() const;
  void seek(std::uint64_t offset);
  // Reads up to n bytes; fewer only at the end of the file. Throws on a read error.
  std::size_t read(void* dst, std::size_t n);

 private:
  std::FILE* file_ = nullptr;     // null for a file held in memory
  const char* memory_ = nullptr;  // the bytes of a file held in memory
  std::uint64_t memoryPos_ = 0;
  std::string name_;
  std::uint64_t size_ = 0;
  std::int64_t mtimeNs_ = 0;  // st_mtim at open
};

// A byte stream over a file from a given offset, plain or inflated, with skipping. read()
// returns fewer bytes than asked only at the end of the data; corrupt compressed data throws.
class ByteStream {
 public:
  enum class Compression { None, Gzip, Bzip2 };
  ByteStream(InputFile& file, std::uint64_t offset, Compression compression, std::string name);
  ByteStream(InputFile& file, std::uint64_t offset, bool gzip, std::string name)
      : ByteStream(file, offset, gzip ? Compression::Gzip : Compression::None, std::move(name)) {}
  ~ByteStream();
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;

  std::size_t read(std::byte* dst, std::size_t n);
  // Skips n bytes; returns how many could be skipped.
  std::uint64_t skip(std::uint64_t n);
  // Skips n lines (through n '\n' bytes); returns the bytes consumed, or nullopt when the
  // stream ended first.
  std::optional<std::uint64_t> skipLines(std::uint64_t n);

 private:
  std::size_t readSome(std::byte* dst, std::size_t n);  // unbuffered
  std::size_t inflateSome(std::byte* dst, std::size_t n);
  std::size_t bunzipSome(std::byte* dst, std::size_t n);

  InputFile& file_;
  bool gzip_;
  std::string name_;
  struct Inflater;
  Inflater* inflater_ = nullptr;
  struct Bunzipper;
  Bunzipper* bunzipper_ = nullptr;
  std::vector<std::byte> pending_;  // bytes read ahead by skipLines, returned first
  std::size_t pendingPos_ = 0;
};

// The most a deflate stream can expand (1032:1 is deflate's limit, plus gzip header slack):
// used to reject a header that claims far more data than a compressed file can hold before
// anything is allocated.
constexpr std::uint64_t kMaxDeflateRatio = 1032;

// Reads the voxels a layout describes into a Volume, checks sizes before allocating, swaps
// bytes, converts, applies scaling, sanitises NaN/Inf, sets the value range, histogram and
// name. `path` is the file the user named.
Volume readVolumeData(const DataLayout& layout, const std::string& path, const VolumeLoadOptions& options);

// Overrides a header's layout with what the user gave (VolumeLayoutHints), validating it.
void applyHints(DataLayout& layout, const VolumeLayoutHints& hints, const std::string& path);
// For formats with a header: dims, dtype and endian hints must agree with it (a hint that
// would reinterpret the bytes renders garbage); spacing and range are applied.
void applyHeaderHints(DataLayout& layout, const VolumeLayoutHints& hints, const std::string& path);

// The value range given by the user, the histogram, the name and the rest a loader that fills
// the voxels itself (DICOM, TIFF) sets as readVolumeData does; `path` names the source.
void finishVolume(Volume& volume, const VolumeLayoutHints& hints, const std::string& path);

// Per-format header readers (volume_io_raw.cpp, volume_io_nrrd.cpp, volume_io_nifti.cpp).
DataLayout rawLayout(const std::string& path, const VolumeLayoutHints& hints);
DataLayout nrrdLayout(const std::string& path, bool allowDataOutsideHeaderFolder);
DataLayout niftiLayout(const std::string& path);

// Formats whose voxels come from several files or need their library's decoder: loaded whole
// (volume_io_dicom.cpp, volume_io_tiff.cpp). `path` is a folder or a file in the series.
bool isDicomFile(const std::string& path);  // "DICM" at byte 128, or a .dcm/.dicom/.ima name
Volume loadDicom(const std::string& path, const VolumeLoadOptions& options);
VolumeFileInfo inspectDicom(const std::string& path, const VolumeLoadOptions& options);
bool isTiffFile(const std::string& path);  // a .tif/.tiff name or the TIFF magic
// A folder holding .tif/.tiff files (and no DICOM): a numbered TIFF stack.
bool isTiffFolder(const std::string& path);
Volume loadTiff(const std::string& path, const VolumeLoadOptions& options);
VolumeFileInfo inspectTiff(const std::string& path, const VolumeLoadOptions& options);

}  // namespace vvrt::io
