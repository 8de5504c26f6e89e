// ctest-labels: unit
// Builtin volumes (procedural.h): each generator checked against the property that defines it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/procedural.h"

namespace vvrt {
namespace {

constexpr double kPi = 3.14159265358979323846;

// World coordinate of voxel centre i along an axis of n voxels in a box whose largest side has
// maxN voxels (RENDERING.md §1, spacing 1).
double worldCoord(int i, int n, int maxN) { return ((i + 0.5) / n - 0.5) * double(n) / double(maxN); }

TEST(Builtins, ListsTheFiveWithDescriptions) {
  std::vector<std::string> names;
  for (const BuiltinInfo& info : builtinVolumes()) {
    names.push_back(info.name);
    EXPECT_FALSE(info.description.empty()) << info.name;
    EXPECT_EQ(info.description.find('\n'), std::string::npos) << info.name;
    EXPECT_GE(info.defaultDims.x, 1) << info.name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"marschner-lobb", "sphere", "shells", "buckyball", "head-phantom"}));
}

TEST(Builtins, DefaultsNameTypeAndBytes) {
  const struct {
    const char* name;
    DType type;
    glm::ivec3 dims;
  } expected[] = {{"marschner-lobb", DType::Float32, glm::ivec3(64)},
                  {"sphere", DType::UInt8, glm::ivec3(64)},
                  {"shells", DType::UInt8, glm::ivec3(64)},
                  {"buckyball", DType::UInt8, glm::ivec3(64)},
                  {"head-phantom", DType::UInt16, glm::ivec3(128)}};
  for (const auto& e : expected) {
    const Volume v = makeBuiltinVolume(e.name);
    EXPECT_EQ(v.name, std::string("builtin:") + e.name);
    EXPECT_EQ(v.dtype(), e.type) << e.name;
    EXPECT_EQ(v.dims(), e.dims) << e.name;
    EXPECT_EQ(v.spacing(), glm::vec3(1.0f)) << e.name;
    EXPECT_EQ(v.bytes(), std::size_t(e.dims.x) * std::size_t(e.dims.y) * std::size_t(e.dims.z) * bytesPerVoxel(e.type))
        << e.name;
    ASSERT_EQ(v.histogram().size(), 256u) << e.name;
    EXPECT_EQ(std::accumulate(v.histogram().begin(), v.histogram().end(), std::uint64_t(0)), v.voxelCount()) << e.name;
    EXPECT_GT(v.histogram()[0], 0u) << e.name;  // every builtin has empty space (or a zero of ML)
  }
}

TEST(Builtins, BytesMatchDimsForOddDims) {
  for (const BuiltinInfo& info : builtinVolumes()) {
    const Volume v = makeBuiltinVolume(info.name, {7, 5, 3});
    EXPECT_EQ(v.dims(), glm::ivec3(7, 5, 3));
    EXPECT_EQ(v.bytes(), 105u * bytesPerVoxel(v.dtype())) << info.name;
  }
}

TEST(Builtins, ZeroComponentTakesTheDefault) {
  const Volume v = makeBuiltinVolume("sphere", {0, 0, 8});
  EXPECT_EQ(v.dims(), glm::ivec3(64, 64, 8));
}

TEST(Builtins, AcceptsThePrefixedName) {
  EXPECT_EQ(makeBuiltinVolume("builtin:sphere", glm::ivec3(4)).name, "builtin:sphere");
}

TEST(Builtins, TinyAndThinDimsWork) {
  for (const BuiltinInfo& info : builtinVolumes()) {
    for (const glm::ivec3 dims :
         {glm::ivec3(1, 1, 1), glm::ivec3(4096, 1, 1), glm::ivec3(1, 1, 4096), glm::ivec3(2, 3, 1)}) {
      const Volume v = makeBuiltinVolume(info.name, dims);
      ASSERT_EQ(v.dims(), dims) << info.name;
      EXPECT_EQ(v.bytes(), v.voxelCount() * bytesPerVoxel(v.dtype())) << info.name;
      EXPECT_EQ(std::accumulate(v.histogram().begin(), v.histogram().end(), std::uint64_t(0)), v.voxelCount());
      for (int z = 0; z < dims.z; ++z)
        for (int x = 0; x < dims.x; ++x) {
          const float d = v.density(x, 0, z);
          ASSERT_TRUE(d >= 0.0f && d <= 1.0f) << info.name << " " << x << "," << z;
        }
    }
  }
}

TEST(Builtins, NegativeDimsThrowVolumeError) { EXPECT_THROW(makeBuiltinVolume("sphere", {-1, 4, 4}), VolumeError); }

TEST(Builtins, UnknownNameThrowsListingTheKnownOnes) {
  try {
    makeBuiltinVolume("teapot");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("teapot"), std::string::npos) << message;
    for (const BuiltinInfo& info : builtinVolumes()) EXPECT_NE(message.find(info.name), std::string::npos) << message;
  }
}

TEST(Builtins, Deterministic) {
  for (const BuiltinInfo& info : builtinVolumes()) {
    const Volume a = makeBuiltinVolume(info.name, glm::ivec3(24, 20, 17));
    const Volume b = makeBuiltinVolume(info.name, glm::ivec3(24, 20, 17));
    ASSERT_EQ(a.bytes(), b.bytes());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.bytes()), 0) << info.name;
  }
}

// ---- marschner-lobb ---------------------------------------------------------------------------
double marschnerLobb(double x, double y, double z) {
  const double fM = 6.0, alpha = 0.25;
  const double rhoR = std::cos(2.0 * kPi * fM * std::cos(kPi * std::sqrt(x * x + y * y) / 2.0));
  return (1.0 - std::sin(kPi * z / 2.0) + alpha * (1.0 + rhoR)) / (2.0 * (1.0 + alpha));
}

TEST(BuiltinMarschnerLobb, MatchesTheFormulaAtVoxelCentres) {
  const Volume v = makeBuiltinVolume("marschner-lobb");
  ASSERT_EQ(v.dtype(), DType::Float32);
  EXPECT_EQ(v.valueRange(), glm::vec2(0.0f, 1.0f));
  const int n = 64;
  const glm::ivec3 probes[] = {{0, 0, 0}, {63, 63, 63}, {32, 32, 32}, {10, 20, 30}, {5, 40, 17}, {63, 0, 31}};
  for (const glm::ivec3 p : probes) {
    // [-1,1]^3 at voxel centres: (2i + 1)/n − 1.
    const double expected =
        marschnerLobb((2.0 * p.x + 1.0) / n - 1.0, (2.0 * p.y + 1.0) / n - 1.0, (2.0 * p.z + 1.0) / n - 1.0);
    const float stored = v.as<float>()[v.index(p.x, p.y, p.z)];
    EXPECT_NEAR(stored, expected, 1e-6) << p.x << "," << p.y << "," << p.z;
    EXPECT_NEAR(v.density(p.x, p.y, p.z), expected, 1e-6);
  }
}

TEST(BuiltinMarschnerLobb, StaysInTheUnitInterval) {
  const Volume v = makeBuiltinVolume("marschner-lobb");
  const float* values = v.as<float>();
  const auto [lo, hi] = std::minmax_element(values, values + v.voxelCount());
  EXPECT_GE(*lo, 0.0f);
  EXPECT_LE(*hi, 1.0f);
  EXPECT_LT(*lo, 0.05f);  // the signal spans nearly all of it
  EXPECT_GT(*hi, 0.95f);
}

TEST(BuiltinMarschnerLobb, NonCubicDimsKeepTheWorldBox) {
  // 32×16×8: the box is 1 × 0.5 × 0.25, so ML is sampled on [-1,1]×[-0.5,0.5]×[-0.25,0.25].
  const Volume v = makeBuiltinVolume("marschner-lobb", {32, 16, 8});
  for (const glm::ivec3 p : {glm::ivec3(0, 0, 0), glm::ivec3(31, 15, 7), glm::ivec3(9, 4, 6)}) {
    const double expected =
        marschnerLobb(2.0 * worldCoord(p.x, 32, 32), 2.0 * worldCoord(p.y, 16, 32), 2.0 * worldCoord(p.z, 8, 32));
    EXPECT_NEAR(v.as<float>()[v.index(p.x, p.y, p.z)], expected, 1e-6);
  }
}

// ---- sphere and shells ------------------------------------------------------------------------
TEST(BuiltinSphere, CentreIsOneCornerIsZero) {
  const Volume v = makeBuiltinVolume("sphere");
  EXPECT_EQ(v.density(32, 32, 32), 1.0f);
  EXPECT_EQ(v.density(31, 31, 31), 1.0f);
  EXPECT_EQ(v.density(0, 0, 0), 0.0f);
  EXPECT_EQ(v.density(63, 63, 63), 0.0f);
  EXPECT_EQ(v.density(0, 32, 32), 0.0f);  // r ≈ 0.49 > 0.4
}

TEST(BuiltinSphere, VolumeMatchesTheAnalyticOne) {
  for (int n : {64, 65, 100}) {
    const Volume v = makeBuiltinVolume("sphere", glm::ivec3(n));
    const auto* values = v.as<std::uint8_t>();
    const auto inside = std::count_if(values, values + v.voxelCount(), [](std::uint8_t x) { return x > 127; });
    const double expected = 4.0 / 3.0 * kPi * std::pow(0.4, 3) * std::pow(double(n), 3);
    EXPECT_NEAR(double(inside) / expected, 1.0, 0.02) << n;
    // The box filter conserves mass: the sum of densities is the volume too, more closely.
    double mass = 0.0;
    for (std::size_t i = 0; i < v.voxelCount(); ++i) mass += values[i] / 255.0;
    EXPECT_NEAR(mass / expected, 1.0, 0.01) << n;
  }
}

TEST(BuiltinSphere, EdgeIsAFewVoxelsWideAndMonotone) {
  // Along the x axis of a 65³ grid (voxel centres at (i − 32)/65): the density falls from 1 to 0
  // monotonically, through 0.5 at r = 0.4 (i = 58), within a few voxels.
  const Volume v = makeBuiltinVolume("sphere", glm::ivec3(65));
  int partial = 0;
  for (int x = 32; x < 65; ++x) {
    const float d = v.density(x, 32, 32);
    if (d > 0.0f && d < 1.0f) ++partial;
    if (x > 32) {
      EXPECT_LE(d, v.density(x - 1, 32, 32)) << x;
    }
  }
  EXPECT_GE(partial, 1);
  EXPECT_LE(partial, 3);
  EXPECT_NEAR(v.density(58, 32, 32), 0.5f, 0.5f / 255.0f + 1e-6f);  // exactly on the surface
}

TEST(BuiltinShells, DensitiesAtShellMiddlesAndGaps) {
  // 65³: the row through the centre has x = (i − 32)/65 exactly. Shells (0.3, 0.6, 0.9) span
  // r in [0.36, 0.44], [0.22, 0.30], [0.08, 0.16].
  const Volume v = makeBuiltinVolume("shells", glm::ivec3(65));
  const float tolerance = 0.5f / 255.0f + 1e-6f;
  EXPECT_NEAR(v.density(58, 32, 32), 0.3f, tolerance);  // r = 0.400, outer shell
  EXPECT_NEAR(v.density(49, 32, 32), 0.6f, tolerance);  // r = 0.262
  EXPECT_NEAR(v.density(40, 32, 32), 0.9f, tolerance);  // r = 0.123, inner shell
  EXPECT_EQ(v.density(32, 32, 32), 0.0f);               // centre
  EXPECT_EQ(v.density(44, 32, 32), 0.0f);               // r = 0.185, between shells
  EXPECT_EQ(v.density(32, 32, 64), 0.0f);               // r = 0.49, outside
  EXPECT_NEAR(v.density(32, 6, 32), 0.3f, tolerance);   // the same in every direction
  EXPECT_NEAR(v.density(32, 32, 23), 0.9f, tolerance);
}

// ---- buckyball --------------------------------------------------------------------------------
TEST(BuiltinBuckyball, VerticesFormATruncatedIcosahedron) {
  const std::vector<glm::dvec3> vertices = truncatedIcosahedronVertices();
  ASSERT_EQ(vertices.size(), 60u);
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const double radius = std::sqrt(1.0 + 9.0 * phi * phi);
  double closest = 1e9;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    EXPECT_NEAR(glm::length(vertices[i]), radius, 1e-12) << i;
    for (std::size_t j = i + 1; j < vertices.size(); ++j)
      closest = std::min(closest, glm::distance(vertices[i], vertices[j]));
  }
  EXPECT_NEAR(closest, 2.0, 1e-12);  // distinct, and no two closer than an edge

  const auto edges = truncatedIcosahedronEdges(vertices);
  ASSERT_EQ(edges.size(), 90u);
  std::vector<int> degree(60, 0);
  for (const auto& [i, j] : edges) {
    EXPECT_NEAR(glm::distance(vertices[std::size_t(i)], vertices[std::size_t(j)]), 2.0, 1e-12);
    ++degree[std::size_t(i)];
    ++degree[std::size_t(j)];
  }
  for (int d : degree) EXPECT_EQ(d, 3);
  EXPECT_EQ(60 - 90 + 32, 2);  // Euler: V − E + F with 12 pentagons and 20 hexagons
}

// Plateaus of voxels that are ≥ all 26 neighbours (and not in the empty background), grouped
// into connected components: one per maximum of the underlying field, whatever the rounding.
std::vector<glm::dvec3> localMaxima(const Volume& v, float threshold) {
  const glm::ivec3 n = v.dims();
  std::vector<char> isMax(v.voxelCount(), 0);
  for (int z = 1; z < n.z - 1; ++z)
    for (int y = 1; y < n.y - 1; ++y)
      for (int x = 1; x < n.x - 1; ++x) {
        const float d = v.density(x, y, z);
        if (d <= threshold) continue;
        bool peak = true;
        for (int dz = -1; dz <= 1 && peak; ++dz)
          for (int dy = -1; dy <= 1 && peak; ++dy)
            for (int dx = -1; dx <= 1 && peak; ++dx)
              if (v.density(x + dx, y + dy, z + dz) > d) peak = false;
        isMax[v.index(x, y, z)] = peak;
      }
  std::vector<glm::dvec3> centroids;
  std::vector<glm::ivec3> stack;
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y)
      for (int x = 0; x < n.x; ++x) {
        if (!isMax[v.index(x, y, z)]) continue;
        glm::dvec3 sum(0.0);
        int count = 0;
        stack.push_back({x, y, z});
        isMax[v.index(x, y, z)] = 0;
        while (!stack.empty()) {
          const glm::ivec3 p = stack.back();
          stack.pop_back();
          sum += glm::dvec3(p);
          ++count;
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                const glm::ivec3 q = p + glm::ivec3(dx, dy, dz);
                if (glm::any(glm::lessThan(q, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(q, n))) continue;
                if (!isMax[v.index(q.x, q.y, q.z)]) continue;
                isMax[v.index(q.x, q.y, q.z)] = 0;
                stack.push_back(q);
              }
        }
        centroids.push_back(sum / double(count));
      }
  return centroids;
}

TEST(BuiltinBuckyball, HasSixtyAtomsOnASphere) {
  for (int n : {64, 48}) {
    const Volume v = makeBuiltinVolume("buckyball", glm::ivec3(n));
    const std::vector<glm::dvec3> maxima = localMaxima(v, 0.5f);
    ASSERT_EQ(maxima.size(), 60u) << n;
    // The atoms all lie at the cage's circumradius, inside the box with a margin.
    std::vector<double> radii;
    for (const glm::dvec3& m : maxima) radii.push_back(glm::length(m - glm::dvec3((n - 1) / 2.0)));
    const auto [lo, hi] = std::minmax_element(radii.begin(), radii.end());
    EXPECT_LT(*hi - *lo, 1.5) << n;  // voxels
    EXPECT_LT(*hi, 0.42 * n) << n;
    // Nothing touches the faces of the box.
    float border = 0.0f;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        border = std::max({border, v.density(0, a, b), v.density(n - 1, a, b), v.density(a, 0, b),
                           v.density(a, n - 1, b), v.density(a, b, 0), v.density(a, b, n - 1)});
    EXPECT_EQ(border, 0.0f) << n;
  }
}

TEST(BuiltinBuckyball, BondsAreFainterThanAtoms) {
  // Midway between two bonded atoms the density is well below an atom's but above empty space.
  const std::vector<glm::dvec3> vertices = truncatedIcosahedronVertices();
  const auto edges = truncatedIcosahedronEdges(vertices);
  const Volume v = makeBuiltinVolume("buckyball", glm::ivec3(65));
  const double scale = 0.36 / glm::length(vertices[0]);  // the cage's circumradius, world units
  auto voxelAt = [&](glm::dvec3 world) { return glm::ivec3(glm::round(world * 65.0 + 32.0)); };
  const glm::dvec3 a = vertices[std::size_t(edges[0].first)] * scale;
  const glm::dvec3 b = vertices[std::size_t(edges[0].second)] * scale;
  const glm::ivec3 pa = voxelAt(a), pm = voxelAt((a + b) / 2.0);
  EXPECT_GT(v.density(pa.x, pa.y, pa.z), 0.8f);
  EXPECT_GT(v.density(pm.x, pm.y, pm.z), 0.15f);
  EXPECT_LT(v.density(pm.x, pm.y, pm.z), 0.6f);
  EXPECT_EQ(v.density(32, 32, 32), 0.0f);  // the cage is hollow
}

// ---- head-phantom -----------------------------------------------------------------------------
// Density at the voxel nearest to a point of the phantom's [-1,1]^3.
float phantomAt(const Volume& v, double x, double y, double z) {
  const int n = v.dims().x;
  auto index = [n](double c) { return std::clamp(int(std::floor((c + 1.0) / 2.0 * n)), 0, n - 1); };
  return v.density(index(x), index(y), index(z));
}

TEST(BuiltinHeadPhantom, SymmetricWhereSheppLoganIs) {
  // Skull and brain are centred on x = 0 and z = 0; every other ellipsoid lies within
  // |z| < 0.6. Above and below that, the phantom is left–right and top–bottom symmetric.
  const Volume v = makeBuiltinVolume("head-phantom");
  ASSERT_EQ(v.dtype(), DType::UInt16);
  const int n = 128;
  const auto* values = v.as<std::uint16_t>();
  int checkedSlices = 0, nonEmpty = 0;
  for (int z = 0; z < n; ++z) {
    const double pz = (2.0 * z + 1.0) / n - 1.0;
    if (std::abs(pz) < 0.65) continue;
    ++checkedSlices;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::uint16_t here = values[v.index(x, y, z)];
        nonEmpty += here > 0;
        ASSERT_EQ(here, values[v.index(n - 1 - x, y, z)]) << x << "," << y << "," << z;
        ASSERT_EQ(here, values[v.index(x, y, n - 1 - z)]) << x << "," << y << "," << z;
      }
  }
  EXPECT_GT(checkedSlices, 20);
  EXPECT_GT(nonEmpty, 1000);
}

TEST(BuiltinHeadPhantom, ModifiedSheppLoganValues) {
  const Volume v = makeBuiltinVolume("head-phantom");
  EXPECT_EQ(phantomAt(v, 0.0, 0.0, 0.95), 0.0f);             // outside the head
  EXPECT_NEAR(phantomAt(v, 0.45, 0.0, 0.0), 0.2f, 0.015f);   // brain: 1 − 0.8 (± shading)
  EXPECT_NEAR(phantomAt(v, 0.22, 0.0, 0.0), 0.0f, 0.002f);   // right ventricle: 1 − 0.8 − 0.2
  EXPECT_NEAR(phantomAt(v, 0.0, 0.35, -0.15), 0.3f, 0.02f);  // ellipsoid e: brain + 0.1
  // Skull (density 1) reaches the top of the range; nothing exceeds it.
  const auto* values = v.as<std::uint16_t>();
  EXPECT_EQ(*std::max_element(values, values + v.voxelCount()), 65535);
  EXPECT_EQ(v.histogram()[255] > 0, true);
}

}  // namespace
}  // namespace vvrt
