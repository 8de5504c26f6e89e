// The DICOM element walk (volume_io_dicom_walk.h). Part 5 §7: the meta group in explicit VR little
// endian, the data set as its transfer syntax says; sequences and encapsulated pixel data of
// undefined length item by item. Every refusal here was once a GDCM assert, hang or allocation
// that fuzz_dicom found (tests/fuzz/CMakeLists.txt), or is what DICOM itself forbids.
#include "volume_io_dicom_walk.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <string_view>

#include "volume_io_common.h"

namespace vvrt::io::dicom {

namespace {

constexpr std::uint64_t kUndefined = 0xffffffffu;
constexpr int kMaxDepth = 16;
// Recorded elements and items, and fragments: a real file has a few per frame (at most 65536
// frames); a file of millions of tiny items must not cost gigabytes of bookkeeping.
constexpr std::size_t kMaxRecorded = 1u << 20;
constexpr std::size_t kMaxFragments = 1u << 20;

// The elements the loader reads, at the top level or inside the functional groups.
bool isRecorded(Tag t) {
  static const Tag kTags[] = {tag(0x0008, 0x0060), tag(0x0008, 0x103e), tag(0x0018, 0x0050), tag(0x0018, 0x0088),
                              tag(0x0018, 0x1120), tag(0x0020, 0x000e), tag(0x0020, 0x0013), tag(0x0020, 0x0032),
                              tag(0x0020, 0x0037), tag(0x0028, 0x0002), tag(0x0028, 0x0004), tag(0x0028, 0x0008),
                              tag(0x0028, 0x0009), tag(0x0028, 0x0010), tag(0x0028, 0x0011), tag(0x0028, 0x0030),
                              tag(0x0028, 0x0100), tag(0x0028, 0x0101), tag(0x0028, 0x0102), tag(0x0028, 0x0103),
                              tag(0x0028, 0x1052), tag(0x0028, 0x1053)};
  return std::find(std::begin(kTags), std::end(kTags), t) != std::end(kTags);
}

// The sequences whose items are walked for those elements: the shared and per-frame functional
// groups of enhanced multi-frame images and the macros inside them that hold position,
// orientation, pixel measures and the rescale.
bool isRecordedSequence(Tag t) {
  static const Tag kTags[] = {tag(0x5200, 0x9229), tag(0x5200, 0x9230), tag(0x0020, 0x9113),
                              tag(0x0020, 0x9116), tag(0x0028, 0x9110), tag(0x0028, 0x9145)};
  return std::find(std::begin(kTags), std::end(kTags), t) != std::end(kTags);
}

std::string hex4(std::uint16_t v) {
  char text[8];
  std::snprintf(text, sizeof text, "%04X", v);
  return text;
}

std::string tagText(std::uint16_t group, std::uint16_t element) {
  char text[16];
  std::snprintf(text, sizeof text, "(%04X,%04X)", group, element);
  return text;
}

bool isVr(const char* vr, const char* const* begin, const char* const* end) {
  return std::any_of(begin, end, [&](const char* v) { return v[0] == vr[0] && v[1] == vr[1]; });
}

}  // namespace

const WalkedElement* WalkedItem::find(Tag t) const {
  for (const WalkedElement& e : elements) {
    if (e.tag == t) return &e;
  }
  return nullptr;
}

std::uint16_t ElementWalk::u16(std::size_t at) const {
  return std::uint16_t(static_cast<unsigned char>(b_[at]) | (static_cast<unsigned char>(b_[at + 1]) << 8));
}
std::uint32_t ElementWalk::u32(std::size_t at) const {
  return std::uint32_t(u16(at)) | (std::uint32_t(u16(at + 2)) << 16);
}

ElementWalk::ElementWalk(const std::string& bytes, const std::string& path) : b_(bytes), path_(path) {
  std::size_t pos = 0;
  if (b_.size() >= 132 && std::memcmp(b_.data() + 128, "DICM", 4) == 0) {
    pos = 132;
    preamble_ = true;
  }
  // The meta group (0002,xxxx): explicit VR little endian.
  std::string syntax;
  while (pos + 8 <= b_.size() && u16(pos) == 0x0002) {
    const std::size_t start = pos;
    const std::uint16_t element = u16(pos + 2);
    const std::uint64_t length = header(pos, true);
    if (length == kUndefined) fail(path_, "a meta header element has an undefined length");
    need(pos, length, start);
    if (element == 0x0010) syntax = std::string(b_.data() + pos, std::size_t(length));
    pos += std::size_t(length);
  }
  // A few bytes that cannot be an element: cut off (GDCM asserted on such a meta header).
  if (pos < b_.size() && pos + 8 > b_.size()) cutOff(pos);
  if (pos > 0 && pos >= b_.size())
    fail(path_, std::string("holds no data set: the file ends after its ") + (pos > 132 ? "meta header" : "preamble"));
  while (!syntax.empty() && (syntax.back() == '\0' || syntax.back() == ' ')) syntax.pop_back();
  syntax_ = syntax;
  bool explicitVr = true;
  if (syntax == "1.2.840.10008.1.2") {
    explicitVr = false;
  } else if (syntax == "1.2.840.10008.1.2.1.99") {
    fail(path_, "uses the Deflated Explicit VR Little Endian transfer syntax, which is not supported");
  } else if (syntax == "1.2.840.10008.1.2.2") {
    fail(path_,
         "uses the retired Explicit VR Big Endian transfer syntax, which is not supported (convert it, "
         "e.g. gdcmconv --raw)");
  } else if (syntax.empty() && pos + 6 <= b_.size()) {
    // No meta header: guess from whether a VR follows the first tag, as GDCM and pydicom do.
    explicitVr =
        std::isupper(static_cast<unsigned char>(b_[pos + 4])) && std::isupper(static_cast<unsigned char>(b_[pos + 5]));
  }
  explicit_ = explicitVr;
  walkDataset(pos, b_.size(), 0, &top_);
}

void ElementWalk::need(std::size_t pos, std::uint64_t length, std::size_t elementStart) const {
  if (length > b_.size() - pos) {
    fail(path_, "truncated or corrupt: element " + tagText(u16(elementStart), u16(elementStart + 2)) + " claims " +
                    std::to_string(length) + " bytes at byte " + std::to_string(pos) + ", the file has " +
                    std::to_string(b_.size() - pos) + " left");
  }
}

void ElementWalk::cutOff(std::size_t pos) const {
  fail(path_, "truncated: the file ends " + std::to_string(b_.size() - pos) + " bytes into an element header at byte " +
                  std::to_string(pos));
}

// Reads an element header at pos (advanced past it); returns its value length.
std::uint64_t ElementWalk::header(std::size_t& pos, bool explicitVr) const {
  if (pos + 8 > b_.size()) fail(path_, "truncated: an element header is cut off at byte " + std::to_string(pos));
  const std::uint16_t group = u16(pos);
  if (group == 0xfffe || !explicitVr) {  // items and delimiters have no VR
    const std::uint32_t length = u32(pos + 4);
    pos += 8;
    return length;
  }
  const char vr[2] = {b_[pos + 4], b_[pos + 5]};
  // A VR that is none of Part 5's: GDCM gave up on the declared transfer syntax and parsed the
  // file again under others, where any four bytes became a 4 GiB length (8 s, gigabytes).
  static const char* const kAll[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FD", "FL", "IS", "LO", "LT",
                                     "OB", "OD", "OF", "OL", "OV", "OW", "PN", "SH", "SL", "SQ", "SS", "ST",
                                     "SV", "TM", "UC", "UI", "UL", "UN", "UR", "US", "UT", "UV"};
  if (!isVr(vr, std::begin(kAll), std::end(kAll))) {
    fail(path_, "corrupt: element " + tagText(group, u16(pos + 2)) + " at byte " + std::to_string(pos) +
                    " has the VR " + excerpt(std::string_view(vr, 2)) + ", which DICOM does not define");
  }
  static const char* const kLong[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"};
  if (isVr(vr, std::begin(kLong), std::end(kLong))) {
    if (pos + 12 > b_.size()) fail(path_, "truncated: an element header is cut off at byte " + std::to_string(pos));
    const std::uint32_t length = u32(pos + 8);
    pos += 12;
    return length;
  }
  const std::uint16_t length = u16(pos + 6);
  pos += 8;
  return length;
}

// Elements from pos up to end (a data set or an item of defined length) or up to an item
// delimiter (returns the position after it). `record`: where the elements the loader reads go.
std::size_t ElementWalk::walkDataset(std::size_t pos, std::size_t end, int depth, WalkedItem* record) {
  if (depth > kMaxDepth) fail(path_, "nests sequences deeper than 16 levels");
  while (pos + 8 <= end) {
    const std::size_t start = pos;
    const std::uint16_t group = u16(pos), element = u16(pos + 2);
    const Tag t = tag(group, element);
    const char vr0 = explicit_ ? b_[pos + 4] : ' ', vr1 = explicit_ ? b_[pos + 5] : ' ';
    // UN of undefined length holds its items in implicit VR (Part 5 §6.2.2), whatever the
    // file's transfer syntax.
    const bool unknown = explicit_ && group != 0xfffe && vr0 == 'U' && vr1 == 'N';
    const std::uint64_t length = header(pos, explicit_);
    if (group == 0xfffe && element == 0xe00d) return pos;  // item delimiter
    if (group == 0xfffe)
      fail(path_,
           "corrupt: an item tag (FFFE," + hex4(element) + ") outside a sequence at byte " + std::to_string(start));
    const bool pixels = depth == 0 && t == tag(0x7fe0, 0x0010);
    if (explicit_ && depth == 0 && group == 0x0028) imagePixelVr(element, vr0, vr1, start);
    const bool sq = explicit_ ? (vr0 == 'S' && vr1 == 'Q') : (length == kUndefined || isRecordedSequence(t));
    if (length == kUndefined && explicit_) {
      // Part 5 §7.1.2: undefined length only for SQ, UN and encapsulated Pixel Data (OB/OW);
      // GDCM asserted on any other.
      const bool encapsulated = pixels && vr0 == 'O' && (vr1 == 'B' || vr1 == 'W');
      if (!sq && !unknown && !encapsulated) {
        fail(path_, "corrupt: element " + tagText(group, element) + " at byte " + std::to_string(start) + " (VR " +
                        excerpt(std::string_view(b_.data() + start + 4, 2)) +
                        ") has an undefined length, which DICOM allows only for SQ, UN and encapsulated Pixel Data");
      }
    }
    WalkedElement* mine = nullptr;
    if (record != nullptr && (isRecorded(t) || (sq && isRecordedSequence(t)))) {
      if (++recorded_ > kMaxRecorded) fail(path_, "holds more elements in its functional groups than any image has");
      record->elements.push_back(WalkedElement{t, {vr0, vr1}, pos, length == kUndefined ? 0 : length, {}});
      mine = &record->elements.back();
    }
    if (length != kUndefined) need(pos, length, start);
    if (length != kUndefined && pos + length > end)
      fail(path_, "corrupt: element " + tagText(group, element) + " at byte " + std::to_string(start) +
                      " runs past the end of the item that holds it");
    if (pixels) {
      if (length == kUndefined) {
        encapsulated_ = true;
        pos = walkSequence(pos, b_.size(), depth + 1, nullptr, true);
        pixelBytes_ = pos - start;
      } else {
        pixelBytes_ = length;
        pixelOffset_ = pos;
        pos += std::size_t(length);
      }
      continue;
    }
    if (length == kUndefined) {
      const bool wasExplicit = explicit_;
      if (unknown) explicit_ = false;
      pos = walkSequence(pos, b_.size(), depth + 1, sq ? mine : nullptr, false);
      explicit_ = wasExplicit;
      continue;
    }
    if (mine != nullptr && sq && isRecordedSequence(t)) {
      mine->length = 0;
      walkSequence(pos, pos + std::size_t(length), depth + 1, mine, false);
    }
    pos += std::size_t(length);
  }
  if (pos < end) cutOff(pos);
  return end;
}

// The items of a sequence (or the fragments of encapsulated pixel data) from pos: up to the
// sequence delimiter (undefined length: end is the file's end) or up to end (defined length).
std::size_t ElementWalk::walkSequence(std::size_t pos, std::size_t end, int depth, WalkedElement* record, bool pixels) {
  if (depth > kMaxDepth) fail(path_, "nests sequences deeper than 16 levels");
  bool offsetTable = pixels;  // the first item of encapsulated pixel data is the basic offset table
  while (pos + 8 <= end) {
    const std::size_t start = pos;
    const std::uint16_t group = u16(pos), element = u16(pos + 2);
    // Only items (FFFE,E000) and the delimiter (FFFE,E0DD): GDCM asserted on any other there.
    if (group != 0xfffe || (element != 0xe000 && element != 0xe0dd))
      fail(path_, "corrupt: a sequence holds something other than items at byte " + std::to_string(pos));
    const std::uint32_t length = u32(pos + 4);
    pos += 8;
    if (element == 0xe0dd) return pos;  // sequence delimiter
    if (pixels) {
      if (length == kUndefined)
        fail(path_, "corrupt: a fragment of the encapsulated Pixel Data at byte " + std::to_string(start) +
                        " has an undefined length");
      need(pos, length, start);
      if (!offsetTable) {
        if (fragments_.size() >= kMaxFragments) fail(path_, "splits its pixel data into more fragments than any image");
        fragments_.push_back(Fragment{pos, std::size_t(length)});
      }
      offsetTable = false;
      pos += length;
      continue;
    }
    WalkedItem* item = nullptr;
    if (record != nullptr) {
      if (++recorded_ > kMaxRecorded) fail(path_, "holds more items in its functional groups than any image has");
      record->items.emplace_back();
      item = &record->items.back();
    }
    if (length == kUndefined) {
      pos = walkDataset(pos, end, depth + 1, item);
      continue;
    }
    need(pos, length, start);
    if (pos + length > end)
      fail(path_, "corrupt: the item at byte " + std::to_string(start) + " runs past the end of its sequence");
    if (item != nullptr) walkDataset(pos, pos + length, depth + 1, item);
    pos += length;
  }
  // The file ends a few bytes into an item's header (GDCM asserted there).
  if (pos < end) cutOff(pos);
  return end;
}

// The Image Pixel module's elements, read as typed values: GDCM asserted when one had another VR
// than the dictionary's (a fuzzed Bits Stored); the loader would misread them too.
void ElementWalk::imagePixelVr(std::uint16_t element, char vr0, char vr1, std::size_t start) const {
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

std::string ElementWalk::text(const WalkedElement* e) const {
  if (e == nullptr || !e->items.empty() || e->length == 0) return {};
  std::string s(b_.data() + e->offset, std::size_t(e->length));
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  std::size_t start = 0;
  while (start < s.size() && s[start] == ' ') ++start;
  return s.substr(start);
}

std::optional<int> ElementWalk::unsignedShort(Tag t) const {
  const WalkedElement* e = top_.find(t);
  if (e == nullptr || e->length < 2) return std::nullopt;
  return int(u16(e->offset));
}

// RLE Lossless (PS3.5 Annex G): the frame's fragment starts with a 64-byte header naming one
// segment per byte of a sample, at offsets inside the fragment, in order. GDCM's decoder read
// past its buffers on headers that do not (a SEGV found by fuzz_dicom).
void ElementWalk::checkRle(const Fragment& f, int bytesPerSample, int frame) const {
  const std::string where = frame > 0 ? " (frame " + std::to_string(frame) + ")" : "";
  if (f.length < 64)
    fail(path_, "corrupt RLE pixel data" + where + ": the fragment is shorter than the 64-byte RLE header");
  const std::uint32_t segments = u32(f.offset);
  if (segments != std::uint32_t(bytesPerSample))
    fail(path_, "corrupt RLE pixel data" + where + ": " + std::to_string(segments) + " segments where " +
                    std::to_string(bytesPerSample) + "-byte samples need " + std::to_string(bytesPerSample));
  std::uint32_t previous = 0;
  for (std::uint32_t i = 0; i < segments; ++i) {
    const std::uint32_t offset = u32(f.offset + 4 + 4 * i);
    if ((i == 0 && offset != 64) || (i > 0 && offset <= previous) || offset >= f.length)
      fail(path_, "corrupt RLE pixel data" + where + ": segment " + std::to_string(i) + " starts at " +
                      std::to_string(offset) + ", outside its fragment of " + std::to_string(f.length) +
                      " bytes or out of order");
    previous = offset;
  }
}

// A JPEG (ITU T.81) or JPEG-LS (T.87) codestream: the markers up to its start of frame, which must
// describe the image the header does (a codec told one size and handed another wrote past its
// buffer or asserted).
void ElementWalk::checkJpeg(const Fragment& f, int columns, int rows, int bits, int frame, bool jpegLs) const {
  const std::string what = std::string(jpegLs ? "JPEG-LS" : "JPEG") + " pixel data" +
                           (frame > 0 ? " (frame " + std::to_string(frame) + ")" : "");
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(b_[f.offset + i]); };
  const auto be16 = [&](std::size_t i) { return std::size_t(byte(i)) << 8 | byte(i + 1); };
  if (f.length < 4 || byte(0) != 0xff || byte(1) != 0xd8)
    fail(path_, "corrupt " + what + ": the fragment does not start with a JPEG start of image");
  std::size_t p = 2;
  while (p + 4 <= f.length) {
    if (byte(p) != 0xff) fail(path_, "corrupt " + what + ": no marker at byte " + std::to_string(p) + " of its stream");
    const unsigned char m = byte(p + 1);
    if (m == 0xff) {  // fill byte
      ++p;
      continue;
    }
    if (m == 0x01 || (m >= 0xd0 && m <= 0xd8)) {  // markers without a segment
      p += 2;
      continue;
    }
    const std::size_t length = be16(p + 2);
    if (length < 2 || p + 2 + length > f.length)
      fail(path_, "corrupt " + what + ": a marker segment runs past the end of its fragment");
    const bool sof = jpegLs ? m == 0xf7 : (m >= 0xc0 && m <= 0xcf && m != 0xc4 && m != 0xc8 && m != 0xcc);
    if (sof) {
      if (length < 8) fail(path_, "corrupt " + what + ": its start of frame is too short");
      const int precision = byte(p + 4);
      const int height = int(be16(p + 5)), width = int(be16(p + 7)), components = byte(p + 9);
      if (width != columns || height != rows || components != 1 || precision < 2 || precision > bits ||
          (bits > 8 && precision <= 8)) {
        fail(path_, "its " + what + " holds a " + std::to_string(width) + "x" + std::to_string(height) + " image of " +
                        std::to_string(components) + " components at " + std::to_string(precision) +
                        " bits, where the header says " + std::to_string(columns) + "x" + std::to_string(rows) +
                        " grey values in " + std::to_string(bits) + " bits");
      }
      return;
    }
    if (m == 0xda || m == 0xd9) break;  // start of scan or end of image before any frame header
    p += 2 + length;
  }
  fail(path_, "corrupt " + what + ": no start of frame before its image data");
}

// A JPEG 2000 codestream (ITU T.800), raw or inside a JP2 file: its SIZ segment must describe the
// image the header does.
void ElementWalk::checkJpeg2000(const Fragment& f, int columns, int rows, int bits, int frame) const {
  const std::string what = "JPEG 2000 pixel data" + (frame > 0 ? " (frame " + std::to_string(frame) + ")" : "");
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(b_[f.offset + i]); };
  const auto be16 = [&](std::size_t i) { return std::uint32_t(byte(i)) << 8 | byte(i + 1); };
  const auto be32 = [&](std::size_t i) { return be16(i) << 16 | be16(i + 2); };
  std::size_t p = 0;
  if (f.length >= 12 && be32(0) == 12 && be32(4) == 0x6a502020) {
    // A JP2 file: boxes (length, type) up to the contiguous codestream box 'jp2c'.
    while (true) {
      if (p + 8 > f.length) fail(path_, "corrupt " + what + ": a JP2 file without a codestream box");
      std::uint64_t box = be32(p);
      const std::uint32_t type = be32(p + 4);
      std::size_t headerBytes = 8;
      if (box == 1) {
        if (p + 16 > f.length) fail(path_, "corrupt " + what + ": a JP2 box is cut off");
        box = std::uint64_t(be32(p + 8)) << 32 | be32(p + 12);
        headerBytes = 16;
      } else if (box == 0) {
        box = f.length - p;
      }
      if (box < headerBytes || box > f.length - p)
        fail(path_, "corrupt " + what + ": a JP2 box runs past its fragment");
      if (type == 0x6a703263) {  // 'jp2c'
        p += headerBytes;
        break;
      }
      p += std::size_t(box);
    }
  }
  if (p + 4 > f.length || be16(p) != 0xff4f || be16(p + 2) != 0xff51)
    fail(path_, "corrupt " + what + ": the codestream does not start with SOC and SIZ");
  p += 4;
  if (p + 41 > f.length) fail(path_, "corrupt " + what + ": its SIZ segment is cut off");
  const std::uint32_t xsiz = be32(p + 4), ysiz = be32(p + 8), x0 = be32(p + 12), y0 = be32(p + 16);
  const std::uint32_t xt = be32(p + 20), yt = be32(p + 24);
  const std::uint32_t components = be16(p + 36);
  const int precision = (byte(p + 38) & 0x7f) + 1;
  const std::int64_t width = std::int64_t(xsiz) - x0, height = std::int64_t(ysiz) - y0;
  if (width != columns || height != rows || components != 1 || precision > bits || (bits > 8 && precision <= 8) ||
      xt == 0 || yt == 0) {
    fail(path_, "its " + what + " holds a " + std::to_string(width) + "x" + std::to_string(height) + " image of " +
                    std::to_string(components) + " components at " + std::to_string(precision) +
                    " bits, where the header says " + std::to_string(columns) + "x" + std::to_string(rows) +
                    " grey values in " + std::to_string(bits) + " bits");
  }
}

std::vector<std::vector<Fragment>> ElementWalk::checkFrames(int frames, int columns, int rows,
                                                            int bitsAllocated) const {
  const std::string& ts = syntax_;
  enum class Codec { Rle, Jpeg, JpegLs, Jpeg2000 } codec;
  if (ts == "1.2.840.10008.1.2.5") codec = Codec::Rle;
  else if (ts == "1.2.840.10008.1.2.4.50" || ts == "1.2.840.10008.1.2.4.51" || ts == "1.2.840.10008.1.2.4.57" ||
           ts == "1.2.840.10008.1.2.4.70")
    codec = Codec::Jpeg;
  else if (ts == "1.2.840.10008.1.2.4.80" || ts == "1.2.840.10008.1.2.4.81") codec = Codec::JpegLs;
  else if (ts == "1.2.840.10008.1.2.4.90" || ts == "1.2.840.10008.1.2.4.91") codec = Codec::Jpeg2000;
  else
    fail(path_, "has compressed pixel data in the transfer syntax " + excerpt(ts, 64) +
                    ", which is not supported (RLE, JPEG baseline, extended and lossless, JPEG-LS and JPEG 2000 are)");
  if (fragments_.empty()) fail(path_, "its encapsulated Pixel Data holds no fragment");
  // GDCM's codecs write the precision of the stream: an 8-bit stream behind 16 allocated bits,
  // or any 32-bit one, would not fill the buffer the header implies (GDCM asserts on that).
  if (bitsAllocated != 8 && bitsAllocated != 16)
    fail(path_, "has compressed " + std::to_string(bitsAllocated) +
                    "-bit pixels; compressed pixels of 8 or 16 bits are supported");
  std::vector<std::vector<Fragment>> out;
  if (frames == 1) {
    out.push_back(fragments_);
  } else if (fragments_.size() == std::size_t(frames)) {
    for (const Fragment& f : fragments_) out.push_back({f});
  } else {
    fail(path_, "holds " + std::to_string(frames) + " frames in " + std::to_string(fragments_.size()) +
                    " fragments; multi-frame files are read with one fragment per frame");
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Fragment& first = out[i].front();
    const int frame = frames > 1 ? int(i) + 1 : 0;  // for the messages
    switch (codec) {
      case Codec::Rle: checkRle(first, bitsAllocated / 8, frame); break;
      case Codec::Jpeg: checkJpeg(first, columns, rows, bitsAllocated, frame, false); break;
      case Codec::JpegLs: checkJpeg(first, columns, rows, bitsAllocated, frame, true); break;
      case Codec::Jpeg2000: checkJpeg2000(first, columns, rows, bitsAllocated, frame); break;
    }
  }
  return out;
}

}  // namespace vvrt::io::dicom
