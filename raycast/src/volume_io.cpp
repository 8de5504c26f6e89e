// loadVolume: picks the format by extension (or by the NRRD magic for other names), reads the
// header with the format's parser, applies the user's hints and reads the voxels with the
// shared reader (volume_io_common). Every failure leaves as a VolumeError naming the file.
#include "vvrt/raycast/volume_io.h"

#include <sys/stat.h>

#include <cstdint>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string_view>

#include "volume_io_common.h"
#include "vvrt/raycast/error.h"

namespace vvrt {

namespace {

enum class Format { Raw, Nrrd, Nifti, Dicom, Tiff };

// A folder: DICOM slices, or a numbered TIFF stack.
Format folderFormat(const std::string& path) { return io::isTiffFolder(path) ? Format::Tiff : Format::Dicom; }

Format formatOf(const std::string& path) {
  const std::string name = io::lower(path);
  const bool singleFileName = name.ends_with(".nrrd") || name.ends_with(".nhdr") || name.ends_with(".nii") ||
                              name.ends_with(".nii.gz") || name.ends_with(".raw");
  // A folder named like a single file is a mistake, said as "is a directory" below.
  if (!singleFileName && io::isFolder(path)) return folderFormat(path);
  if (name.ends_with(".nrrd") || name.ends_with(".nhdr")) return Format::Nrrd;
  if (name.ends_with(".nii") || name.ends_with(".nii.gz")) return Format::Nifti;
  if (name.ends_with(".raw")) return Format::Raw;
  if (io::isTiffFile(path)) return Format::Tiff;
  if (io::isDicomFile(path)) return Format::Dicom;
  // Other names (.dat, .vol, no extension): a NRRD announces itself; anything else is raw.
  io::InputFile file(path, path);
  char magic[4] = {0, 0, 0, 0};
  if (file.read(magic, 4) == 4 && std::memcmp(magic, "NRRD", 4) == 0) return Format::Nrrd;
  return Format::Raw;
}

// What identifies the file at a path for as long as a load takes: the header is read through
// one open and the voxels through another, so a file replaced or rewritten in between (a copy
// still in progress, an editor saving) could pair one version's header with another's data.
struct FileIdentity {
  dev_t device = 0;
  ino_t inode = 0;
  off_t size = 0;
  std::int64_t mtimeNs = 0;
  bool operator==(const FileIdentity&) const = default;
};

FileIdentity identityOf(const std::string& path) {
  if (io::memoryFiles() != nullptr) return {1, 1, 0, 0};  // held by the caller: unchanged
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  return {st.st_dev, st.st_ino, st.st_size, std::int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec};
}

}  // namespace

Volume loadVolume(const std::string& path, const VolumeLoadOptions& options) {
  try {
    const Format format = formatOf(path);
    // Several files, each decoded by its library: loaded whole by their own readers.
    if (format == Format::Dicom || format == Format::Tiff) {
      Volume volume = format == Format::Dicom ? io::loadDicom(path, options) : io::loadTiff(path, options);
      if (options.progress) options.progress(1.0f);
      return volume;
    }
    if (options.hints.series) io::fail(path, "--series (volume.series) picks a DICOM series; this is no DICOM file");
    io::checkReadableFile(path, path);
    const FileIdentity before = identityOf(path);
    io::DataLayout layout;
    switch (format) {
      case Format::Dicom:
      case Format::Tiff: break;                                              // loaded above
      case Format::Raw: layout = io::rawLayout(path, options.hints); break;  // hints merged there
      case Format::Nrrd:
        layout = io::nrrdLayout(path, options.allowDataOutsideHeaderFolder);
        io::applyHeaderHints(layout, options.hints, path);
        break;
      case Format::Nifti:
        layout = io::niftiLayout(path);
        io::applyHeaderHints(layout, options.hints, path);
        break;
    }
    if (options.hints.frame) {
      const int frame = *options.hints.frame;
      if (frame < 0 || frame >= layout.frames) {
        io::fail(path, "volume " + std::to_string(frame) + " is out of range: the file holds " +
                           (layout.frames == 1 ? std::string("only volume 0 (it is 3-D)")
                                               : std::to_string(layout.frames) + " volumes, 0 to " +
                                                     std::to_string(layout.frames - 1)));
      }
      layout.frame = frame;
    }
    Volume volume = io::readVolumeData(layout, path, options);
    if (const FileIdentity after = identityOf(path); !(after == before)) {
      io::fail(path, after.inode == 0 ? "was deleted while it was being loaded; its header and voxels may not match"
                                      : "changed while it was being loaded (replaced or rewritten between its header "
                                        "and its voxels); load it again once it is complete");
    }
    if (options.progress) options.progress(1.0f);
    return volume;
  } catch (const std::bad_alloc&) {
    throw VolumeError(path + ": not enough memory to load the volume");
  } catch (const std::length_error& e) {
    throw VolumeError(path + ": not enough memory to load the volume (" + e.what() + ")");
  }
}

VolumeFileInfo inspectVolume(const std::string& path, const VolumeLoadOptions& options) {
  try {
    const Format format = formatOf(path);
    if (format == Format::Dicom) return io::inspectDicom(path, options);
    if (format == Format::Tiff) return io::inspectTiff(path, options);
    io::checkReadableFile(path, path);
    io::DataLayout layout;
    VolumeFileInfo info;
    switch (format) {
      case Format::Raw:
        info.format = "raw";
        layout = io::rawLayout(path, options.hints);
        break;
      case Format::Nrrd:
        info.format = "NRRD";
        layout = io::nrrdLayout(path, options.allowDataOutsideHeaderFolder);
        io::applyHeaderHints(layout, options.hints, path);
        break;
      default:
        info.format = "NIfTI";
        layout = io::niftiLayout(path);
        io::applyHeaderHints(layout, options.hints, path);
        break;
    }
    info.dims = layout.dims;
    info.type = io::toString(layout.type);
    if (layout.bigEndian && io::sourceBytes(layout.type) > 1) info.type += ", big endian";
    info.spacing = layout.spacing;
    info.orientation = layout.orientation;
    info.frames = layout.frames;
    return info;
  } catch (const std::bad_alloc&) {
    throw VolumeError(path + ": not enough memory to read the header");
  }
}

Volume loadVolumeFromMemory(const std::string& path, const MemoryFiles& files, const VolumeLoadOptions& options) {
  const io::MemoryFileScope scope(files);
  return loadVolume(path, options);
}

}  // namespace vvrt
