// DICOM series: a folder of slices (CT, MR, the files a scanner writes), one file of it, or a
// multi-frame file (enhanced CT/MR, or frames at a Spacing Between Slices), becomes one volume.
// The header is read by the loader's own bounded element walk (volume_io_dicom_walk.h); GDCM's
// codecs decode compressed pixel data only (RLE, JPEG, JPEG-LS, JPEG 2000), handed the fragments
// of a file the walk accepted: no library parses a header (GDCM's parser asserted, aborting vvrt,
// on one fuzzed header after another). The series logic is here, as ParaView and 3D Slicer
// users expect it (docs/formats.md):
//  - the files of a folder are grouped by Series Instance UID; a folder with several series
//    lists them and VolumeLayoutHints::series (--series UID) picks one; a file named picks its
//    own series.
//  - slices (the frames of every file) are ordered by their Image Position (Patient) along the
//    slice normal (the cross product of Image Orientation (Patient)'s row and column
//    directions), not by file name or Instance Number; the spacing between slices comes from
//    those positions (the Slice Thickness is not the spacing), in-plane spacing from Pixel
//    Spacing. A multi-frame file's frames take them from the per-frame and shared functional
//    groups, else from the file's position stepped by Spacing Between Slices.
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
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <charls/charls.h>
#include <gdcmDataElement.h>
#include <gdcmFragment.h>
#include <gdcmImage.h>
#include <gdcmPhotometricInterpretation.h>
#include <gdcmPixelFormat.h>
#include <gdcmSequenceOfFragments.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>
#include <gdcmTransferSyntax.h>
#include <gdcmVR.h>

#include "volume_io_common.h"
#include "volume_io_dicom_walk.h"
#include "vvrt/raycast/error.h"

namespace vvrt::io {

namespace {

using dicom::ElementWalk;
using dicom::tag;
using dicom::WalkedElement;
using dicom::WalkedItem;

constexpr std::size_t kMaxFolderFiles = 100000;           // more than any series has slices
constexpr std::uint64_t kMaxDicomFileBytes = 1ull << 31;  // one slice, even uncompressed float 16384²
constexpr int kMaxSide = 1 << 14;                         // rows or columns of one slice
constexpr int kMaxFrames = 1 << 16;                       // frames of one file, as a TIFF stack's pages
constexpr std::size_t kMaxSlices = 1u << 18;              // slices (frames) a folder's headers may describe
// A compressed slice decodes to at most this many times its encoded bytes (plus 1 MiB): JPEG-LS
// and RLE reach a few hundred to one on flat images; a claim beyond that is a broken header,
// refused before the decoder allocates.
constexpr std::uint64_t kMaxDecodeRatio = 4096;

// GDCM's codecs report problems on stderr through gdcm::Trace; ours are the messages.
void quietGdcm() {
  static std::once_flag once;
  std::call_once(once, [] {
    gdcm::Trace::SetDebug(false);
    gdcm::Trace::SetWarning(false);
    gdcm::Trace::SetError(false);
  });
}

std::string fileName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// A DS or IS value: backslash-separated decimals. Empty when absent; a value that is no finite
// number fails naming the attribute.
std::vector<double> decimals(const std::string& s, const char* what, const std::string& where) {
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

// What one slice's header says (one frame of a file: a single-frame file has one).
struct Slice {
  std::string path;
  std::string seriesUid, seriesDescription, modality;
  int rows = 0, columns = 0;
  int bitsAllocated = 0, bitsStored = 0, highBit = 0, pixelRepresentation = 0, samples = 1;
  std::string photometric;
  int frames = 1;  // the file's
  int frame = 0;   // which of them this is
  bool hasPosition = false;
  glm::dvec3 position{0.0};
  glm::dvec3 row{1, 0, 0}, column{0, 1, 0};
  bool hasOrientation = false;
  bool placedByLoader = false;   // a multi-frame file without position: stacked along +z, orientation unknown
  glm::dvec2 pixelSpacing{1.0};  // (between columns = x, between rows = y)
  bool hasPixelSpacing = false;
  double sliceThickness = 0.0;
  double slope = 1.0, intercept = 0.0;
  double instance = 0.0;
  double tilt = 0.0;  // Gantry/Detector Tilt, degrees, for the message
  bool encapsulated = false;
  std::uint64_t pixelBytes = 0;  // what the file's Pixel Data holds (ElementWalk)
  double along = 0.0;            // position along the series normal, set when sorting
};

// A slice for messages: the file, and the frame of a multi-frame file.
std::string sliceName(const Slice& s) {
  return fileName(s.path) + (s.frames > 1 ? " frame " + std::to_string(s.frame + 1) : std::string());
}

// Where a frame's attribute is: the frame's item of the Per-frame Functional Groups, else the
// Shared Functional Groups (each: the macro's sequence, its first item), else the top level.
class FrameAttributes {
 public:
  FrameAttributes(const ElementWalk& walk, int frames, const std::string& path) : walk_(walk) {
    const WalkedItem& top = walk.dataset();
    if (const WalkedElement* s = top.find(tag(0x5200, 0x9229)); s != nullptr && !s->items.empty())
      shared_ = &s->items.front();
    if (const WalkedElement* p = top.find(tag(0x5200, 0x9230)); p != nullptr) {
      if (p->items.size() != std::size_t(frames)) {
        fail(path, "its Per-frame Functional Groups Sequence (5200,9230) holds " + std::to_string(p->items.size()) +
                       " items for " + std::to_string(frames) + " frames");
      }
      perFrame_ = &p->items;
    }
  }
  // The value (as text) for frame i, from the functional group macro `sequence` or the top level.
  std::string value(int i, dicom::Tag sequence, dicom::Tag attribute) const {
    return walk_.text(find(i, sequence, attribute, true));
  }
  // Whether the per-frame groups (not the shared ones or the top level) give frame i the value.
  bool perFrame(int i, dicom::Tag sequence, dicom::Tag attribute) const {
    return perFrame_ != nullptr && inMacro(&(*perFrame_)[std::size_t(i)], sequence, attribute) != nullptr;
  }
  const WalkedElement* find(int i, dicom::Tag sequence, dicom::Tag attribute, bool top) const {
    if (perFrame_ != nullptr) {
      if (const WalkedElement* e = inMacro(&(*perFrame_)[std::size_t(i)], sequence, attribute)) return e;
    }
    if (const WalkedElement* e = inMacro(shared_, sequence, attribute)) return e;
    return top ? walk_.dataset().find(attribute) : nullptr;
  }

 private:
  static const WalkedElement* inMacro(const WalkedItem* group, dicom::Tag sequence, dicom::Tag attribute) {
    if (group == nullptr) return nullptr;
    const WalkedElement* s = group->find(sequence);
    if (s == nullptr || s->items.empty()) return nullptr;
    return s->items.front().find(attribute);
  }
  const ElementWalk& walk_;
  const WalkedItem* shared_ = nullptr;
  const std::vector<WalkedItem>* perFrame_ = nullptr;
};

// Position, orientation, pixel spacing, thickness and rescale of one slice from their texts.
void readPlacement(Slice& s, const std::string& position, const std::string& orientation, const std::string& spacing,
                   const std::string& thickness, const std::string& slope, const std::string& intercept,
                   const std::string& path) {
  if (const auto p = decimals(position, "Image Position (Patient) (0020,0032)", path); !p.empty()) {
    if (p.size() != 3) fail(path, "Image Position (Patient) (0020,0032) must hold 3 numbers");
    s.position = glm::dvec3(p[0], p[1], p[2]);
    s.hasPosition = true;
  }
  if (const auto o = decimals(orientation, "Image Orientation (Patient) (0020,0037)", path); !o.empty()) {
    if (o.size() != 6) fail(path, "Image Orientation (Patient) (0020,0037) must hold 6 numbers");
    const glm::dvec3 r(o[0], o[1], o[2]), c(o[3], o[4], o[5]);
    const double lr = glm::length(r), lc = glm::length(c);
    if (std::abs(lr - 1.0) > 0.01 || std::abs(lc - 1.0) > 0.01 || std::abs(glm::dot(r, c)) > 0.01) {
      fail(path, "Image Orientation (Patient) (0020,0037) " + excerpt(orientation, 80) +
                     " is not two perpendicular unit directions");
    }
    s.row = r / lr;
    s.column = c / lc;
    s.hasOrientation = true;
  }
  if (const auto sp = decimals(spacing, "Pixel Spacing (0028,0030)", path); !sp.empty()) {
    if (sp.size() != 2 || !(sp[0] > 0.0) || !(sp[1] > 0.0))
      fail(path, "Pixel Spacing (0028,0030) must hold 2 positive numbers, got " + excerpt(spacing));
    s.pixelSpacing = glm::dvec2(sp[1], sp[0]);  // DICOM gives row spacing (y) first
    s.hasPixelSpacing = true;
  }
  if (const auto t = decimals(thickness, "Slice Thickness (0018,0050)", path); !t.empty() && t[0] > 0.0)
    s.sliceThickness = t[0];
  if (const auto v = decimals(slope, "Rescale Slope (0028,1053)", path); !v.empty()) {
    if (v[0] == 0.0) fail(path, "Rescale Slope (0028,1053) is 0: every voxel would have one value");
    s.slope = v[0];
  }
  if (const auto v = decimals(intercept, "Rescale Intercept (0028,1052)", path); !v.empty()) s.intercept = v[0];
}

// One file's slices from its walked header: one, or one per frame. Returns false with `why` when
// it is no DICOM image (a DICOMDIR, a text file, a DICOM file without pixels); throws for a
// DICOM image whose header is broken in a way worth saying.
bool slicesFromWalk(const ElementWalk& walk, const std::string& path, std::vector<Slice>& out, std::string& why) {
  Slice s;
  s.path = path;
  const auto rows = walk.unsignedShort(tag(0x0028, 0x0010)), columns = walk.unsignedShort(tag(0x0028, 0x0011));
  if (!rows || !columns) {
    why = "holds no image (no Rows / Columns)";
    return false;
  }
  s.rows = *rows;
  s.columns = *columns;
  s.bitsAllocated = walk.unsignedShort(tag(0x0028, 0x0100)).value_or(0);
  s.bitsStored = walk.unsignedShort(tag(0x0028, 0x0101)).value_or(s.bitsAllocated);
  s.highBit = walk.unsignedShort(tag(0x0028, 0x0102)).value_or(s.bitsStored - 1);
  s.pixelRepresentation = walk.unsignedShort(tag(0x0028, 0x0103)).value_or(0);
  s.samples = walk.unsignedShort(tag(0x0028, 0x0002)).value_or(1);
  s.photometric = walk.text(tag(0x0028, 0x0004));
  s.seriesUid = walk.text(tag(0x0020, 0x000e));
  s.seriesDescription = printable(walk.text(tag(0x0008, 0x103e)));
  s.modality = printable(walk.text(tag(0x0008, 0x0060)));
  s.encapsulated = walk.encapsulated();
  const std::string framesText = walk.text(tag(0x0028, 0x0008));
  if (const auto n = decimals(framesText, "Number of Frames (0028,0008)", path); !n.empty()) {
    if (!(n[0] >= 1.0 && n[0] <= double(kMaxFrames) && n[0] == std::floor(n[0])))
      fail(path, "Number of Frames (0028,0008) is " + excerpt(framesText) + "; 1 to " + std::to_string(kMaxFrames) +
                     " frames are supported");
    s.frames = int(n[0]);
  }
  if (const auto v = decimals(walk.text(tag(0x0020, 0x0013)), "Instance Number (0020,0013)", path); !v.empty())
    s.instance = v[0];
  if (const auto v = decimals(walk.text(tag(0x0018, 0x1120)), "Gantry/Detector Tilt (0018,1120)", path); !v.empty())
    s.tilt = v[0];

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
  s.pixelBytes = walk.pixelBytes();
  const std::uint64_t needed =
      std::uint64_t(s.rows) * std::uint64_t(s.columns) * std::uint64_t(s.bitsAllocated / 8) * std::uint64_t(s.frames);
  if (s.pixelBytes == 0) {
    why = "holds no Pixel Data (7FE0,0010)";
    return false;
  }
  const std::string& syntax = walk.transferSyntax();
  const bool nativeSyntax = syntax.empty() || syntax == "1.2.840.10008.1.2" || syntax == "1.2.840.10008.1.2.1";
  if (nativeSyntax == walk.encapsulated()) {
    fail(path, walk.encapsulated()
                   ? "has encapsulated (compressed) Pixel Data under the uncompressed transfer syntax " +
                         excerpt(syntax.empty() ? std::string("(none)") : syntax, 64)
                   : "has uncompressed Pixel Data under the compressed transfer syntax " + excerpt(syntax, 64));
  }
  const std::string frameText = s.frames > 1 ? std::to_string(s.frames) + " frames of " : std::string();
  if (!walk.encapsulated() && s.pixelBytes < needed) {
    fail(path, "truncated: its Pixel Data holds " + std::to_string(s.pixelBytes) + " bytes, " + frameText +
                   std::to_string(s.columns) + "x" + std::to_string(s.rows) + " " + std::to_string(s.bitsAllocated) +
                   "-bit pixels need " + std::to_string(needed));
  }
  if (walk.encapsulated()) {
    if (needed > s.pixelBytes * kMaxDecodeRatio + (1u << 20)) {
      fail(path, "its compressed Pixel Data (" + std::to_string(s.pixelBytes) + " bytes) cannot hold " +
                     std::to_string(needed) + " bytes of pixels; the header's sizes are wrong");
    }
    (void)walk.checkFrames(s.frames, s.columns, s.rows, s.bitsAllocated);
  }

  if (s.frames == 1) {
    readPlacement(s, walk.text(tag(0x0020, 0x0032)), walk.text(tag(0x0020, 0x0037)), walk.text(tag(0x0028, 0x0030)),
                  walk.text(tag(0x0018, 0x0050)), walk.text(tag(0x0028, 0x1053)), walk.text(tag(0x0028, 0x1052)), path);
    out.push_back(std::move(s));
    return true;
  }

  // A multi-frame file: each frame a slice, placed by the functional groups (enhanced CT/MR/PET)
  // or stepped from the file's position by Spacing Between Slices (NM, older multi-frame files).
  const FrameAttributes groups(walk, s.frames, path);
  const dicom::Tag position = tag(0x0020, 0x9113), orientation = tag(0x0020, 0x9116);
  const dicom::Tag measures = tag(0x0028, 0x9110), transform = tag(0x0028, 0x9145);
  bool perFramePositions = true;
  for (int i = 0; i < s.frames && perFramePositions; ++i)
    perFramePositions = groups.perFrame(i, position, tag(0x0020, 0x0032));
  std::optional<double> step;
  if (!perFramePositions) {
    // Frames in time (a cine loop: ultrasound, angiography) are no stack of slices.
    const WalkedElement* pointer = walk.dataset().find(tag(0x0028, 0x0009));
    if (pointer != nullptr && pointer->length >= 4) {
      const std::string& b = walk.bytes();
      const auto at = [&](std::size_t i) {
        return std::uint16_t(static_cast<unsigned char>(b[pointer->offset + i]) |
                             static_cast<unsigned char>(b[pointer->offset + i + 1]) << 8);
      };
      if (at(0) == 0x0018 && (at(2) == 0x1063 || at(2) == 0x1065)) {
        fail(path, "is a multi-frame image whose " + std::to_string(s.frames) +
                       " frames follow one another in time (Frame Increment Pointer: Frame Time), a cine loop, "
                       "not a stack of slices");
      }
    }
    const std::string text = groups.value(0, measures, tag(0x0018, 0x0088));
    const auto v = decimals(text, "Spacing Between Slices (0018,0088)", path);
    if (v.empty() || !(v[0] > 0.0)) {
      fail(path, "is a multi-frame image of " + std::to_string(s.frames) +
                     " frames without a position per frame (Per-frame Functional Groups, Plane Position) or a "
                     "positive Spacing Between Slices (0018,0088): its frames cannot be placed as slices");
    }
    step = v[0];
  }
  for (int i = 0; i < s.frames; ++i) {
    Slice f = s;
    f.frame = i;
    const int from = perFramePositions ? i : 0;
    readPlacement(f, groups.value(from, position, tag(0x0020, 0x0032)),
                  groups.value(i, orientation, tag(0x0020, 0x0037)), groups.value(i, measures, tag(0x0028, 0x0030)),
                  groups.value(i, measures, tag(0x0018, 0x0050)), groups.value(i, transform, tag(0x0028, 0x1053)),
                  groups.value(i, transform, tag(0x0028, 0x1052)), path);
    if (step) {
      if (!f.hasPosition || !f.hasOrientation) {
        // No place in the patient: the frames are stacked along the grid's z; the orientation
        // stays unknown.
        f.placedByLoader = true;
        f.hasPosition = f.hasOrientation = true;
        f.row = {1, 0, 0};
        f.column = {0, 1, 0};
        f.position = glm::dvec3(0.0);
      }
      f.position += double(i) * *step * cross(f.row, f.column);
    }
    out.push_back(std::move(f));
  }
  return true;
}

// Reads a file's header. Returns false with `why` when it is no DICOM image; throws for a
// DICOM image whose header is broken in a way worth saying.
bool readSliceHeader(const std::string& path, std::vector<Slice>& out, std::string& why) {
  const std::string bytes = readWholeFile(path, path, kMaxDicomFileBytes);
  const bool magic = bytes.size() >= 132 && std::memcmp(bytes.data() + 128, "DICM", 4) == 0;
  std::optional<ElementWalk> walk;
  try {
    walk.emplace(bytes, path);
  } catch (const VolumeError& e) {
    if (magic) throw;  // a DICOM file, broken: said as such
    why = std::string("no DICOM file (") +
          (std::string(e.what()).substr(std::min(path.size() + 2, std::strlen(e.what())))) + ")";
    return false;
  }
  return slicesFromWalk(*walk, path, out, why);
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
  std::size_t total = 0;
  const std::vector<std::string> files = filesInFolder(folder, kMaxFolderFiles);
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (options.cancel != nullptr && options.cancel->load()) fail(folder, "loading cancelled");
    std::vector<Slice> slices;
    std::string why;
    bool image = false;
    try {
      image = readSliceHeader(files[i], slices, why);
    } catch (const VolumeError& e) {
      // One broken file does not hide the rest of the folder; it is named if the series then
      // lacks it (missing slices) or nothing else is found.
      why = std::string(e.what()).substr(std::min(files[i].size() + 2, std::strlen(e.what())));
    }
    if (!image) {
      if (out.skipped++ == 0) out.firstSkipped = fileName(files[i]) + ": " + why;
      continue;
    }
    total += slices.size();
    if (total > kMaxSlices)
      fail(folder,
           "its files hold more than " + std::to_string(kMaxSlices) + " slices (frames), more than a volume can");
    auto [it, fresh] = index.emplace(slices.front().seriesUid, out.series.size());
    if (fresh) out.series.emplace_back();
    for (Slice& s : slices) out.series[it->second].push_back(std::move(s));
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
      fail(path, "the series mixes images: " + sliceName(s) + " has " + what + " than " + sliceName(first) +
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
      fail(path, sliceName(s) +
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
      fail(path, sliceName(slices[i - 1]) + " and " + sliceName(slices[i]) + " lie at the same position (" +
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
      fail(path, "missing slices: " + number(steps[i]) + " mm between " + sliceName(slices[i]) + " and " +
                     sliceName(slices[i + 1]) + " where the other slices are " + number(usual) + " mm apart (about " +
                     number(missing) + " missing); the volume would be distorted");
    }
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (std::abs(steps[i] - usual) > 0.01 * usual) {
      fail(path, "irregular slice spacing: " + number(steps[i]) + " mm between " + sliceName(slices[i]) + " and " +
                     sliceName(slices[i + 1]) + ", " + number(usual) +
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
  if (first.placedByLoader) return g;  // frames stacked along z without a place in the patient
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

// A JPEG-LS frame through CharLS directly (GDCM's JPEG-LS codec leaks its stream buffer on a
// corrupt one: found by fuzz_dicom under LeakSanitizer); CharLS checks every length itself and
// reports errors as exceptions.
void decodeJpegLs(const ElementWalk& walk, const std::vector<dicom::Fragment>& fragments, const Slice& expected,
                  std::size_t needed, std::vector<char>& buffer) {
  const std::string& path = expected.path;
  const std::string frame = expected.frames > 1 ? " (frame " + std::to_string(expected.frame + 1) + ")" : std::string();
  std::string joined;  // a frame split over several fragments is one stream
  const char* data = walk.bytes().data() + fragments.front().offset;
  std::size_t size = fragments.front().length;
  if (fragments.size() > 1) {
    for (const dicom::Fragment& f : fragments) joined.append(walk.bytes().data() + f.offset, f.length);
    data = joined.data();
    size = joined.size();
  }
  try {
    charls::jpegls_decoder decoder;
    decoder.source(data, size);
    decoder.read_header();
    const charls::frame_info info = decoder.frame_info();
    if (info.width != std::uint32_t(expected.columns) || info.height != std::uint32_t(expected.rows) ||
        info.component_count != 1 || info.bits_per_sample > expected.bitsAllocated ||
        decoder.destination_size() != needed) {
      fail(path, "its JPEG-LS pixel data" + frame + " holds a " + std::to_string(info.width) + "x" +
                     std::to_string(info.height) + " image of " + std::to_string(info.component_count) +
                     " components at " + std::to_string(info.bits_per_sample) + " bits, where the header says " +
                     std::to_string(expected.columns) + "x" + std::to_string(expected.rows) + " grey values in " +
                     std::to_string(expected.bitsAllocated) + " bits");
    }
    decoder.decode(buffer.data(), needed);
  } catch (const charls::jpegls_error& e) {
    fail(path, "corrupt JPEG-LS pixel data" + frame + ": " + printable(e.what()));
  }
}

// A frame's compressed pixels through GDCM's codecs (JPEG-LS: CharLS): an image made here from
// the walked header and the frame's fragments (checked by ElementWalk::checkFrames), so GDCM
// parses nothing of the file.
void decodeFrame(const ElementWalk& walk, const std::vector<dicom::Fragment>& fragments, const Slice& expected,
                 std::size_t needed, std::vector<char>& buffer) {
  const std::string& ts = walk.transferSyntax();
  if (ts == "1.2.840.10008.1.2.4.80" || ts == "1.2.840.10008.1.2.4.81") {
    decodeJpegLs(walk, fragments, expected, needed, buffer);
    return;
  }
  quietGdcm();
  const std::string& path = expected.path;
  const gdcm::TransferSyntax::TSType syntax = gdcm::TransferSyntax::GetTSType(walk.transferSyntax().c_str());
  if (syntax == gdcm::TransferSyntax::TS_END) fail(path, "GDCM does not know its transfer syntax");
  gdcm::Image image;
  image.SetNumberOfDimensions(2);
  image.SetDimension(0, unsigned(expected.columns));
  image.SetDimension(1, unsigned(expected.rows));
  image.SetPixelFormat(gdcm::PixelFormat(1, std::uint16_t(expected.bitsAllocated), std::uint16_t(expected.bitsStored),
                                         std::uint16_t(expected.highBit), std::uint16_t(expected.pixelRepresentation)));
  image.SetPhotometricInterpretation(expected.photometric == "MONOCHROME1"
                                         ? gdcm::PhotometricInterpretation::MONOCHROME1
                                         : gdcm::PhotometricInterpretation::MONOCHROME2);
  image.SetTransferSyntax(gdcm::TransferSyntax(syntax));
  gdcm::SmartPointer<gdcm::SequenceOfFragments> sequence = new gdcm::SequenceOfFragments;
  for (const dicom::Fragment& f : fragments) {
    gdcm::Fragment fragment;
    fragment.SetByteValue(walk.bytes().data() + f.offset, gdcm::VL(std::uint32_t(f.length)));
    sequence->AddFragment(fragment);
  }
  gdcm::DataElement pixels(gdcm::Tag(0x7fe0, 0x0010));
  pixels.SetVR(gdcm::VR::OB);
  pixels.SetValue(*sequence);
  image.SetDataElement(pixels);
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
  if (!decoded)
    fail(path, std::string("GDCM cannot decode its pixel data") +
                   (expected.frames > 1 ? " (frame " + std::to_string(expected.frame + 1) + ")" : std::string()) +
                   " (corrupt or an unsupported compression)");
}

void convertPixels(const Slice& expected, DType type, const char* data, std::byte* out);

// The compressed pixels are decoded in a child process: GDCM's codecs (its bundled libjpeg, its
// RLE decoder, OpenJPEG) assert, aborting the program, or read out of bounds on corrupt
// entropy-coded data, which no check of the headers can rule out (fuzz_dicom found a libjpeg
// assert within 4,000 executions once the headers were ours). The child writes the frames into
// shared memory and exits; a crash, an abort or a hang there becomes a message here, and the
// parent (the window, its GL context, other loads) never runs the codecs. One child decodes every
// compressed file of a load (a fork per file cost 13 ms of page-table copying and copy-on-write
// faults each, doubling a 256-file series' CPU time).
class IsolatedOutput {
 public:
  static constexpr std::size_t kMessageBytes = 1024;
  static constexpr int kSecondsPerFile = 60;
  static constexpr std::size_t kFileBytes = kMessageBytes / 2 - 16;

  // decode(into, done, file) runs in the child, writing `bytes` into `into`, the number of frames
  // decoded so far into *done and the file it decodes into `file` (kFileBytes, for the message
  // when it crashes); progress(done) runs here while it works; cancel stops it.
  IsolatedOutput(std::size_t bytes, const std::string& path, int files,
                 const std::function<void(char*, std::uint64_t*, char*)>& decode,
                 const std::function<void(std::uint64_t)>& progress, const std::atomic<bool>* cancel)
      : size_(bytes + kMessageBytes) {
    void* map = mmap(nullptr, size_, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (map == MAP_FAILED) fail(path, "cannot map " + std::to_string(size_) + " bytes to decode its pixels into");
    map_ = static_cast<char*>(map);
    auto* done = reinterpret_cast<std::uint64_t*>(map_ + bytes + (8 - bytes % 8) % 8);
    char* message = map_ + bytes + 16;
    char* file = message + kMessageBytes / 2;  // the child's exception text stays in the first half
    const pid_t pid = fork();
    if (pid < 0) fail(path, "cannot start a process to decode its compressed pixels");
    if (pid == 0) {
      // The child: the default action for the signals a codec's crash raises (not the parent's
      // handlers, nor a fuzzer's), and _exit (no atexit handlers, no leak check of the parent's
      // state).
      for (const int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
      // libjpeg's warnings and an assert's text are not vvrt's messages.
      if (const int null = open("/dev/null", O_WRONLY); null >= 0) dup2(null, 2);
      int status = 0;
      try {
        decode(map_, done, file);
      } catch (const std::exception& e) {
        std::strncpy(message, e.what(), kMessageBytes / 2 - 1);
        status = 3;
      } catch (...) {
        status = 4;
      }
      _exit(status);
    }
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kSecondsPerFile * files);
    std::uint64_t reported = 0;
    while (true) {
      const pid_t ended = waitpid(pid, &status, WNOHANG);
      if (ended == pid) break;
      if (ended < 0 && errno != EINTR) fail(path, "lost the process decoding its compressed pixels");
      if (const std::uint64_t now = __atomic_load_n(done, __ATOMIC_RELAXED); now != reported && progress) {
        reported = now;
        progress(now);
      }
      if (cancel != nullptr && cancel->load()) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        fail(path, "loading cancelled");
      }
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        fail(path, "decoding its compressed pixels took longer than " + std::to_string(kSecondsPerFile) +
                       " s a file; the data is corrupt");
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    file[kFileBytes - 1] = '\0';
    const std::string where = file[0] != '\0' ? std::string(file) : path;
    if (WIFSIGNALED(status)) {
      fail(where, "the decoder of its compressed pixel data crashed (signal " + std::to_string(WTERMSIG(status)) +
                      ", in GDCM's codecs): the data is corrupt");
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 3) {
      message[kMessageBytes / 2 - 1] = '\0';
      throw VolumeError(message);  // the child's VolumeError, already naming the file
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      fail(where, "the decoder of its compressed pixel data failed (exit " + std::to_string(WEXITSTATUS(status)) + ")");
  }
  ~IsolatedOutput() { munmap(map_, size_); }
  IsolatedOutput(const IsolatedOutput&) = delete;
  IsolatedOutput& operator=(const IsolatedOutput&) = delete;
  const char* data() const { return map_; }

 private:
  std::size_t size_ = 0;
  char* map_ = nullptr;
};

// Whether a file read again still has the layout it had when the folder was scanned.
bool sameLayout(const std::vector<Slice>& now, const Slice& expected) {
  if (now.size() != std::size_t(expected.frames)) return false;
  const Slice& s = now.front();
  return s.rows == expected.rows && s.columns == expected.columns && s.bitsAllocated == expected.bitsAllocated &&
         s.bitsStored == expected.bitsStored && s.pixelRepresentation == expected.pixelRepresentation &&
         s.encapsulated == expected.encapsulated;
}

// The pixels of one file's slices (its frames in the series): the file is read and walked once,
// whatever the number of frames. Uncompressed frames are converted into the volume (`targets`);
// compressed ones are decoded into `decodedInto`, one frame after another, which only the
// decoding child process passes (IsolatedOutput).
void readFilePixels(const std::vector<std::pair<const Slice*, std::byte*>>& targets, DType type, char* decodedInto) {
  const Slice& first = *targets.front().first;
  const std::string& path = first.path;
  const std::string bytes = readWholeFile(path, path, kMaxDicomFileBytes);
  const ElementWalk walk(bytes, path);
  // The file may have changed since it was scanned: its header is read again.
  std::vector<Slice> now;
  std::string why;
  if (!slicesFromWalk(walk, path, now, why) || !sameLayout(now, first))
    fail(path, "changed while the series was being loaded; load it again once it is complete");
  const std::size_t frameBytes =
      std::size_t(first.rows) * std::size_t(first.columns) * std::size_t(first.bitsAllocated / 8);
  if (!walk.encapsulated()) {
    // Uncompressed (little endian, checked by the walk; its length by slicesFromWalk): the bytes
    // as they are.
    for (const auto& [slice, out] : targets)
      convertPixels(*slice, type, bytes.data() + walk.pixelOffset() + std::size_t(slice->frame) * frameBytes, out);
    return;
  }
  if (decodedInto == nullptr) fail(path, "holds compressed pixels outside the decoding process");
  const std::vector<std::vector<dicom::Fragment>> frames =
      walk.checkFrames(first.frames, first.columns, first.rows, first.bitsAllocated);
  std::vector<char> buffer(frameBytes);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const Slice& slice = *targets[i].first;
    decodeFrame(walk, frames[std::size_t(slice.frame)], slice, frameBytes, buffer);
    std::memcpy(decodedInto + i * frameBytes, buffer.data(), frameBytes);
  }
}

// One slice's stored values (the low Bits Stored bits) into the volume's type, rescaled.
void convertPixels(const Slice& expected, DType type, const char* data, std::byte* out) {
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
    const auto* p = reinterpret_cast<const unsigned char*>(data + i * width);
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
  std::vector<Slice> slices;
  std::string why;
  if (!readSliceHeader(named, slices, why)) fail(named, "is no DICOM image (" + why + ")");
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
  // Each file once, in the order its first slice appears: a multi-frame file's frames together.
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::pair<const Slice*, std::byte*>>> byFile;
  for (std::size_t z = 0; z < slices.size(); ++z) {
    auto& targets = byFile[slices[z].path];
    if (targets.empty()) order.push_back(slices[z].path);
    targets.emplace_back(&slices[z], volume.data() + z * sliceBytes);
  }
  std::size_t done = 0;
  const auto progress = [&](std::size_t frames) {
    if (options.progress) options.progress(0.1f + 0.9f * float(frames) / float(slices.size()));
  };
  std::vector<const std::string*> compressed;
  std::size_t compressedFrames = 0;
  for (const std::string& file : order) {
    const auto& targets = byFile[file];
    if (targets.front().first->encapsulated) {
      compressed.push_back(&file);
      compressedFrames += targets.size();
      continue;
    }
    if (options.cancel != nullptr && options.cancel->load()) fail(path, "loading cancelled");
    readFilePixels(targets, type, nullptr);
    done += targets.size();
    progress(done);
  }
  if (!compressed.empty()) {
    const std::size_t frameBytes =
        std::size_t(first.rows) * std::size_t(first.columns) * std::size_t(first.bitsAllocated / 8);
    const IsolatedOutput decoded(
        compressedFrames * frameBytes, path, int(compressed.size()),
        [&](char* into, std::uint64_t* decodedFrames, char* current) {
          std::size_t at = 0;
          for (const std::string* file : compressed) {
            std::strncpy(current, file->c_str(), IsolatedOutput::kFileBytes - 1);
            const auto& targets = byFile[*file];
            readFilePixels(targets, type, into + at * frameBytes);
            at += targets.size();
            __atomic_store_n(decodedFrames, std::uint64_t(at), __ATOMIC_RELAXED);
          }
        },
        [&](std::uint64_t frames) { progress(done + std::size_t(frames)); }, options.cancel);
    std::size_t at = 0;
    for (const std::string* file : compressed) {
      for (const auto& [slice, out] : byFile[*file])
        convertPixels(*slice, type, decoded.data() + at++ * frameBytes, out);
    }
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
