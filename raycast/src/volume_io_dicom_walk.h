// The DICOM loader's own bounded reading of a file's element structure (PS3.5 §7), so that no
// library parses a file's header: GDCM asserted (aborting vvrt) on one malformed header after
// another under fuzz_dicom, and allocated what any length claimed. The walk checks every length
// against the file, records the few elements the loader reads (and the functional groups of
// multi-frame files that hold them), and where the pixel data lies: uncompressed bytes, or the
// fragments of encapsulated data, whose codestream headers it checks against the image before a
// codec sees them (volume_io_dicom.cpp hands only those fragments to GDCM's codecs).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vvrt::io::dicom {

using Tag = std::uint32_t;
constexpr Tag tag(std::uint16_t group, std::uint16_t element) { return (Tag(group) << 16) | element; }

struct WalkedElement;

// A data set (the file's, or an item of a sequence): the recorded elements in file order.
struct WalkedItem {
  std::vector<WalkedElement> elements;
  const WalkedElement* find(Tag t) const;
};

struct WalkedElement {
  Tag tag = 0;
  std::array<char, 2> vr{' ', ' '};  // as written (explicit VR), blank under implicit VR
  std::size_t offset = 0;            // where the value starts in the file
  std::uint64_t length = 0;          // the value's length (defined lengths only: see below)
  std::vector<WalkedItem> items;     // a recorded sequence's items
};

// A fragment of encapsulated pixel data: where its bytes lie.
struct Fragment {
  std::size_t offset = 0;
  std::size_t length = 0;
};

class ElementWalk {
 public:
  // Walks `bytes` (a whole file; kept by reference). Throws VolumeError naming `path` for any
  // length beyond the file, a cut-off header, a VR DICOM does not define, an undefined length
  // where DICOM allows none, nesting deeper than 16 sequences, the big-endian and deflated
  // transfer syntaxes.
  ElementWalk(const std::string& bytes, const std::string& path);

  const std::string& bytes() const { return b_; }
  const std::string& transferSyntax() const { return syntax_; }
  bool hasPreamble() const { return preamble_; }
  const WalkedItem& dataset() const { return top_; }

  // A recorded element's value as text (DICOM's trailing and leading space/NUL padding removed);
  // empty when absent.
  std::string text(const WalkedElement* e) const;
  std::string text(Tag t) const { return text(top_.find(t)); }
  // A recorded US element (little endian).
  std::optional<int> unsignedShort(Tag t) const;

  // The top-level Pixel Data: absent (bytes 0), native (pixelOffset, pixelBytes) or
  // encapsulated (the fragments after the basic offset table).
  std::uint64_t pixelBytes() const { return pixelBytes_; }
  std::size_t pixelOffset() const { return pixelOffset_; }
  bool encapsulated() const { return encapsulated_; }
  const std::vector<Fragment>& fragments() const { return fragments_; }

  // Checks the encapsulated fragments against the image before a codec decodes them: the frames
  // map to fragments (one each, or all to a single frame), and each frame's codestream header
  // (RLE segment table, JPEG / JPEG-LS start of frame, JPEG 2000 SIZ) describes `columns` x
  // `rows` with one component of at most `bitsAllocated` bits. Returns each frame's fragments.
  std::vector<std::vector<Fragment>> checkFrames(int frames, int columns, int rows, int bitsAllocated) const;

 private:
  std::uint16_t u16(std::size_t at) const;
  std::uint32_t u32(std::size_t at) const;
  std::uint64_t header(std::size_t& pos, bool explicitVr) const;
  void need(std::size_t pos, std::uint64_t length, std::size_t elementStart) const;
  [[noreturn]] void cutOff(std::size_t pos) const;
  std::size_t walkDataset(std::size_t pos, std::size_t end, int depth, WalkedItem* record);
  std::size_t walkSequence(std::size_t pos, std::size_t end, int depth, WalkedElement* record, bool pixels);
  void imagePixelVr(std::uint16_t element, char vr0, char vr1, std::size_t start) const;
  void checkRle(const Fragment& f, int bytesPerSample, int frame) const;
  void checkJpeg(const Fragment& f, int columns, int rows, int bits, int frame, bool jpegLs) const;
  void checkJpeg2000(const Fragment& f, int columns, int rows, int bits, int frame) const;

  const std::string& b_;
  const std::string& path_;
  bool explicit_ = true;
  bool preamble_ = false;
  std::string syntax_;
  WalkedItem top_;
  std::size_t recorded_ = 0;
  std::uint64_t pixelBytes_ = 0;
  std::size_t pixelOffset_ = 0;
  bool encapsulated_ = false;
  std::vector<Fragment> fragments_;
};

}  // namespace vvrt::io::dicom
