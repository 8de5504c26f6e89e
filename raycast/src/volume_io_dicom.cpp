// DICOM series through GDCM: a folder of single-frame slices (CT, MR, the files a scanner
// writes), or one file of it, becomes one volume. GDCM parses the files and decodes the pixel
// data (uncompressed, JPEG, JPEG-LS, JPEG 2000, RLE); the series logic is here, as ParaView and
// 3D Slicer users expect it (docs/formats.md):
//  - the files of a folder are grouped by Series Instance UID; a folder with several series
//    lists them and VolumeLayoutHints::series (--series UID) picks one; a file named picks its
//    own series.
//  - slices are ordered by their Image Position (Patient) along the slice normal (the cross
//    product of Image Orientation (Patient)'s row and column directions), not by file name or
//    Instance Number; the spacing between slices comes from those positions (the Slice
//    Thickness is not the spacing), in-plane spacing from Pixel Spacing.
//  - a gap of more than 1.5 times the usual step is "missing slices", steps that differ by more
//    than 1 % are "irregular spacing", slices whose positions drift sideways by half a pixel or
//    more over the stack are "gantry tilt", two slices at one position are "duplicates": each a
//    message naming the files, never a distorted volume.
//  - Rescale Slope / Intercept are applied per slice: the voxels are the physical values
//    (Hounsfield units for CT). Stored as int16 when every physical value is an integer that
//    fits, uint8 / uint16 when there is no rescale and the values do not fit int16, else float32.
//  - the orientation (LPS in DICOM) is carried into Volume::orientation as RAS.
// Every file is read through the loaders' file layer (InputFile), so the same code reads from
// memory under loadVolumeFromMemory (fuzzing) and from disk.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <istream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <streambuf>
#include <string>
#include <vector>

#include <gdcmDataSet.h>
#include <gdcmFile.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmReader.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>
#include <gdcmTransferSyntax.h>

#include "volume_io_common.h"
#include "vvrt/raycast/error.h"

namespace vvrt::io {

namespace {

constexpr std::size_t kMaxFolderFiles = 100000;           // more than any series has slices
constexpr std::uint64_t kMaxDicomFileBytes = 1ull << 31;  // one slice, even uncompressed float 16384²
constexpr int kMaxSide = 1 << 14;                         // rows or columns of one slice
// A compressed slice decodes to at most this many times its encoded bytes (plus 1 MiB): JPEG-LS
// and RLE reach a few hundred to one on flat images; a claim beyond that is a broken header,
// refused before the decoder allocates.
constexpr std::uint64_t kMaxDecodeRatio = 4096;

// GDCM reports parse problems on stderr through gdcm::Trace; ours are the messages.
void quietGdcm() {
  static std::once_flag once;
  std::call_once(once, [] {
    gdcm::Trace::SetDebug(false);
    gdcm::Trace::SetWarning(false);
    gdcm::Trace::SetError(false);
  });
}

// A read-only std::streambuf over bytes in memory (GDCM reads from a std::istream, and seeks).
class MemoryBuffer : public std::streambuf {
 public:
  explicit MemoryBuffer(const std::string& bytes) {
    char* begin = const_cast<char*>(bytes.data());
    setg(begin, begin, begin + bytes.size());
  }

 protected:
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    const off_type size = egptr() - eback();
    off_type base = 0;
    if (dir == std::ios_base::cur) base = gptr() - eback();
    else if (dir == std::ios_base::end) base = size;
    const off_type target = base + off;
    if (target < 0 || target > size) return pos_type(off_type(-1));
    setg(eback(), eback() + target, egptr());
    return pos_type(target);
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode mode) override {
    return seekoff(off_type(pos), std::ios_base::beg, mode);
  }
};

// A file's bytes and an istream over them for GDCM.
struct DicomBytes {
  std::string bytes;
  MemoryBuffer buffer;
  std::istream stream;
  explicit DicomBytes(std::string b) : bytes(std::move(b)), buffer(bytes), stream(&buffer) {}
};

std::string fileName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// The value of a string element (trailing spaces and NULs, DICOM's padding, removed).
std::string text(const gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element) {
  const gdcm::Tag tag(group, element);
  if (!ds.FindDataElement(tag)) return {};
  const gdcm::ByteValue* value = ds.GetDataElement(tag).GetByteValue();
  if (value == nullptr || value->GetPointer() == nullptr) return {};
  std::string s(value->GetPointer(), value->GetLength());
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  std::size_t start = 0;
  while (start < s.size() && s[start] == ' ') ++start;
  return s.substr(start);
}

// A US element (little endian: big-endian files are refused before this is asked).
std::optional<int> unsignedShort(const gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element) {
  const gdcm::Tag tag(group, element);
  if (!ds.FindDataElement(tag)) return std::nullopt;
  const gdcm::ByteValue* value = ds.GetDataElement(tag).GetByteValue();
  if (value == nullptr || value->GetPointer() == nullptr || value->GetLength() < 2) return std::nullopt;
  const auto* b = reinterpret_cast<const unsigned char*>(value->GetPointer());
  return int(b[0]) | (int(b[1]) << 8);
}

// A DS or IS element: backslash-separated decimals. Empty when absent; a value that is no
// finite number fails naming the attribute.
std::vector<double> decimals(const gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element, const char* what,
                             const std::string& where) {
  const std::string s = text(ds, group, element);
  std::vector<double> out;
  if (s.empty()) return out;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    const std::size_t end = std::min(s.find('\\', pos), s.size());
    std::string part = s.substr(pos, end - pos);
    while (!part.empty() && part.back() == ' ') part.pop_back();
    std::size_t lead = 0;
    while (lead < part.size() && part[lead] == ' ') ++lead;
    part = part.substr(lead);
    char* stop = nullptr;
    const double v = part.empty() ? 0.0 : std::strtod(part.c_str(), &stop);
    if (part.empty() || stop == nullptr || *stop != '\0' || !std::isfinite(v)) {
      fail(where, std::string(what) + " holds " + excerpt(s) + ", which is no list of finite numbers");
    }
    out.push_back(v);
    if (out.size() > 16) fail(where, std::string(what) + " holds more values than it can have: " + excerpt(s));
    pos = end + 1;
  }
  return out;
}

glm::dvec3 cross(const glm::dvec3& a, const glm::dvec3& b) { return glm::cross(a, b); }

// GDCM trusts element lengths: a 4 GiB length in a 300-byte file makes it allocate and zero
// the 4 GiB (and, when the read then fails, try again under other transfer syntaxes), which
// took over 30 s in a test. So before GDCM sees a file, its element structure is walked here
// (Part 5 §7: the meta group in explicit VR little endian, the rest as its transfer syntax
// says; sequences and encapsulated pixel data of undefined length item by item) and any length
// beyond the end of the file, or nesting deeper than any real file has, is refused.
class ElementWalker {
 public:
  ElementWalker(const std::string& bytes, const std::string& path) : b_(bytes), path_(path) {}

  // Throws VolumeError naming the file for a length or nesting it cannot hold.
  void walk() {
    std::size_t pos = 0;
    if (b_.size() >= 132 && std::memcmp(b_.data() + 128, "DICM", 4) == 0) pos = 132;
    bool explicitVr = true;
    std::string syntax;
    // The meta group (0002,xxxx): explicit VR little endian.
    while (pos + 8 <= b_.size() && u16(pos) == 0x0002) {
      const std::size_t start = pos;
      const std::uint16_t element = u16(pos + 2);
      const std::uint64_t length = header(pos, true);
      if (length == kUndefined) fail(path_, "a meta header element has an undefined length");
      need(pos, length, start);
      if (element == 0x0010) syntax = std::string(b_.data() + pos, std::size_t(length));
      pos += std::size_t(length);
    }
    // A few bytes that cannot be an element: cut off. (GDCM asserts, and so aborts the program,
    // on a meta header that ends inside an element: found by fuzz_dicom.)
    if (pos < b_.size() && pos + 8 > b_.size()) cutOff(pos);
    // Nothing after the preamble or the meta header: GDCM asserts (aborts the program) on such a
    // file, in its meta header reader or at the end of the stream (found by fuzz_dicom).
    if (pos > 0 && pos >= b_.size())
      fail(path_,
           std::string("holds no data set: the file ends after its ") + (pos > 132 ? "meta header" : "preamble"));
    while (!syntax.empty() && (syntax.back() == '\0' || syntax.back() == ' ')) syntax.pop_back();
    syntax_ = syntax;
    if (syntax == "1.2.840.10008.1.2") explicitVr = false;
    else if (syntax == "1.2.840.10008.1.2.1.99")
      fail(path_, "uses the Deflated Explicit VR Little Endian transfer syntax, which is not supported");
    else if (syntax.empty() && pos + 6 <= b_.size()) {
      // No meta header: guess as GDCM does, from whether a VR follows the first tag.
      explicitVr = std::isupper(static_cast<unsigned char>(b_[pos + 4])) &&
                   std::isupper(static_cast<unsigned char>(b_[pos + 5]));
    }
    explicit_ = explicitVr;
    dataset(pos, b_.size(), 0);
  }

 private:
  static constexpr std::uint64_t kUndefined = 0xffffffffu;

  std::uint16_t u16(std::size_t at) const {
    return std::uint16_t(static_cast<unsigned char>(b_[at]) | (static_cast<unsigned char>(b_[at + 1]) << 8));
  }
  static std::string hex4(std::uint16_t v) {
    char text[8];
    std::snprintf(text, sizeof text, "%04X", v);
    return text;
  }
  std::uint32_t u32(std::size_t at) const { return std::uint32_t(u16(at)) | (std::uint32_t(u16(at + 2)) << 16); }

  void need(std::size_t pos, std::uint64_t length, std::size_t elementStart) const {
    if (length > b_.size() - pos) {
      char tag[16];
      std::snprintf(tag, sizeof tag, "(%04X,%04X)", u16(elementStart), u16(elementStart + 2));
      fail(path_, std::string("truncated or corrupt: element ") + tag + " claims " + std::to_string(length) +
                      " bytes at byte " + std::to_string(pos) + ", the file has " + std::to_string(b_.size() - pos) +
                      " left");
    }
  }

  // Reads an element header at pos (advanced past it); returns its value length.
  std::uint64_t header(std::size_t& pos, bool explicitVr) const {
    if (pos + 8 > b_.size()) fail(path_, "truncated: an element header is cut off at byte " + std::to_string(pos));
    const std::uint16_t group = u16(pos);
    if (group == 0xfffe || !explicitVr) {  // items and delimiters have no VR
      const std::uint32_t length = u32(pos + 4);
      pos += 8;
      return length;
    }
    const char vr[2] = {b_[pos + 4], b_[pos + 5]};
    // A VR that is none of Part 5's: GDCM would give up on the declared transfer syntax and
    // parse the file again under others, where any four bytes can become a 4 GiB length (a
    // fuzzed "LS" for "CS" cost 8 s and gigabytes). Said here instead.
    static const char* const kAll[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FD", "FL", "IS", "LO", "LT",
                                       "OB", "OD", "OF", "OL", "OV", "OW", "PN", "SH", "SL", "SQ", "SS", "ST",
                                       "SV", "TM", "UC", "UI", "UL", "UN", "UR", "US", "UT", "UV"};
    if (!std::any_of(std::begin(kAll), std::end(kAll), [&](const char* v) { return v[0] == vr[0] && v[1] == vr[1]; })) {
      char tag[16];
      std::snprintf(tag, sizeof tag, "(%04X,%04X)", group, u16(pos + 2));
      fail(path_, std::string("corrupt: element ") + tag + " at byte " + std::to_string(pos) + " has the VR " +
                      excerpt(std::string_view(vr, 2)) + ", which DICOM does not define");
    }
    static const char* const kLong[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"};
    const bool isLong =
        std::any_of(std::begin(kLong), std::end(kLong), [&](const char* v) { return v[0] == vr[0] && v[1] == vr[1]; });
    if (isLong) {
      if (pos + 12 > b_.size()) fail(path_, "truncated: an element header is cut off at byte " + std::to_string(pos));
      const std::uint32_t length = u32(pos + 8);
      pos += 12;
      return length;
    }
    const std::uint16_t length = u16(pos + 6);
    pos += 8;
    return length;
  }

  // Elements from pos up to end (a dataset or an item of defined length) or up to an item
  // delimiter.
  std::size_t dataset(std::size_t pos, std::size_t end, int depth) {
    if (depth > 16) fail(path_, "nests sequences deeper than 16 levels");
    while (pos + 8 <= end) {
      const std::size_t start = pos;
      const std::uint16_t group = u16(pos), element = u16(pos + 2);
      // UN of undefined length holds its items in implicit VR (Part 5 §6.2.2), whatever the
      // file's transfer syntax.
      const bool unknown = explicit_ && group != 0xfffe && b_[pos + 4] == 'U' && b_[pos + 5] == 'N';
      const char vr0 = b_[pos + 4], vr1 = b_[pos + 5];
      const std::uint64_t length = header(pos, explicit_);
      if (group == 0xfffe && element == 0xe00d) return pos;  // item delimiter
      if (group == 0xfffe)
        fail(path_,
             "corrupt: an item tag (FFFE," + hex4(element) + ") outside a sequence at byte " + std::to_string(start));
      const bool pixels = depth == 0 && group == 0x7fe0 && element == 0x0010;
      if (explicit_ && depth == 0 && group == 0x0028) imagePixelVr(element, vr0, vr1, start);
      if (length == kUndefined && explicit_ && group != 0xfffe) {
        // Part 5 §7.1.2: undefined length only for SQ, UN and encapsulated Pixel Data (OB/OW).
        // GDCM asserts (aborts the program) on any other, e.g. an OB of undefined length under
        // a mutated tag (found by fuzz_dicom).
        const bool sq = vr0 == 'S' && vr1 == 'Q';
        const bool encapsulated = group == 0x7fe0 && element == 0x0010 && vr0 == 'O' && (vr1 == 'B' || vr1 == 'W');
        if (!sq && !unknown && !encapsulated) {
          char tag[16];
          std::snprintf(tag, sizeof tag, "(%04X,%04X)", group, element);
          fail(path_, std::string("corrupt: element ") + tag + " at byte " + std::to_string(start) + " (VR " +
                          excerpt(std::string_view(b_.data() + start + 4, 2)) +
                          ") has an undefined length, which DICOM allows only for SQ, UN and encapsulated Pixel Data");
        }
      }
      if (length == kUndefined) {
        const bool wasExplicit = explicit_;
        if (unknown) explicit_ = false;
        pos = sequence(pos, depth + 1);  // SQ, UN or encapsulated pixel data
        explicit_ = wasExplicit;
        if (pixels) {
          pixelBytes_ = pos - start;
          encapsulated_ = true;
          pixelOffset_ = start + (explicit_ ? 12 : 8);  // the first item (the offset table)
        }
        continue;
      }
      need(pos, length, start);
      if (pixels) {
        pixelBytes_ = length;
        pixelOffset_ = pos;
      }
      pos += std::size_t(length);
    }
    if (pos < end) cutOff(pos);
    return end;
  }

  // The Image Pixel module's elements GDCM reads as typed attributes while it decodes: GDCM
  // asserts (aborts) when one has another VR than the dictionary's (a fuzzed Bits Stored).
  void imagePixelVr(std::uint16_t element, char vr0, char vr1, std::size_t start) const {
    static const struct {
      std::uint16_t element;
      const char* vr;
    } kImagePixel[] = {{0x0002, "US"}, {0x0004, "CS"}, {0x0006, "US"}, {0x0008, "IS"}, {0x0010, "US"},
                       {0x0011, "US"}, {0x0030, "DS"}, {0x0100, "US"}, {0x0101, "US"}, {0x0102, "US"},
                       {0x0103, "US"}, {0x1050, "DS"}, {0x1051, "DS"}, {0x1052, "DS"}, {0x1053, "DS"}};
    for (const auto& e : kImagePixel) {
      if (e.element != element || (e.vr[0] == vr0 && e.vr[1] == vr1)) continue;
      fail(path_, "corrupt: element (0028," + hex4(element) + ") at byte " + std::to_string(start) + " has the VR " +
                      excerpt(std::string_view(b_.data() + start + 4, 2)) + ", where DICOM says " + e.vr);
    }
  }

  [[noreturn]] void cutOff(std::size_t pos) const {
    fail(path_, "truncated: the file ends " + std::to_string(b_.size() - pos) +
                    " bytes into an element header at byte " + std::to_string(pos));
  }

  // Items of an undefined-length sequence (or fragments), up to the sequence delimiter.
  std::size_t sequence(std::size_t pos, int depth) {
    if (depth > 16) fail(path_, "nests sequences deeper than 16 levels");
    while (pos + 8 <= b_.size()) {
      const std::size_t start = pos;
      const std::uint16_t group = u16(pos), element = u16(pos + 2);
      // Only items (FFFE,E000) and the delimiter (FFFE,E0DD): GDCM asserts (aborts) on any other
      // (FFFE,xxxx) there (found by fuzz_dicom).
      if (group != 0xfffe || (element != 0xe000 && element != 0xe0dd))
        fail(path_, "corrupt: a sequence holds something other than items at byte " + std::to_string(pos));
      const std::uint32_t length = u32(pos + 4);
      pos += 8;
      if (element == 0xe0dd) return pos;  // sequence delimiter
      if (length == kUndefined) {
        pos = dataset(pos, b_.size(), depth + 1);
        continue;
      }
      need(pos, length, start);
      pos += length;
    }
    // The file ends a few bytes into an item's header: GDCM asserts (aborts) there (fuzz_dicom).
    if (pos < b_.size()) cutOff(pos);
    return b_.size();
  }

  const std::string& b_;
  const std::string& path_;
  bool explicit_ = true;
  std::uint64_t pixelBytes_ = 0;  // the top-level Pixel Data's value length (encapsulated: all of it)
  std::size_t pixelOffset_ = 0;   // where its value starts (not encapsulated)
  bool encapsulated_ = false;
  std::string syntax_;

 public:
  std::size_t pixelOffset() const { return pixelOffset_; }

  // RLE Lossless (PS3.5 Annex G): the first fragment's header must name one segment per byte of
  // a sample with offsets inside the fragment, in order. GDCM's decoder reads past its buffers
  // on headers that do not (a SEGV found by fuzz_dicom), so they are refused first.
  void checkRle(int bytesPerSample) const {
    if (syntax_ != "1.2.840.10008.1.2.5" || !encapsulated_) return;
    std::size_t pos = pixelOffset_;
    const auto item = [&](std::uint32_t& length) {
      if (pos + 8 > b_.size() || u16(pos) != 0xfffe || u16(pos + 2) != 0xe000)
        fail(path_, "corrupt RLE pixel data: no fragment at byte " + std::to_string(pos));
      length = u32(pos + 4);
      pos += 8;
      if (length > b_.size() - pos) fail(path_, "corrupt RLE pixel data: a fragment runs past the end of the file");
    };
    std::uint32_t length = 0;
    item(length);  // the basic offset table
    pos += length;
    item(length);  // the first frame's first fragment
    if (length < 64) fail(path_, "corrupt RLE pixel data: the fragment is shorter than the 64-byte RLE header");
    const std::uint32_t segments = u32(pos);
    if (segments != std::uint32_t(bytesPerSample))
      fail(path_, "corrupt RLE pixel data: " + std::to_string(segments) + " segments where " +
                      std::to_string(bytesPerSample) + "-byte samples need " + std::to_string(bytesPerSample));
    std::uint32_t previous = 0;
    for (std::uint32_t i = 0; i < segments; ++i) {
      const std::uint32_t offset = u32(pos + 4 + 4 * i);
      if ((i == 0 && offset != 64) || (i > 0 && offset <= previous) || offset >= length)
        fail(path_, "corrupt RLE pixel data: segment " + std::to_string(i) + " starts at " + std::to_string(offset) +
                        ", outside its fragment of " + std::to_string(length) + " bytes or out of order");
      previous = offset;
    }
  }
  std::uint64_t pixelBytes() const { return pixelBytes_; }
  bool encapsulated() const { return encapsulated_; }
};

// What one slice's header says.
struct Slice {
  std::string path;
  std::string seriesUid, seriesDescription, modality;
  int rows = 0, columns = 0;
  int bitsAllocated = 0, bitsStored = 0, highBit = 0, pixelRepresentation = 0, samples = 1;
  std::string photometric;
  int frames = 1;
  bool hasPosition = false;
  glm::dvec3 position{0.0};
  glm::dvec3 row{1, 0, 0}, column{0, 1, 0};
  bool hasOrientation = false;
  glm::dvec2 pixelSpacing{1.0};  // (between columns = x, between rows = y)
  bool hasPixelSpacing = false;
  double sliceThickness = 0.0;
  double slope = 1.0, intercept = 0.0;
  double instance = 0.0;
  double tilt = 0.0;  // Gantry/Detector Tilt, degrees, for the message
  bool encapsulated = false;
  std::uint64_t pixelBytes = 0;  // what the file's Pixel Data holds (ElementWalker)
  double along = 0.0;            // position along the series normal, set when sorting
};

// Reads a file's header (up to the pixel data). Returns false with `why` when it is no DICOM
// image (a DICOMDIR, a text file, a DICOM file without pixels); throws for a DICOM image whose
// header is broken in a way worth saying.
bool readSliceHeader(const std::string& path, Slice& s, std::string& why) {
  quietGdcm();
  DicomBytes file(readWholeFile(path, path, kMaxDicomFileBytes));
  const bool magic = file.bytes.size() >= 132 && std::memcmp(file.bytes.data() + 128, "DICM", 4) == 0;
  ElementWalker walker(file.bytes, path);
  try {
    walker.walk();
  } catch (const VolumeError& e) {
    if (magic) throw;  // a DICOM file, broken: said as such
    why = std::string("no DICOM file (") + (std::string(e.what()).substr(path.size() + 2)) + ")";
    return false;
  }
  gdcm::Reader reader;
  reader.SetStream(file.stream);
  const std::set<gdcm::Tag> skip;
  bool ok = false;
  try {
    ok = reader.ReadUpToTag(gdcm::Tag(0x7fe0, 0x0010), skip);
  } catch (const std::exception& e) {
    why = std::string("GDCM cannot parse it (") + printable(e.what()) + ")";
    return false;
  } catch (...) {
    why = "GDCM cannot parse it";
    return false;
  }
  if (!ok) {
    why = "GDCM cannot parse it as DICOM";
    return false;
  }
  const gdcm::File& f = reader.GetFile();
  const gdcm::DataSet& ds = f.GetDataSet();
  const gdcm::TransferSyntax& ts = f.GetHeader().GetDataSetTransferSyntax();
  s.path = path;
  const auto rows = unsignedShort(ds, 0x0028, 0x0010), columns = unsignedShort(ds, 0x0028, 0x0011);
  if (!rows || !columns) {
    why = "holds no image (no Rows / Columns)";
    return false;
  }
  if (ts == gdcm::TransferSyntax::ExplicitVRBigEndian) {
    fail(path,
         "uses the retired Explicit VR Big Endian transfer syntax, which is not supported (convert it, "
         "e.g. gdcmconv --raw)");
  }
  s.encapsulated = ts.IsEncapsulated();
  s.rows = *rows;
  s.columns = *columns;
  s.bitsAllocated = unsignedShort(ds, 0x0028, 0x0100).value_or(0);
  s.bitsStored = unsignedShort(ds, 0x0028, 0x0101).value_or(s.bitsAllocated);
  s.highBit = unsignedShort(ds, 0x0028, 0x0102).value_or(s.bitsStored - 1);
  s.pixelRepresentation = unsignedShort(ds, 0x0028, 0x0103).value_or(0);
  s.samples = unsignedShort(ds, 0x0028, 0x0002).value_or(1);
  s.photometric = text(ds, 0x0028, 0x0004);
  s.seriesUid = text(ds, 0x0020, 0x000e);
  s.seriesDescription = printable(text(ds, 0x0008, 0x103e));
  s.modality = printable(text(ds, 0x0008, 0x0060));
  if (const auto n = decimals(ds, 0x0028, 0x0008, "Number of Frames (0028,0008)", path); !n.empty()) {
    s.frames = n[0] >= 1.0 && n[0] < 1e9 ? int(n[0]) : 0;
  }
  if (const auto p = decimals(ds, 0x0020, 0x0032, "Image Position (Patient) (0020,0032)", path); !p.empty()) {
    if (p.size() != 3) fail(path, "Image Position (Patient) (0020,0032) must hold 3 numbers");
    s.position = glm::dvec3(p[0], p[1], p[2]);
    s.hasPosition = true;
  }
  if (const auto o = decimals(ds, 0x0020, 0x0037, "Image Orientation (Patient) (0020,0037)", path); !o.empty()) {
    if (o.size() != 6) fail(path, "Image Orientation (Patient) (0020,0037) must hold 6 numbers");
    const glm::dvec3 r(o[0], o[1], o[2]), c(o[3], o[4], o[5]);
    const double lr = glm::length(r), lc = glm::length(c);
    if (std::abs(lr - 1.0) > 0.01 || std::abs(lc - 1.0) > 0.01 || std::abs(glm::dot(r, c)) > 0.01) {
      fail(path, "Image Orientation (Patient) (0020,0037) " + excerpt(text(ds, 0x0020, 0x0037), 80) +
                     " is not two perpendicular unit directions");
    }
    s.row = r / lr;
    s.column = c / lc;
    s.hasOrientation = true;
  }
  if (const auto sp = decimals(ds, 0x0028, 0x0030, "Pixel Spacing (0028,0030)", path); !sp.empty()) {
    if (sp.size() != 2 || !(sp[0] > 0.0) || !(sp[1] > 0.0))
      fail(path, "Pixel Spacing (0028,0030) must hold 2 positive numbers, got " + excerpt(text(ds, 0x0028, 0x0030)));
    s.pixelSpacing = glm::dvec2(sp[1], sp[0]);  // DICOM gives row spacing (y) first
    s.hasPixelSpacing = true;
  }
  if (const auto t = decimals(ds, 0x0018, 0x0050, "Slice Thickness (0018,0050)", path); !t.empty() && t[0] > 0.0) {
    s.sliceThickness = t[0];
  }
  if (const auto v = decimals(ds, 0x0028, 0x1053, "Rescale Slope (0028,1053)", path); !v.empty()) {
    if (v[0] == 0.0) fail(path, "Rescale Slope (0028,1053) is 0: every voxel would have one value");
    s.slope = v[0];
  }
  if (const auto v = decimals(ds, 0x0028, 0x1052, "Rescale Intercept (0028,1052)", path); !v.empty())
    s.intercept = v[0];
  if (const auto v = decimals(ds, 0x0020, 0x0013, "Instance Number (0020,0013)", path); !v.empty()) s.instance = v[0];
  if (const auto v = decimals(ds, 0x0018, 0x1120, "Gantry/Detector Tilt (0018,1120)", path); !v.empty()) s.tilt = v[0];

  // The pixel layout, checked once here so that the load cannot be steered into a huge or
  // misread buffer.
  if (s.rows < 1 || s.columns < 1 || s.rows > kMaxSide || s.columns > kMaxSide) {
    fail(path, "an image of " + std::to_string(s.columns) + "x" + std::to_string(s.rows) + " pixels is outside 1 to " +
                   std::to_string(kMaxSide) + " per side");
  }
  if (s.samples != 1 || (s.photometric != "MONOCHROME2" && s.photometric != "MONOCHROME1" && !s.photometric.empty())) {
    fail(path, "holds " + (s.photometric.empty() ? std::string("colour") : printable(s.photometric)) + " pixels (" +
                   std::to_string(s.samples) + " samples per pixel); a volume needs one grey value per pixel");
  }
  if (s.bitsAllocated != 8 && s.bitsAllocated != 16 && s.bitsAllocated != 32) {
    fail(path, "Bits Allocated (0028,0100) is " + std::to_string(s.bitsAllocated) + "; 8, 16 and 32 are supported");
  }
  if (s.bitsStored < 1 || s.bitsStored > s.bitsAllocated || s.highBit != s.bitsStored - 1) {
    fail(path, "Bits Stored " + std::to_string(s.bitsStored) + " and High Bit " + std::to_string(s.highBit) +
                   " do not fit Bits Allocated " + std::to_string(s.bitsAllocated) +
                   " (the values must be the low bits: High Bit = Bits Stored - 1)");
  }
  if (s.pixelRepresentation != 0 && s.pixelRepresentation != 1) {
    fail(path, "Pixel Representation (0028,0103) is " + std::to_string(s.pixelRepresentation) + ", not 0 or 1");
  }
  // What the pixels need against what the file holds, before anything is allocated for them
  // (a folder of small files each claiming 16384² pixels must not allocate gigabytes).
  s.pixelBytes = walker.pixelBytes();
  const std::uint64_t needed = std::uint64_t(s.rows) * std::uint64_t(s.columns) * std::uint64_t(s.bitsAllocated / 8);
  if (s.pixelBytes == 0) {
    why = "holds no Pixel Data (7FE0,0010)";
    return false;
  }
  if (!walker.encapsulated() && s.pixelBytes < needed) {
    fail(path, "truncated: its Pixel Data holds " + std::to_string(s.pixelBytes) + " bytes, " +
                   std::to_string(s.columns) + "x" + std::to_string(s.rows) + " " + std::to_string(s.bitsAllocated) +
                   "-bit pixels need " + std::to_string(needed));
  }
  if (walker.encapsulated() && needed > s.pixelBytes * kMaxDecodeRatio + (1u << 20)) {
    fail(path, "its compressed Pixel Data (" + std::to_string(s.pixelBytes) + " bytes) cannot hold " +
                   std::to_string(needed) + " bytes of pixels; the header's sizes are wrong");
  }
  if (s.frames != 1) {
    fail(path, "is a multi-frame image (Number of Frames " + excerpt(text(ds, 0x0028, 0x0008)) +
                   ", an enhanced CT/MR or ultrasound file); series of single-frame slices are supported (convert "
                   "it, e.g. with dcm2niix, to NIfTI)");
  }
  return true;
}

std::string seriesLabel(const Slice& s) {
  std::string label = s.modality.empty() ? "" : s.modality;
  if (!s.seriesDescription.empty()) label += (label.empty() ? "" : " ") + ("\"" + s.seriesDescription + "\"");
  return label;
}

// Every DICOM image of a folder, grouped by series (in the order of their first file).
struct Folder {
  std::string path;
  std::vector<std::vector<Slice>> series;
  std::size_t skipped = 0;
  std::string firstSkipped;  // "NAME: why", for the message when nothing is found
};

Folder scanFolder(const std::string& folder, const VolumeLoadOptions& options) {
  Folder out;
  out.path = folder;
  std::map<std::string, std::size_t> index;
  const std::vector<std::string> files = filesInFolder(folder, kMaxFolderFiles);
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (options.cancel != nullptr && options.cancel->load()) fail(folder, "loading cancelled");
    Slice s;
    std::string why;
    bool image = false;
    try {
      image = readSliceHeader(files[i], s, why);
    } catch (const VolumeError& e) {
      // One broken file does not hide the rest of the folder; it is named if the series then
      // lacks it (missing slices) or nothing else is found.
      why = std::string(e.what()).substr(std::min(files[i].size() + 2, std::strlen(e.what())));
    }
    if (!image) {
      if (out.skipped++ == 0) out.firstSkipped = fileName(files[i]) + ": " + why;
      continue;
    }
    auto [it, fresh] = index.emplace(s.seriesUid, out.series.size());
    if (fresh) out.series.emplace_back();
    out.series[it->second].push_back(std::move(s));
    // The headers are a small part of the work; the slices' pixels the rest.
    if (options.progress) options.progress(0.1f * float(i + 1) / float(files.size()));
  }
  if (out.series.empty()) {
    fail(folder, "holds no readable DICOM image (" + std::to_string(files.size()) + " files" +
                     (out.firstSkipped.empty() ? std::string(")") : ", e.g. " + out.firstSkipped + ")"));
  }
  return out;
}

std::string seriesList(const Folder& folder) {
  std::string list;
  for (const auto& series : folder.series) {
    const Slice& s = series.front();
    // One line for the terminal (messages escape newlines): "UID (CT "desc", 40 slices of 512x512)".
    list += std::string(list.empty() ? " " : "; ") +
            (s.seriesUid.empty() ? std::string("(no Series Instance UID)") : printable(s.seriesUid)) + " (" +
            seriesLabel(s) + (seriesLabel(s).empty() ? "" : ", ") + std::to_string(series.size()) +
            (series.size() == 1 ? " slice of " : " slices of ") + std::to_string(s.columns) + "x" +
            std::to_string(s.rows) + ")";
  }
  return list;
}

// The series to load: the one the hints name, the one of the file named, or the only one.
std::vector<Slice> chooseSeries(Folder& folder, const std::string& named, const VolumeLayoutHints& hints,
                                const std::string& path) {
  if (hints.series) {
    for (auto& series : folder.series) {
      if (series.front().seriesUid == *hints.series) return series;
    }
    fail(path, "holds no DICOM series " + excerpt(*hints.series, 80) + "; it holds" + seriesList(folder));
  }
  if (!named.empty()) {
    for (auto& series : folder.series) {
      for (const Slice& s : series) {
        if (s.path == named) return series;
      }
    }
    fail(path, "is no DICOM image (" + folder.firstSkipped + ")");
  }
  if (folder.series.size() > 1) {
    fail(path, "holds " + std::to_string(folder.series.size()) +
                   " DICOM series; pick one with --series UID (volume.series in a scene):" + seriesList(folder));
  }
  return folder.series.front();
}

std::string positionText(const glm::dvec3& p) { return number(p.x) + "," + number(p.y) + "," + number(p.z); }

// Sorted slices and the geometry they give.
struct Geometry {
  glm::vec3 spacing{1.0f};
  VolumeOrientation orientation;
};

Geometry orderSlices(std::vector<Slice>& slices, const std::string& path) {
  const Slice& first = slices.front();
  for (const Slice& s : slices) {
    const auto differs = [&](const std::string& what) {
      fail(path, "the series mixes images: " + fileName(s.path) + " has " + what + " than " + fileName(first.path) +
                     " (a localizer or another acquisition in the series?); move the odd files out");
    };
    if (s.rows != first.rows || s.columns != first.columns) differs("another image size");
    if (s.bitsAllocated != first.bitsAllocated || s.bitsStored != first.bitsStored ||
        s.pixelRepresentation != first.pixelRepresentation)
      differs("another pixel type");
    if (s.hasOrientation != first.hasOrientation || glm::length(s.row - first.row) > 1e-4 ||
        glm::length(s.column - first.column) > 1e-4)
      differs("another orientation");
    if (glm::length(s.pixelSpacing - first.pixelSpacing) > 1e-4 * glm::length(first.pixelSpacing))
      differs("another pixel spacing");
  }
  Geometry g;
  g.spacing = glm::vec3(float(first.pixelSpacing.x), float(first.pixelSpacing.y),
                        float(first.sliceThickness > 0.0 ? first.sliceThickness : 1.0));
  if (slices.size() == 1) {
    if (first.hasPosition && first.hasOrientation) {
      g.orientation.known = true;
      g.orientation.space = "RAS";
      g.orientation.source = "dicom";
      const glm::dvec3 n = cross(first.row, first.column);
      const glm::dvec3 lpsToRas(-1.0, -1.0, 1.0);
      g.orientation.axes =
          glm::mat3(glm::vec3(first.row * lpsToRas), glm::vec3(first.column * lpsToRas), glm::vec3(n * lpsToRas));
      g.orientation.origin = glm::vec3(first.position * lpsToRas);
    }
    return g;
  }
  for (const Slice& s : slices) {
    if (!s.hasPosition || !s.hasOrientation) {
      fail(path, fileName(s.path) +
                     " has no Image Position / Orientation (Patient) (0020,0032 / 0020,0037): the slices of the "
                     "series cannot be placed in order");
    }
  }
  const glm::dvec3 normal = cross(first.row, first.column);
  for (Slice& s : slices) s.along = glm::dot(s.position, normal);
  std::stable_sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.along < b.along; });

  std::vector<double> steps;
  for (std::size_t i = 1; i < slices.size(); ++i) {
    const double step = slices[i].along - slices[i - 1].along;
    const double pixel = std::min(first.pixelSpacing.x, first.pixelSpacing.y);
    if (step < 1e-3 * pixel) {
      fail(path, fileName(slices[i - 1].path) + " and " + fileName(slices[i].path) + " lie at the same position (" +
                     positionText(slices[i].position) +
                     "): the series holds several images per position (echoes, phases or a repeated "
                     "acquisition); keep one set in the folder");
    }
    steps.push_back(step);
  }
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
  const double usual = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (steps[i] > 1.5 * usual) {
      const double missing = std::round(steps[i] / usual) - 1.0;
      fail(path, "missing slices: " + number(steps[i]) + " mm between " + fileName(slices[i].path) + " and " +
                     fileName(slices[i + 1].path) + " where the other slices are " + number(usual) +
                     " mm apart (about " + number(missing) + " missing); the volume would be distorted");
    }
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (std::abs(steps[i] - usual) > 0.01 * usual) {
      fail(path, "irregular slice spacing: " + number(steps[i]) + " mm between " + fileName(slices[i].path) + " and " +
                     fileName(slices[i + 1].path) + ", " + number(usual) +
                     " mm elsewhere; a volume needs evenly spaced slices");
    }
  }
  // Positions that drift sideways through the stack: the slices were acquired with the gantry
  // tilted and the grid is sheared. Refused once the drift reaches half a pixel.
  const glm::dvec3 span = slices.back().position - slices.front().position;
  const glm::dvec3 sideways = span - glm::dot(span, normal) * normal;
  if (glm::length(sideways) >= 0.5 * std::min(first.pixelSpacing.x, first.pixelSpacing.y)) {
    const double degrees = std::atan2(glm::length(sideways), glm::dot(span, normal)) * 180.0 / M_PI;
    fail(path, "gantry tilt: the slice positions drift " + number(glm::length(sideways)) +
                   " mm sideways over the stack (" + number(degrees) + " degrees" +
                   (first.tilt != 0.0 ? ", Gantry/Detector Tilt " + number(first.tilt) : std::string()) +
                   "), so the voxels are sheared; resample the series first (e.g. 3D Slicer's "
                   "acquisition-geometry regularisation, or dcm2niix)");
  }
  g.spacing.z = float((slices.back().along - slices.front().along) / double(slices.size() - 1));
  g.orientation.known = true;
  g.orientation.space = "RAS";
  g.orientation.source = "dicom";
  const glm::dvec3 lpsToRas(-1.0, -1.0, 1.0);
  g.orientation.axes =
      glm::mat3(glm::vec3(first.row * lpsToRas), glm::vec3(first.column * lpsToRas), glm::vec3(normal * lpsToRas));
  g.orientation.origin = glm::vec3(slices.front().position * lpsToRas);
  return g;
}

// The stored range of one slice's values (from Bits Stored and Pixel Representation).
glm::dvec2 storedRange(const Slice& s) {
  if (s.pixelRepresentation == 1) return {-std::ldexp(1.0, s.bitsStored - 1), std::ldexp(1.0, s.bitsStored - 1) - 1.0};
  return {0.0, std::ldexp(1.0, s.bitsStored) - 1.0};
}

DType storedType(const std::vector<Slice>& slices) {
  bool identity = true, integral = true;
  double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
  for (const Slice& s : slices) {
    identity = identity && s.slope == 1.0 && s.intercept == 0.0;
    integral = integral && s.slope == 1.0 && s.intercept == std::floor(s.intercept);
    const glm::dvec2 r = storedRange(s);
    lo = std::min(lo, std::min(s.slope * r.x, s.slope * r.y) + s.intercept);
    hi = std::max(hi, std::max(s.slope * r.x, s.slope * r.y) + s.intercept);
  }
  const Slice& s = slices.front();
  if (identity && s.bitsAllocated == 8 && s.pixelRepresentation == 0) return DType::UInt8;
  if (integral && lo >= -32768.0 && hi <= 32767.0) return DType::Int16;
  if (identity && s.bitsAllocated == 16 && s.pixelRepresentation == 0) return DType::UInt16;
  return DType::Float32;
}

std::string typeText(const Slice& s) {
  std::string t = std::string(s.pixelRepresentation == 1 ? "int" : "uint") + std::to_string(s.bitsAllocated);
  if (s.bitsStored != s.bitsAllocated) t += ", " + std::to_string(s.bitsStored) + " bits stored";
  return t;
}

// Decodes one slice's pixels (GDCM) into `out` (rows·columns values of `type`), the rescale applied.
void decodeCompressed(DicomBytes& file, const Slice& expected, std::size_t needed, std::vector<char>& buffer);
void convertPixels(const Slice& expected, DType type, const std::vector<char>& buffer, std::byte* out);

void readSlicePixels(const Slice& expected, DType type, std::byte* out) {
  const std::string& path = expected.path;
  // The file may have changed since it was scanned: its header is read again.
  Slice now;
  std::string why;
  if (!readSliceHeader(path, now, why) || now.rows != expected.rows || now.columns != expected.columns ||
      now.bitsAllocated != expected.bitsAllocated || now.bitsStored != expected.bitsStored ||
      now.pixelRepresentation != expected.pixelRepresentation) {
    fail(path, "changed while the series was being loaded; load it again once it is complete");
  }
  const std::size_t pixels = std::size_t(expected.rows) * std::size_t(expected.columns);
  const std::size_t width = std::size_t(expected.bitsAllocated / 8);
  const std::size_t needed = pixels * width;
  DicomBytes file(readWholeFile(path, path, kMaxDicomFileBytes));
  ElementWalker walker(file.bytes, path);
  walker.walk();
  std::vector<char> buffer(needed);
  if (!walker.encapsulated()) {
    // Uncompressed (little endian, checked by the walk): the bytes as they are. GDCM's
    // ImageReader is kept for compressed data only: it derives rescale, spacing and more from the
    // header by rules of its own, and asserts (aborts) on values it does not expect (fuzz_dicom).
    if (walker.pixelBytes() < needed) {
      fail(path, "truncated: its Pixel Data holds " + std::to_string(walker.pixelBytes()) + " bytes, " +
                     std::to_string(expected.columns) + "x" + std::to_string(expected.rows) + " " + typeText(expected) +
                     " needs " + std::to_string(needed));
    }
    std::memcpy(buffer.data(), file.bytes.data() + walker.pixelOffset(), needed);
  } else {
    walker.checkRle(expected.bitsAllocated / 8);
    decodeCompressed(file, expected, needed, buffer);
  }
  convertPixels(expected, type, buffer, out);
}

// A compressed slice's pixels through GDCM's codecs.
void decodeCompressed(DicomBytes& file, const Slice& expected, std::size_t needed, std::vector<char>& buffer) {
  const std::string& path = expected.path;
  gdcm::ImageReader reader;
  reader.SetStream(file.stream);
  bool ok = false;
  try {
    ok = reader.Read();
  } catch (...) {
    ok = false;
  }
  if (!ok) fail(path, "GDCM cannot read its image");
  const gdcm::Image& image = reader.GetImage();
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  const gdcm::Tag pixelTag(0x7fe0, 0x0010);
  if (!ds.FindDataElement(pixelTag)) fail(path, "has no Pixel Data (7FE0,0010)");
  const gdcm::DataElement& pixelData = ds.GetDataElement(pixelTag);
  if (const gdcm::ByteValue* raw = pixelData.GetByteValue(); raw != nullptr) {
    if (raw->GetLength() < needed) {
      fail(path, "truncated: its Pixel Data holds " + std::to_string(raw->GetLength()) + " bytes, " +
                     std::to_string(expected.columns) + "x" + std::to_string(expected.rows) + " " + typeText(expected) +
                     " needs " + std::to_string(needed));
    }
  } else if (const gdcm::SequenceOfFragments* fragments = pixelData.GetSequenceOfFragments(); fragments != nullptr) {
    const std::uint64_t encoded = fragments->ComputeByteLength();
    if (needed > encoded * kMaxDecodeRatio + (1u << 20)) {
      fail(path, "its compressed Pixel Data (" + std::to_string(encoded) + " bytes) cannot hold " +
                     std::to_string(needed) + " bytes of pixels; the header's sizes are wrong");
    }
  } else {
    fail(path, "has an empty Pixel Data (7FE0,0010)");
  }
  if (image.GetBufferLength() != needed) {
    fail(path, "GDCM decodes " + std::to_string(image.GetBufferLength()) + " bytes of pixels where " +
                   std::to_string(expected.columns) + "x" + std::to_string(expected.rows) + " " + typeText(expected) +
                   " is " + std::to_string(needed));
  }
  bool decoded = false;
  try {
    decoded = image.GetBuffer(buffer.data());
  } catch (...) {
    decoded = false;
  }
  if (!decoded) fail(path, "GDCM cannot decode its pixel data (corrupt or an unsupported compression)");
}

// One slice's stored values (the low Bits Stored bits) into the volume's type, rescaled.
void convertPixels(const Slice& expected, DType type, const std::vector<char>& buffer, std::byte* out) {
  const std::size_t pixels = std::size_t(expected.rows) * std::size_t(expected.columns);
  const std::size_t width = std::size_t(expected.bitsAllocated / 8);

  // The values are the low Bits Stored bits (two's complement when signed): the bits above may
  // hold overlays or garbage.
  const int bits = expected.bitsStored;
  const bool isSigned = expected.pixelRepresentation == 1;
  const std::uint64_t mask = bits >= 64 ? ~0ull : ((1ull << bits) - 1ull);
  const double slope = expected.slope, intercept = expected.intercept;
  for (std::size_t i = 0; i < pixels; ++i) {
    std::uint64_t u = 0;
    const auto* p = reinterpret_cast<const unsigned char*>(buffer.data() + i * width);
    for (std::size_t b = 0; b < width; ++b) u |= std::uint64_t(p[b]) << (8 * b);
    u &= mask;
    std::int64_t v = std::int64_t(u);
    if (isSigned && (u >> (bits - 1)) != 0) v -= std::int64_t(1ull << bits);
    const double physical = slope * double(v) + intercept;
    switch (type) {
      case DType::UInt8: reinterpret_cast<std::uint8_t*>(out)[i] = std::uint8_t(v); break;
      case DType::UInt16: reinterpret_cast<std::uint16_t*>(out)[i] = std::uint16_t(v); break;
      case DType::Int16: reinterpret_cast<std::int16_t*>(out)[i] = std::int16_t(physical); break;
      case DType::Float32: reinterpret_cast<float*>(out)[i] = float(physical); break;
    }
  }
}

// The folder and the file the user named (a file: its folder, and it picks the series).
void splitPath(const std::string& path, std::string& folder, std::string& named) {
  if (isFolder(path)) {
    folder = path;
    named.clear();
    return;
  }
  checkReadableFile(path, path);
  named = path;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  folder = parent.empty() ? std::string(".") : parent.string();
}

}  // namespace

bool isDicomFile(const std::string& path) {
  const std::string name = lower(path);
  if (name.ends_with(".dcm") || name.ends_with(".dicom") || name.ends_with(".ima")) return true;
  try {
    InputFile file(path, path);
    char magic[132];
    return file.read(magic, sizeof magic) == sizeof magic && std::memcmp(magic + 128, "DICM", 4) == 0;
  } catch (const VolumeError&) {
    return false;
  }
}

// A file named must itself be a DICOM image (before its folder is scanned).
void checkNamedFile(const std::string& named) {
  if (named.empty()) return;
  Slice s;
  std::string why;
  if (!readSliceHeader(named, s, why)) fail(named, "is no DICOM image (" + why + ")");
}

Volume loadDicom(const std::string& path, const VolumeLoadOptions& options) {
  std::string folderPath, named;
  splitPath(path, folderPath, named);
  checkNamedFile(named);
  Folder folder = scanFolder(folderPath, options);
  std::vector<Slice> slices = chooseSeries(folder, named, options.hints, path);
  if (options.hints.frame && *options.hints.frame != 0) {
    fail(path, "volume " + std::to_string(*options.hints.frame) +
                   " is out of range: a DICOM series holds only volume 0 (it is 3-D)");
  }
  Geometry geometry;
  try {
    geometry = orderSlices(slices, path);
  } catch (const VolumeError& e) {
    if (folder.skipped == 0) throw;
    throw VolumeError(std::string(e.what()) + " (" + std::to_string(folder.skipped) +
                      " files of the folder were skipped, e.g. " + folder.firstSkipped + ")");
  }
  const Slice& first = slices.front();
  const glm::ivec3 dims(first.columns, first.rows, int(slices.size()));
  {
    // The header is the authority on the layout, as for NRRD and NIfTI.
    DataLayout layout;
    layout.dims = dims;
    layout.type = first.pixelRepresentation == 1 ? (first.bitsAllocated == 8    ? SourceType::Int8
                                                    : first.bitsAllocated == 16 ? SourceType::Int16
                                                                                : SourceType::Int32)
                                                 : (first.bitsAllocated == 8    ? SourceType::UInt8
                                                    : first.bitsAllocated == 16 ? SourceType::UInt16
                                                                                : SourceType::UInt32);
    VolumeLayoutHints checked = options.hints;
    checked.spacing.reset();
    checked.valueRange.reset();
    applyHeaderHints(layout, checked, path);
  }
  const DType type = storedType(slices);
  Volume volume;
  try {
    volume = Volume(dims, type, geometry.spacing);
  } catch (const VolumeError& e) {
    fail(path, e.what());
  }
  const std::size_t sliceBytes = std::size_t(dims.x) * std::size_t(dims.y) * bytesPerVoxel(type);
  for (std::size_t z = 0; z < slices.size(); ++z) {
    if (options.cancel != nullptr && options.cancel->load()) fail(path, "loading cancelled");
    readSlicePixels(slices[z], type, volume.data() + z * sliceBytes);
    if (options.progress) options.progress(0.1f + 0.9f * float(z + 1) / float(slices.size()));
  }
  finishVolume(volume, options.hints, path);
  volume.orientation = geometry.orientation;
  return volume;
}

VolumeFileInfo inspectDicom(const std::string& path, const VolumeLoadOptions& options) {
  std::string folderPath, named;
  splitPath(path, folderPath, named);
  checkNamedFile(named);
  Folder folder = scanFolder(folderPath, options);
  VolumeFileInfo info;
  info.format = "DICOM";
  for (const auto& series : folder.series) {
    const Slice& s = series.front();
    info.series.push_back(
        {printable(s.seriesUid), s.seriesDescription, s.modality, int(series.size()), glm::ivec2(s.columns, s.rows)});
  }
  if (folder.series.size() > 1 && named.empty() && !options.hints.series) return info;  // the caller picks
  std::vector<Slice> slices = chooseSeries(folder, named, options.hints, path);
  for (std::size_t i = 0; i < folder.series.size(); ++i) {
    if (folder.series[i].front().seriesUid == slices.front().seriesUid) info.chosenSeries = int(i);
  }
  const Geometry geometry = orderSlices(slices, path);
  const Slice& first = slices.front();
  info.dims = glm::ivec3(first.columns, first.rows, int(slices.size()));
  info.type = typeText(first);
  const DType stored = storedType(slices);
  if (first.slope != 1.0 || first.intercept != 0.0) {
    info.type += ", rescaled " + number(first.slope) + "*v" + (first.intercept < 0 ? " - " : " + ") +
                 number(std::abs(first.intercept)) + " (loads as " + toString(stored) + ")";
  }
  info.spacing = geometry.spacing;
  info.orientation = geometry.orientation;
  info.description = seriesLabel(first);
  return info;
}

}  // namespace vvrt::io
