// ctest-labels: unit
// The core's steps called on their own (raycast_core.glsl through RaycastKernel), and the two
// raycast types that feed it: the camera frame (RENDERING.md §3) and the march parameters built
// from the settings (§1, §4–§7). The near cut of §3 is a parameter no render sets yet, so it is
// checked here: a ray starts at max(t_near, n/(D·F), 0).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/raycast/camera_frame.h"
#include "vvrt/raycast/gradient_table.h"
#include "vvrt/raycast/march_params.h"
#include "vvrt/raycast/raycast_kernel.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/raycast/voxel_bricks.h"

namespace vvrt {
namespace {

using Core = RaycastKernel<double, NoVoxels, void>;

TEST(CameraFrame, BasisIsOrthonormalAndTheCentrePixelLooksForward) {
  Camera c;
  c.eye = glm::vec3(1.6f, 1.1f, 1.9f);
  c.target = glm::vec3(0.1f, -0.2f, 0.05f);
  c.up = glm::vec3(0.0f, 0.0f, 1.0f);
  c.fovDegrees = 40.0f;
  const CameraFrame f(c);
  EXPECT_NEAR(glm::length(f.F), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::length(f.R), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::length(f.U), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(f.F, f.R), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(f.F, f.U), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(glm::cross(f.R, f.U), -f.F), 1.0f, 1e-6f);  // (R, U, −F) right-handed
  EXPECT_NEAR(f.tanHalfFov, std::tan(glm::radians(20.0)), 1e-6);
  // An odd image has a pixel whose centre is on the axis; the top row looks up, the left column left.
  EXPECT_LT(glm::length(f.pixelDirection(5, 3, 11, 7) - f.F), 1e-6f);
  EXPECT_GT(glm::dot(f.pixelDirection(5, 0, 11, 7), f.U), 0.0f);
  EXPECT_LT(glm::dot(f.pixelDirection(0, 3, 11, 7), f.R), 0.0f);
  // The corner pixel's centre sits at the §3 tangents.
  const glm::vec3 d = f.pixelDirection(0, 0, 11, 7);
  const double x = (2.0 * 0.5 / 11 - 1) * std::tan(glm::radians(20.0)) * 11 / 7;
  const double y = (1 - 2.0 * 0.5 / 7) * std::tan(glm::radians(20.0));
  EXPECT_NEAR(glm::dot(d, f.R) / glm::dot(d, f.F), x, 1e-5);
  EXPECT_NEAR(glm::dot(d, f.U) / glm::dot(d, f.F), y, 1e-5);
  // The tracer's pixel ray is this one.
  glm::vec3 origin, direction;
  Tracer::pixelRay(c, 11, 7, 2, 4, origin, direction);
  EXPECT_EQ(origin, c.eye);
  EXPECT_EQ(direction, f.pixelDirection(2, 4, 11, 7));
}

TEST(MarchParams, StepsScaleWithTheModelAndSkippingIsForAccumulateOnly) {
  VolumeShape shape{glm::ivec3(64, 32, 16), glm::vec3(1.0f, 0.5f, 0.25f), 1.0f / 64.0f};
  RenderSettings s;
  s.stepVoxels = 0.5f;
  s.pointLight = glm::vec3(2.0f, 0.0f, 0.0f);
  ModelTransform model;
  model.scale = 2.0f;
  model.translation = glm::vec3(1.0f, 0.0f, 0.0f);
  const MacroCellGrid* noCells = nullptr;
  const auto P = marchParams<Core::MarchParams>(s, shape, model, noCells);
  EXPECT_DOUBLE_EQ(P.dt0, 2.0 / 64.0);
  EXPECT_DOUBLE_EQ(P.dt, 0.5 * 2.0 / 64.0);
  EXPECT_EQ(P.boxMax, glm::dvec3(0.5, 0.25, 0.125));
  EXPECT_EQ(P.boxMin, -P.boxMax);
  EXPECT_EQ(P.dims, shape.dims);
  // The light at world (2,0,0) is at (2 − 1)/2 = 0.5 along x in box space.
  EXPECT_TRUE(P.pointLight);
  EXPECT_NEAR(P.lightPosition.x, 0.5, 1e-6);
  EXPECT_EQ(P.nearCut, 0.0);
  EXPECT_FALSE(P.skipEmpty);  // no cells to skip with

  Volume v(glm::ivec3(8), DType::UInt8);
  const MacroCellGrid cells(v);
  EXPECT_TRUE(marchParams<Core::MarchParams>(s, VolumeShape::of(v), model, &cells).skipEmpty);
  EXPECT_EQ(marchParams<Core::MarchParams>(s, VolumeShape::of(v), model, &cells).cellDims, cells.cellDims());
  s.compositing = Compositing::Maximum;
  EXPECT_FALSE(marchParams<Core::MarchParams>(s, VolumeShape::of(v), model, &cells).skipEmpty);
}

TEST(CoreSteps, TheNearCutStartsTheRayAtNOverTheCosine) {
  NoVoxels none;
  Core core(none, nullptr);
  RenderSettings s;
  const auto base = marchParams<Core::MarchParams>(s, VolumeShape{glm::ivec3(8), glm::vec3(1.0f), 0.125f}, {});
  // From z = −2 along +z: the box [−½, ½]³ is entered at t = 1.5.
  const auto start = [&](double n, double cosine) {
    Core::MarchParams P = base;
    P.nearCut = n;
    return core.enterBox(core.boxRay(glm::dvec3(0, 0, -2), glm::dvec3(0, 0, 1), cosine, 1e30), P);
  };
  EXPECT_EQ(start(0.0, 1.0).t0, 1.5);
  EXPECT_EQ(start(1.0, 1.0).t0, 1.5);  // the cut lies before the box
  EXPECT_EQ(start(1.8, 1.0).t0, 1.8);  // inside it: the ray starts at the cut
  EXPECT_EQ(start(0.9, 0.5).t0, 1.8);  // an oblique ray meets the plane n farther out
  EXPECT_EQ(start(1.8, 1.0).t1, 2.5);
  EXPECT_TRUE(start(3.0, 1.0).hitBox);  // the box is still met; the span is empty
  EXPECT_FALSE(start(3.0, 1.0).t1 > start(3.0, 1.0).t0);
}

TEST(CoreSteps, SegmentsCoverTheChordWithAPartialLastOne) {
  NoVoxels none;
  Core core(none, nullptr);
  RenderSettings s;
  s.stepVoxels = 3.0f;
  const auto P = marchParams<Core::MarchParams>(s, VolumeShape{glm::ivec3(8), glm::vec3(1.0f), 0.125f}, {});
  const auto ray = core.boxRay(glm::dvec3(0, 0, -2), glm::dvec3(0, 0, 1), 1.0, 1e30);
  const auto S = core.placeSegments(ray, core.enterBox(ray, P), P);
  // A chord of 1 at Δ = 0.375: N = ceil(1/0.375) = 3, the last 0.25 long.
  ASSERT_EQ(S.N, 3);
  EXPECT_DOUBLE_EQ(core.segmentLength(0, S), 0.375);
  EXPECT_DOUBLE_EQ(core.segmentLength(2, S), 0.25);
  EXPECT_DOUBLE_EQ(core.segmentMid(2, S), 0.875);
  EXPECT_FALSE(core.isPartial(1, S));
  EXPECT_TRUE(core.isPartial(2, S));
  EXPECT_DOUBLE_EQ(core.correctionExponent(2, S, P), 0.25 / 0.125);
  EXPECT_EQ(core.sampleVoxelCoordinate(core.segmentMid(0, S), S), glm::dvec3(3.5, 3.5, 1.0));
}

// A uint8 volume's voxels (v/255) and, when `table` is set, its table of central differences,
// with the hooks the tracer's VoxelsU8 has (corners, hasDifferences, differencesBatch).
template <class Real>
struct TableVoxels {
  const Volume& volume;
  const GradientTable* table;
  template <class C>
  void corners(glm::ivec3 lo, glm::ivec3 hi, C& c) const {
    const auto d = [&](int x, int y, int z) {
      return Real(volume.as<std::uint8_t>()[volume.index(x, y, z)]) / Real(255);
    };
    c.c000 = d(lo.x, lo.y, lo.z);
    c.c100 = d(hi.x, lo.y, lo.z);
    c.c010 = d(lo.x, hi.y, lo.z);
    c.c110 = d(hi.x, hi.y, lo.z);
    c.c001 = d(lo.x, lo.y, hi.z);
    c.c101 = d(hi.x, lo.y, hi.z);
    c.c011 = d(lo.x, hi.y, hi.z);
    c.c111 = d(hi.x, hi.y, hi.z);
  }
  bool hasDifferences() const { return table != nullptr; }
  template <class I, class B>
  void differencesBatch(const I& in, B& out) const {
    for (int j = 0; j < int(std::extent_v<decltype(I::x)>); ++j) {
      const auto entry = [&](int x, int y, int z) {
        return glm::vec<3, Real>(unpackDifferences(table->entry(glm::ivec3(in.x[j] + x, in.y[j] + y, in.z[j] + z))));
      };
      const auto put = [&](auto member, glm::vec<3, Real> d) {
        (out.x.*member)[j] = d.x;
        (out.y.*member)[j] = d.y;
        (out.z.*member)[j] = d.z;
      };
      using CB = decltype(out.x);
      put(&CB::c000, entry(0, 0, 0));
      put(&CB::c100, entry(1, 0, 0));
      put(&CB::c010, entry(0, 1, 0));
      put(&CB::c110, entry(1, 1, 0));
      put(&CB::c001, entry(0, 0, 1));
      put(&CB::c101, entry(1, 0, 1));
      put(&CB::c011, entry(0, 1, 1));
      put(&CB::c111, entry(1, 1, 1));
    }
    out.scale = Real(1) / Real(255);
  }
};

// The largest difference between §7's six reads and the table's blend at n random points over
// the whole box, its outer half voxel included (where the six reads clamp).
template <class Real>
double worstTableGradient(const Volume& v, const GradientTable& table, int n, std::mt19937& rng) {
  const TableVoxels<Real> six{v, nullptr}, blend{v, &table};
  using Kernel = RaycastKernel<Real, TableVoxels<Real>, void>;
  Kernel sixCore(six, nullptr), tableCore(blend, nullptr);
  RenderSettings s;
  const auto P = marchParams<typename Kernel::MarchParams>(s, VolumeShape::of(v), {});
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    const glm::dvec3 f(u(rng), u(rng), u(rng));
    const auto p = glm::vec<3, Real>(glm::dvec3(P.boxMin) + f * glm::dvec3(P.boxMax - P.boxMin));
    EXPECT_FALSE(sixCore.hasDifferenceTable());
    const glm::dvec3 a(sixCore.sampleGradient(p, P));  // gradientPerVoxel
    const glm::dvec3 b(tableCore.sampleGradient(p, P));
    EXPECT_EQ(a, glm::dvec3(sixCore.gradientPerVoxel(p, P)));
    worst = std::max(worst, glm::length(a - b));
  }
  return worst;
}

TEST(CoreSteps, TheTableOfCentralDifferencesGivesTheSixReadsGradient) {
  // Random voxels (so every difference and clamp matters) on an odd grid.
  Volume v(glm::ivec3(7, 5, 6), DType::UInt8);
  std::mt19937 rng(15);
  for (std::size_t i = 0; i < v.voxelCount(); ++i) v.as<std::uint8_t>()[i] = std::uint8_t(rng() % 256);
  v.as<std::uint8_t>()[0] = 255;  // the extremes of the 9-bit fields: D = ±255
  v.as<std::uint8_t>()[2] = 0;
  EXPECT_EQ(unpackDifferences(packDifferences(glm::ivec3(-255, 255, 0))), glm::ivec3(-255, 255, 0));
  const GradientTable table(v);
  EXPECT_EQ(table.bytes(), GradientTable::bytesFor(v.dims()));
  // Bricks of 8³ cells (8 × 6 × 7 cells: one brick), 9³ entries in 2944 bytes.
  EXPECT_EQ(table.bytes(), std::size_t(2944));
  // Voxel (0, 0, 0) is entry (1, 1, 1): the clamp makes its differences one-sided; the widened
  // entries (0, b, c) differ nothing along x.
  const auto u8 = [&](int x, int y, int z) { return int(v.as<std::uint8_t>()[v.index(x, y, z)]); };
  EXPECT_EQ(unpackDifferences(table.entry(glm::ivec3(1, 1, 1))),
            glm::ivec3(u8(1, 0, 0) - u8(0, 0, 0), u8(0, 1, 0) - u8(0, 0, 0), u8(0, 0, 1) - u8(0, 0, 0)));
  EXPECT_EQ(unpackDifferences(table.entry(glm::ivec3(0, 3, 2))).x, 0);
  // In double the same numbers up to rounding; in float (the tracer's) within a few ulps of 1.
  EXPECT_LT(worstTableGradient<double>(v, table, 3000, rng), 1e-13);
  EXPECT_LT(worstTableGradient<float>(v, table, 3000, rng), 4e-6);
  // On a voxel centre the table's gradient is that voxel's half difference; at the box's corner
  // g = −½, where both reads of an axis clamp to voxel 0 on one side, half of (v1 − v0) weighted ½.
  const TableVoxels<double> blend{v, &table};
  RaycastKernel<double, TableVoxels<double>, void> core(blend, nullptr);
  const auto at = [&](int x, int y, int z) { return double(v.as<std::uint8_t>()[v.index(x, y, z)]) / 255.0; };
  const auto cellGradient = [&](glm::dvec3 g) {
    const auto c = core.differenceCell(g, v.dims());
    return core.gradientFromCentralDifferences(core.voxelDifferences(c.lo), c.w);
  };
  EXPECT_NEAR(cellGradient(glm::dvec3(3.0, 2.0, 4.0)).x, (at(4, 2, 4) - at(2, 2, 4)) / 2, 1e-15);
  EXPECT_NEAR(cellGradient(glm::dvec3(-0.5, 0.0, 0.0)).x, 0.5 * (at(1, 0, 0) - at(0, 0, 0)) / 2, 1e-15);
  // Other stored types, and tables past the bound, keep the six reads.
  EXPECT_FALSE(GradientTable::suits(Volume(glm::ivec3(4), DType::UInt16)));
  EXPECT_FALSE(GradientTable::suits(Volume(glm::ivec3(4), DType::Float32)));
  EXPECT_TRUE(GradientTable::suits(v));
  EXPECT_GT(GradientTable::bytesFor(glm::ivec3(700)), GradientTable::kMaxBytes);
}

// The bricked copy the AVX2 fetch reads (voxel_bricks.h): every clamped cell (lo, hi) of
// trilinearCell, the grid's edges included, finds its 8 corners at cell q = lo + min(hi, 1)'s
// offset + {0, 1} + {0, kRowStride} + {0, kSliceStride}, with the volume's own bytes; the two
// 8-byte loads per cell stay inside the copy.
TEST(VoxelBricks, EveryClampedCellReadsItsEightCornersFromOneBrick) {
  std::mt19937 random(7);
  for (const glm::ivec3 dims : {glm::ivec3(1, 1, 1), glm::ivec3(2, 1, 3), glm::ivec3(9, 6, 5), glm::ivec3(4, 8, 3)}) {
    Volume v(dims, DType::UInt8);
    std::uint8_t* data = v.as<std::uint8_t>();
    for (std::size_t i = 0; i < v.voxelCount(); ++i) data[i] = std::uint8_t(random() & 255u);
    ASSERT_TRUE(VoxelBricks::suits(v));
    const VoxelBricks bricks(v);
    EXPECT_EQ(bricks.bytes(), VoxelBricks::bytesFor(dims));
    EXPECT_EQ(bricks.bytes() % VoxelBricks::kBrickBytes, 0u);
    int cellsChecked = 0;
    // floor(g) from −2 to n, as trilinearCell clamps it.
    for (int z = -2; z <= dims.z; ++z)
      for (int y = -2; y <= dims.y; ++y)
        for (int x = -2; x <= dims.x; ++x) {
          const glm::ivec3 i0(x, y, z);
          const glm::ivec3 lo = glm::clamp(i0, glm::ivec3(0), dims - 1),
                           hi = glm::clamp(i0 + 1, glm::ivec3(0), dims - 1);
          const glm::ivec3 q = lo + glm::min(hi, glm::ivec3(1));
          const std::size_t o = bricks.offset(q);
          ASSERT_LE(o + VoxelBricks::kSliceStride + 8, bricks.bytes());
          for (int c = 0; c < 8; ++c) {
            const glm::ivec3 bit((c & 1) != 0, (c & 2) != 0, (c & 4) != 0);
            const glm::ivec3 voxel = lo + bit * (hi - lo);
            const std::size_t at =
                o + std::size_t(bit.x + VoxelBricks::kRowStride * bit.y + VoxelBricks::kSliceStride * bit.z);
            ASSERT_EQ(bricks.data()[at], data[v.index(voxel.x, voxel.y, voxel.z)])
                << "cell lo " << lo.x << "," << lo.y << "," << lo.z << " corner " << c;
          }
          ++cellsChecked;
        }
    EXPECT_EQ(cellsChecked, (dims.x + 3) * (dims.y + 3) * (dims.z + 3));
  }
  Volume floats(glm::ivec3(2), DType::Float32);
  EXPECT_FALSE(VoxelBricks::suits(floats));
  EXPECT_GT(VoxelBricks::bytesFor(glm::ivec3(900)), VoxelBricks::kMaxBytes);
}

// The gradient table's bricks (gradient_table.h): every cell lo ∈ [0, n]³ of the widened grid
// finds its 8 entries at offset(lo) + {0, 1} + {0, kRowStride} + {0, kSliceStride}, each the
// central differences of §7 with the clamp of §1 (0 along an axis at its widened ends), and the
// 64-bit pair loads stay inside the table; the volumes' sizes put cells on every brick boundary.
TEST(GradientTable, EveryCellReadsItsEightEntriesFromOneBrick) {
  std::mt19937 random(9);
  for (const glm::ivec3 dims : {glm::ivec3(1, 1, 1), glm::ivec3(2, 1, 3), glm::ivec3(9, 6, 5), glm::ivec3(8, 9, 15)}) {
    Volume v(dims, DType::UInt8);
    std::uint8_t* data = v.as<std::uint8_t>();
    for (std::size_t i = 0; i < v.voxelCount(); ++i) data[i] = std::uint8_t(random() & 255u);
    const GradientTable table(v);
    ASSERT_EQ(table.bytes(), GradientTable::bytesFor(dims));
    EXPECT_EQ(table.bytes() % (GradientTable::kBrickWords * 4), 0u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(table.words()) % 64, 0u);
    const auto u8 = [&](glm::ivec3 i) {
      const glm::ivec3 c = glm::clamp(i, glm::ivec3(0), dims - 1);
      return int(data[v.index(c.x, c.y, c.z)]);
    };
    const auto expected = [&](glm::ivec3 a) {  // entry a: voxel a − 1
      const glm::ivec3 i = a - 1;
      return packDifferences(glm::ivec3(u8(i + glm::ivec3(1, 0, 0)) - u8(i - glm::ivec3(1, 0, 0)),
                                        u8(i + glm::ivec3(0, 1, 0)) - u8(i - glm::ivec3(0, 1, 0)),
                                        u8(i + glm::ivec3(0, 0, 1)) - u8(i - glm::ivec3(0, 0, 1))));
    };
    int cells = 0;
    for (int z = 0; z <= dims.z; ++z)
      for (int y = 0; y <= dims.y; ++y)
        for (int x = 0; x <= dims.x; ++x) {
          const glm::ivec3 lo(x, y, z);
          const std::size_t o = table.offset(lo);
          ASSERT_LE((o + GradientTable::kSliceStride + GradientTable::kRowStride + 2) * 4, table.bytes());
          for (int c = 0; c < 8; ++c) {
            const glm::ivec3 bit((c & 1) != 0, (c & 2) != 0, (c & 4) != 0);
            const std::size_t at =
                o + std::size_t(bit.x + GradientTable::kRowStride * bit.y + GradientTable::kSliceStride * bit.z);
            ASSERT_EQ(table.words()[at], expected(lo + bit)) << "cell " << x << "," << y << "," << z << " corner " << c;
            EXPECT_EQ(table.entry(lo + bit), expected(lo + bit));
          }
          ++cells;
        }
    EXPECT_EQ(cells, (dims.x + 1) * (dims.y + 1) * (dims.z + 1));
  }
}

// The macro cells' density ranges (built separably) are those of the window loop over each
// cell's voxels and border, for every stored type, NaN voxels of a float32 volume skipped.
TEST(MacroCellGrid, RangesAreTheMinAndMaxOverEachCellsWindow) {
  std::mt19937 random(11);
  std::uniform_real_distribution<float> unit(-0.1f, 1.1f);
  for (const DType type : {DType::UInt8, DType::UInt16, DType::Int16, DType::Float32}) {
    SCOPED_TRACE(toString(type));
    const glm::ivec3 dims(13, 6, 9);
    Volume v(dims, type);
    if (type == DType::Int16 || type == DType::Float32) v.setValueRange(0.2f, 0.8f);
    for (int z = 0; z < dims.z; ++z)
      for (int y = 0; y < dims.y; ++y)
        for (int x = 0; x < dims.x; ++x) v.setDensity(x, y, z, unit(random));
    if (type == DType::Float32) v.as<float>()[v.index(3, 2, 4)] = std::nanf("");
    const MacroCellGrid cells(v);
    const glm::ivec3 c = cells.cellDims();
    const int B = MacroCellGrid::kCellSize;
    ASSERT_EQ(cells.ranges().size(), std::size_t(c.x * c.y * c.z));
    for (int cz = 0; cz < c.z; ++cz)
      for (int cy = 0; cy < c.y; ++cy)
        for (int cx = 0; cx < c.x; ++cx) {
          float lo = 1.0f, hi = 0.0f;
          for (int z = std::max(0, cz * B - 2); z <= std::min(dims.z - 1, (cz + 1) * B + 1); ++z)
            for (int y = std::max(0, cy * B - 2); y <= std::min(dims.y - 1, (cy + 1) * B + 1); ++y)
              for (int x = std::max(0, cx * B - 2); x <= std::min(dims.x - 1, (cx + 1) * B + 1); ++x) {
                const float d = std::clamp(v.density(x, y, z), 0.0f, 1.0f);
                lo = std::min(lo, d);
                hi = std::max(hi, d);
              }
          const glm::vec2 r = cells.ranges()[std::size_t(cx + c.x * (cy + c.y * cz))];
          ASSERT_EQ(r.x, lo) << cx << "," << cy << "," << cz;
          ASSERT_EQ(r.y, hi) << cx << "," << cy << "," << cz;
        }
  }
}

}  // namespace
}  // namespace vvrt
