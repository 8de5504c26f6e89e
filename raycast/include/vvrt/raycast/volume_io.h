// Reading volumes from files: headerless raw (layout given, read from the file name, or from a
// JSON sidecar NAME.raw.json), NRRD (raw, gzip and bzip2 encodings, attached and detached
// headers), NIfTI-1 and NIfTI-2 (.nii / .nii.gz, through niftilib), DICOM series (a folder of
// slices or one file of it, through GDCM) and TIFF stacks (a multi-page TIFF or a folder of
// numbered TIFFs, through libtiff); docs/formats.md. Every failure throws
// VolumeError whose message names the file and what is wrong; nothing here crashes or hangs on bad input.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/volume.h"

namespace vvrt {

// What the user said about a file's layout (CLI flags or scene fields). For a headerless raw
// file it overrides what the file name or the sidecar says; a NRRD or NIfTI header is the
// authority on dims, dtype and endian (a hint that disagrees is an error), and only spacing and
// range may override it.
struct VolumeLayoutHints {
  std::optional<glm::ivec3> dims;
  std::optional<DType> dtype;
  std::optional<bool> bigEndian;
  std::optional<glm::vec3> spacing;
  std::optional<glm::vec2> valueRange;  // for int16 / float32 normalisation
  // Which volume of a 4-D file (0 first); a 3-D file has only volume 0. Unset: volume 0, and
  // the volume's frameCount tells the caller there were more.
  std::optional<int> frame;
  // Which DICOM series of a folder that holds several (its Series Instance UID); unset: the
  // folder must hold one, or the file named is in the series to load.
  std::optional<std::string> series;
};

struct VolumeLoadOptions {
  VolumeLayoutHints hints;
  // Called with a fraction in [0,1] as the load proceeds (per z-slice or per chunk).
  std::function<void(float)> progress;
  // When set and it becomes true, the load stops with VolumeError("... cancelled").
  const std::atomic<bool>* cancel = nullptr;
  // A detached NRRD header's "data file" must lie in the header's folder (or below it) unless
  // this is set (`--allow-data-outside`): a header from elsewhere must not make vvrt read, and
  // show, an arbitrary file.
  bool allowDataOutsideHeaderFolder = false;
};

// Loads any supported file, chosen by its extension (.raw / .nrrd / .nhdr / .nii / .nii.gz).
// The result has its value range, histogram and sanitised-voxel count computed.
Volume loadVolume(const std::string& path, const VolumeLoadOptions& options = {});

// What a file's header says, read without its voxels: for the Open dialog to show before a
// load (docs/ui.md) and for messages.
struct VolumeFileInfo {
  std::string format;  // "raw", "NRRD", "NIfTI", "DICOM", "TIFF"
  glm::ivec3 dims{0};
  std::string type;  // as stored in the file ("uint8", "int16", "uint16, 12 bits stored")
  glm::vec3 spacing{1.0f};
  VolumeOrientation orientation;
  int frames = 1;           // volumes in a 4-D file
  std::string description;  // DICOM: modality and series description; TIFF: its ImageDescription
  // DICOM: every series of the folder (the one `dims` describes is `chosenSeries`; -1: the
  // folder holds several and none is chosen yet, dims is zero).
  struct Series {
    std::string uid, description, modality;
    int slices = 0;
    glm::ivec2 size{0};  // columns x rows
  };
  std::vector<Series> series;
  int chosenSeries = -1;
};

// The header of `path` (any format loadVolume reads, a folder for DICOM or TIFF slices): throws
// VolumeError as loadVolume does for a header it cannot read. Reads no voxels.
VolumeFileInfo inspectVolume(const std::string& path, const VolumeLoadOptions& options = {});

// Files held in memory, by path: the bytes stay the caller's while a load runs.
using MemoryFiles = std::map<std::string, std::string_view, std::less<>>;

// loadVolume on files held in memory: `path` and every file it leads to (a raw file's sidecar
// PATH.json, a detached NRRD header's data file, resolved as on disk) are looked up in `files`
// only; the disk is never touched, so a path missing there is "no such file". The same parsers
// and checks run as for files on disk. For fuzzing (no file written per input) and for callers
// that hold a file's bytes already.
Volume loadVolumeFromMemory(const std::string& path, const MemoryFiles& files, const VolumeLoadOptions& options = {});

// Layout from a file name such as "engine_256x256x128_uint8.raw" or "bucky32x32x32.raw"
// (no type: uint8). Returns false when the name holds no dimensions.
bool layoutFromFileName(const std::string& path, glm::ivec3& dims, std::optional<DType>& dtype);

}  // namespace vvrt
