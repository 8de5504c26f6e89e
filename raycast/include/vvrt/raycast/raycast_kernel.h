// The C++ side of the shared math: raycast_core.glsl compiled as the body of a class template,
// once per precision (float for the tracer, double for the precision reference). The class
// supplies the hooks the core calls: voxel fetches from a VoxelSource, TF entries from a table,
// and a per-sample sink that only exists when records are wanted (so image renders pay nothing).
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <glm/glm.hpp>

namespace vvrt {
namespace kernel_detail {
// The core calls GLSL's built-ins unqualified (min, max, mix, floor, pow, ...): bring glm's
// versions into the namespace the kernel is defined in.
using namespace glm;

// Sink is a type with `void push(int k, const SampleRecordT& s)`, or void for no records.
// VoxelSource has `float density(int x, int y, int z) const` for in-range indices, and
// `template <class C> void corners(ivec3 lo, ivec3 hi, C& out) const` filling out.c000..c111
// (the same values, with the index arithmetic shared between the 8 fetches).
template <class Real, class VoxelSource, class Sink>
class RaycastKernel {
 public:
  using real = Real;
  using vec2 = glm::vec<2, Real>;
  using vec3 = glm::vec<3, Real>;
  using vec4 = glm::vec<4, Real>;
  using ivec3 = glm::ivec3;
  static constexpr bool RECORD_SAMPLES = !std::is_void_v<Sink>;

  // emptyCells: one flag per macro cell (x fastest), or null when skipping is off.
  RaycastKernel(const VoxelSource& source, const glm::vec4* tfTable, Sink* sink = nullptr,
                const std::uint8_t* emptyCells = nullptr, glm::ivec3 cellDims = glm::ivec3(0))
      : source_(source), tfTable_(tfTable), sink_(sink), emptyCells_(emptyCells), cellDims_(cellDims) {}

  real voxelDensity(ivec3 i) const { return real(source_.density(i.x, i.y, i.z)); }

  vec4 tfEntry(int j) const { return vec4(tfTable_[j]); }
  bool emptyCell(ivec3 c) const {
    return emptyCells_[std::size_t(c.x) + std::size_t(cellDims_.x) * (std::size_t(c.y) + std::size_t(cellDims_.y) * std::size_t(c.z))] != 0;
  }

#include "raycast_core.glsl"

  // Hooks whose signatures use the core's types come after it (their bodies are seen anyway).
  Corners voxelCorners(ivec3 lo, ivec3 hi) const {
    Corners c;
    source_.corners(lo, hi, c);
    return c;
  }

  template <class S>
  void recordSample(int k, const S& s) {
    if constexpr (RECORD_SAMPLES) sink_->push(k, s);
  }

 private:
  const VoxelSource& source_;
  const glm::vec4* tfTable_;
  Sink* sink_;
  const std::uint8_t* emptyCells_;
  glm::ivec3 cellDims_;
};

}  // namespace kernel_detail

using kernel_detail::RaycastKernel;

}  // namespace vvrt
