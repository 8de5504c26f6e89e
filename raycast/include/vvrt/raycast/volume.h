// The voxel grid: dimensions, spacing, stored type and the map from stored values to density
// (RENDERING.md §1). Owns the voxels in their stored type (a uint8 volume costs one byte per
// voxel); does not own loading (volume_io.h), generation (procedural.h) or sampling (tracer).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace vvrt {

enum class DType { UInt8, UInt16, Int16, Float32 };

// Where the grid lies in the space the file names (NIfTI sform/qform, NRRD "space", "space
// directions", "space origin"), carried as the file gives it; placement does not use it yet.
// Convention (docs/formats.md): anatomical spaces are converted to RAS (+x right, +y anterior,
// +z superior, millimetres as the file has them); axes(:,i) is the unit direction of voxel
// index axis i (x, y, z in the grid's own order), origin the position of voxel (0,0,0)'s
// centre. Spacing stays Volume::spacing().
struct VolumeOrientation {
  bool known = false;    // false: the file says nothing (raw, NIfTI codes 0, NRRD without a space)
  std::string space;     // "RAS" when anatomical; else the file's own name ("scanner-xyz", ...)
  std::string source;    // where it came from: "sform (scanner)", "qform (aligned)", "nrrd", ...
  glm::mat3 axes{1.0f};  // columns: unit direction of index axes 0, 1, 2
  glm::vec3 origin{0.0f};
  // A raw sidecar's "up": the grid direction (index axes) that points up (up_axis.h). Given
  // without a space, so `known` stays false.
  std::optional<glm::vec3> up;
};

const char* toString(DType type);
// Parses "uint8", "uint16", "int16", "float32" (and the aliases u8, u16, i16, f32, float).
// Returns false for anything else.
bool parseDType(const std::string& text, DType& out);
std::size_t bytesPerVoxel(DType type);

class Volume {
 public:
  Volume() = default;
  // Allocates a zero-filled grid. Throws VolumeError when a dimension is < 1, when the product
  // overflows, or when the allocation fails.
  Volume(glm::ivec3 dims, DType type, glm::vec3 spacing = glm::vec3(1.0f));

  glm::ivec3 dims() const { return dims_; }
  glm::vec3 spacing() const { return spacing_; }
  void setSpacing(glm::vec3 spacing);  // each component > 0 and finite, else VolumeError
  DType dtype() const { return dtype_; }
  std::size_t voxelCount() const { return voxelCount_; }
  std::size_t bytes() const { return storage_.size(); }  // bytes used by the voxels

  // Density d = clamp(stored·densityScale + densityOffset, 0, 1) (RENDERING.md §1).
  // uint8: 1/255, 0; uint16: 1/65535, 0; int16 and float32: from the value range [lo, hi].
  float densityScale() const { return densityScale_; }
  float densityOffset() const { return densityOffset_; }
  // Value range used for int16/float32 normalisation (ignored for uint8/uint16).
  void setValueRange(float lo, float hi);
  glm::vec2 valueRange() const { return valueRange_; }
  // Recomputes the value range of int16/float32 data from the finite voxels.
  void computeValueRange();
  // Replaces NaN and ±Inf voxels of float32 data by the low end of the value range
  // (density 0) and returns how many there were. Call before computeValueRange().
  std::size_t sanitizeNonFinite();

  // Raw access in the stored type. index = x + nx·(y + ny·z).
  std::byte* data() { return storage_.data(); }
  const std::byte* data() const { return storage_.data(); }
  template <class T>
  T* as() {
    return reinterpret_cast<T*>(storage_.data());
  }
  template <class T>
  const T* as() const {
    return reinterpret_cast<const T*>(storage_.data());
  }

  std::size_t index(int x, int y, int z) const {
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(dims_.x) *
               (static_cast<std::size_t>(y) + static_cast<std::size_t>(dims_.y) * static_cast<std::size_t>(z));
  }
  // Density of one voxel (RENDERING.md §1), any stored type. Not for inner loops.
  float density(int x, int y, int z) const;
  void setDensity(int x, int y, int z, float d);  // stores d in the stored type (rounds)

  // World box (RENDERING.md §1): extent e with the largest side 1, box = [-e/2, +e/2].
  glm::vec3 worldExtent() const;
  // Voxel size δ = min_i(e_i/n_i) in world units (before any model transform).
  float voxelSize() const;

  // A 256-bin histogram of voxel densities, computed by computeHistogram() at load.
  const std::vector<std::uint64_t>& histogram() const { return histogram_; }
  void computeHistogram();

  // Free text: where the volume came from ("file.raw", "builtin:marschner-lobb").
  std::string name;
  std::size_t sanitizedVoxels = 0;  // NaN/Inf voxels replaced at load
  // A file with several volumes (4-D NIfTI, a NRRD with a fourth axis): how many, and which one
  // this is (VolumeLayoutHints::frame).
  int frameCount = 1;
  int frame = 0;
  VolumeOrientation orientation;

 private:
  void updateDensityMap();

  glm::ivec3 dims_{0};
  glm::vec3 spacing_{1.0f};
  DType dtype_ = DType::UInt8;
  std::size_t voxelCount_ = 0;
  std::vector<std::byte> storage_;
  glm::vec2 valueRange_{0.0f, 1.0f};
  float densityScale_ = 1.0f / 255.0f;
  float densityOffset_ = 0.0f;
  std::vector<std::uint64_t> histogram_;
};

}  // namespace vvrt
