// ctest-labels: unit gl
// ctest-slow: TeachingSceneGl.PrintsFrameTimes TeachingSceneBench.BundledMriGeometryFrameTimes
// The teaching scene's geometry: the unit meshes (CPU), the GeometryList built from a traced
// virtual screen (CPU), the ray animation (CPU), and the geometry pass on OSMesa: a sample's
// sphere shows its TF colour under the documented shading and writes its own depth; the grid,
// grey box and virtual camera draw without GL errors; the animation shows nothing at t = 0 and
// everything at the end; sequential mode grows pixel after pixel. Also prints build and frame
// times (no timing assertion but a generous one on the CPU build of 10^5 samples) and writes
// PNGs of the scene to the build folder. Cylinder impostors against the analytic cylinder and
// against the meshes they replaced; thin rays shaded as round cylinders; the hidden-sphere culling
// leaves the picture unchanged to the bit; unchanged instances are not re-uploaded, changed ones
// are. TeachingSceneBench (skipped unless VVRT_TEACHING_BENCH is set) times the bundled MRI's
// scene for docs/performance.md.
#include <gtest/gtest.h>

#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/engine/gl/gl_context.h"
#include "vvrt/engine/gl/gl_log.h"
#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/engine/render/geometry_pass.h"
#include "vvrt/engine/render/mesh.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/engine/scene/ray_animation.h"
#include "vvrt/engine/scene/scene_export.h"
#include "vvrt/engine/scene/scene_shapes.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/raycast/gltf_export.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/test_output.h"

namespace vvrt::engine {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

const glm::vec3 kBackground(0.13f, 0.14f, 0.17f);

// ---- a traced virtual screen ------------------------------------------------------------------

// Three shells of density 0.3 / 0.6 / 0.9 coloured red / green / blue, so that neighbouring
// samples differ and a sphere's colour says which one it is.
TransferFunction shellColours() {
  return TransferFunction({{0.0f, {0.2f, 0.2f, 0.22f, 0.0f}},
                           {0.2f, {0.2f, 0.2f, 0.22f, 0.0f}},
                           {0.3f, {0.95f, 0.25f, 0.15f, 0.15f}},
                           {0.6f, {0.2f, 0.85f, 0.3f, 0.3f}},
                           {0.9f, {0.25f, 0.4f, 1.0f, 0.8f}},
                           {1.0f, {0.25f, 0.4f, 1.0f, 0.8f}}});
}

struct Traced {
  Scene scene;
  Volume volume;
  std::vector<RayRecord> rays;
  TeachingSceneInput input() const { return {scene, volume.worldExtent(), rays}; }
  std::size_t sampleCount() const {
    return std::accumulate(rays.begin(), rays.end(), std::size_t(0),
                           [](std::size_t n, const RayRecord& r) { return n + r.samples.size(); });
  }
};

// FOV 30 (not VVRT's 45) so that the inner rays of a 4×4 screen cross the middle (green) shell.
Traced traceScreen(const std::string& builtin, int dims, int width, int height, float stepVoxels,
                   bool earlyTermination = false, float fovDegrees = 30.0f) {
  Traced t;
  t.volume = makeBuiltinVolume(builtin, glm::ivec3(dims));
  t.scene.transferFunction = shellColours();
  t.scene.render.stepVoxels = stepVoxels;
  t.scene.render.earlyTermination = earlyTermination;
  t.scene.render.opacityCutoff = 0.6f;
  t.scene.render.background = glm::vec3(0.68f);
  t.scene.virtualScreen.width = width;
  t.scene.virtualScreen.height = height;
  t.scene.virtualScreen.camera.fovDegrees = fovDegrees;
  const Tracer tracer(t.volume, t.scene.transferFunction, t.scene.render, t.scene.model);
  t.rays = tracer.traceScreen(t.scene.virtualScreen.camera, width, height);
  return t;
}

const Traced& smallScreen() {
  static const Traced traced = traceScreen("shells", 32, 4, 4, 3.0f);
  return traced;
}

// An observer beside and above the virtual camera, looking across the rays at the volume.
View observerView(glm::ivec2 size) {
  return pinholeView(glm::vec3(2.4f, 1.5f, 3.4f), glm::vec3(0.0f, 0.05f, 0.85f), glm::vec3(0, 1, 0), 45.0f, size);
}

// ---- projection -------------------------------------------------------------------------------

struct Projected {
  glm::vec2 pixel;  // continuous, x right, y down from the top
  float eyeDepth;   // −z in eye space
  bool inFront;
};

Projected project(const View& view, glm::vec3 world) {
  const glm::vec4 eye = view.view * glm::vec4(world, 1.0f);
  const glm::vec4 clip = view.projection * eye;
  Projected p;
  p.inFront = clip.w > 0.0f;
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  const float w = float(view.viewport.z), h = float(view.viewport.w);
  p.pixel = glm::vec2((ndc.x * 0.5f + 0.5f) * w, h - (ndc.y * 0.5f + 0.5f) * h);
  p.eyeDepth = -eye.z;
  return p;
}

// Pixels per world unit at eye depth z.
float pixelsPerUnit(const View& view, float eyeDepth) {
  return view.projection[1][1] * float(view.viewport.w) * 0.5f / eyeDepth;
}

// Eye depth from a window depth in [0,1] (glm::perspective's near/far).
float linearDepth(float windowDepth, float zNear, float zFar) {
  const float ndc = 2.0f * windowDepth - 1.0f;
  return 2.0f * zNear * zFar / (zFar + zNear - ndc * (zFar - zNear));
}

float segmentDistance(glm::vec2 p, glm::vec2 a, glm::vec2 b, float& along) {
  const glm::vec2 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  along = len2 > 0.0f ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
  return glm::length(p - (a + along * ab));
}

// ---- GL fixture -------------------------------------------------------------------------------

struct Rendered {
  glm::ivec2 size{0};
  std::vector<std::uint8_t> rgb;  // top row first
  std::vector<float> depth;       // GL order: bottom row first
  glm::vec3 colourAt(int x, int yTop) const {
    const std::size_t i = (std::size_t(yTop) * std::size_t(size.x) + std::size_t(x)) * 3;
    return glm::vec3(rgb[i], rgb[i + 1], rgb[i + 2]) / 255.0f;
  }
  float depthAt(int x, int yTop) const {
    return depth[std::size_t(size.y - 1 - yTop) * std::size_t(size.x) + std::size_t(x)];
  }
};

class TeachingSceneGl : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string error;
    context_ = gl::createContext(gl::ContextKind::OSMesa, {64, 64}, "teaching scene", error);
    if (!context_) {
      contextError_ = error;
      return;
    }
    pass_ = std::make_unique<GeometryPass>();
  }
  static void TearDownTestSuite() {
    pass_.reset();  // before its context
    context_.reset();
  }
  void SetUp() override { ASSERT_NE(context_, nullptr) << contextError_; }

  // For the tests that compare the plain shading with the analytic one: the contrasting rim off
  // while it lives (the pass is shared by the suite).
  struct PlainShading {
    PlainShading() { pass_->shading().contrastRim = 0.0f; }
    ~PlainShading() { pass_->shading().contrastRim = 1.0f; }
    PlainShading(const PlainShading&) = delete;
    PlainShading& operator=(const PlainShading&) = delete;
  };

  static Rendered render(const GeometryList& list, const View& view, bool readDepth = true) {
    const glm::ivec2 size(view.viewport.z, view.viewport.w);
    gl::Framebuffer target(size);
    EXPECT_TRUE(target.ready()) << target.error();
    target.bind();
    glClearColor(kBackground.x, kBackground.y, kBackground.z, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    pass_->draw(list, view);
    Rendered r;
    r.size = size;
    r.rgb = target.readPixelsRgb8();
    if (readDepth) {
      r.depth.resize(std::size_t(size.x) * std::size_t(size.y));
      glPixelStorei(GL_PACK_ALIGNMENT, 4);
      glReadPixels(0, 0, size.x, size.y, GL_DEPTH_COMPONENT, GL_FLOAT, r.depth.data());
    }
    gl::Framebuffer::bindDefault();
    return r;
  }

  static void writePng(const Rendered& r, const std::string& name) {
    const std::string path = (test::outputDir("engine") / name).string();
    writePngRgb8(path, r.size.x, r.size.y, r.rgb);
    std::cout << "wrote " << path << "\n";
  }

  static std::unique_ptr<gl::GlContext> context_;
  static std::string contextError_;
  static std::unique_ptr<GeometryPass> pass_;
};
std::unique_ptr<gl::GlContext> TeachingSceneGl::context_;
std::string TeachingSceneGl::contextError_;
std::unique_ptr<GeometryPass> TeachingSceneGl::pass_;

// ---- meshes (CPU) -----------------------------------------------------------------------------

TEST(Mesh, TrianglesWindCounterClockwiseAroundTheirNormals) {
  for (const MeshData& m : {makeCylinderMesh(16), makeSphereMesh(12, 8), makeQuadMesh(), makeBoxMesh()}) {
    ASSERT_EQ(m.topology, MeshTopology::Triangles);
    ASSERT_EQ(m.indices.size() % 3, 0u);
    ASSERT_EQ(m.positions.size(), m.normals.size());
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
      const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                      c = m.positions[m.indices[t + 2]];
      const glm::vec3 n = m.normals[m.indices[t]] + m.normals[m.indices[t + 1]] + m.normals[m.indices[t + 2]];
      const glm::vec3 face = glm::cross(b - a, c - a);
      ASSERT_GT(glm::length(face), 0.0f) << "degenerate triangle " << t / 3;
      EXPECT_GT(glm::dot(face, n), 0.0f) << "triangle " << t / 3 << " winds against its normals";
    }
  }
}

TEST(Mesh, UnitShapesHaveTheirDocumentedExtents) {
  const MeshData cylinder = makeCylinderMesh(16);
  for (const glm::vec3& p : cylinder.positions) {
    EXPECT_TRUE(p.z == 0.0f || p.z == 1.0f);
    EXPECT_LE(glm::length(glm::vec2(p)), 1.0f + 1e-6f);
  }
  const MeshData sphere = makeSphereMesh(12, 8);
  for (const glm::vec3& p : sphere.positions) EXPECT_NEAR(glm::length(p), 1.0f, 1e-6f);
  // 12 × 8 UV sphere: 12·(8−2)·2 quads' triangles plus 2·12 at the poles.
  EXPECT_EQ(sphere.indices.size() / 3, 168u);
  const MeshData edges = makeBoxEdgesMesh();
  EXPECT_EQ(edges.topology, MeshTopology::Lines);
  EXPECT_EQ(edges.indices.size(), 24u);
  for (std::size_t i = 0; i < edges.indices.size(); i += 2) {
    // Each edge joins corners that differ along exactly one axis.
    const glm::vec3 d = glm::abs(edges.positions[edges.indices[i]] - edges.positions[edges.indices[i + 1]]);
    EXPECT_FLOAT_EQ(d.x + d.y + d.z, 2.0f);
  }
  const MeshData grid = makeGridMesh(GeometryList::kGridCells);
  EXPECT_EQ(grid.indices.size(), std::size_t(4 * (GeometryList::kGridCells + 1)));
  for (const glm::vec3& p : grid.positions) EXPECT_EQ(p.y, 0.0f);
}

// ---- the scene's geometry (CPU) ---------------------------------------------------------------

TEST(TeachingScene, InstancesFollowTheRaysAndOptions) {
  const Traced t = traceScreen("shells", 32, 4, 4, 3.0f, false, 45.0f);  // the corner rays miss
  const std::size_t samples = t.sampleCount();
  ASSERT_GT(samples, 20u);
  std::size_t hits = 0;
  for (const RayRecord& r : t.rays) hits += r.hitBox ? 1 : 0;
  ASSERT_GT(hits, 0u);
  ASSERT_LT(hits, t.rays.size()) << "the test wants some rays that miss";

  TeachingSceneOptions options;
  GeometryList list = buildTeachingScene(t.input(), options);
  EXPECT_EQ(list.spheres.size(), samples);
  // A hit: before, inside, after (no early termination); a miss: one section; + the lens.
  EXPECT_EQ(list.cylinders.size(), 3 * hits + (t.rays.size() - hits) + 1);
  EXPECT_EQ(list.quads.size(), 16u);
  EXPECT_TRUE(list.boxes.size() == 1u) << "the camera body only: the preview shows the volume";
  EXPECT_EQ(list.grids.size(), 1u);
  EXPECT_EQ(list.boxEdges.size(), 2u);  // the volume's box and the frustum

  // Every sample sphere sits at its record's position: in its TF colour when the TF gives it
  // opacity, as a translucent ghost when it contributes nothing.
  const TeachingSceneOptions defaults;
  std::size_t k = 0, ghosts = 0;
  for (const RayRecord& r : t.rays) {
    for (const SampleRecord& s : r.samples) {
      ASSERT_LT(k, list.spheres.size());
      EXPECT_EQ(list.spheres[k].centre, s.position);
      if (s.tfColor.w > 0.0f) {
        EXPECT_EQ(list.spheres[k].colour, glm::vec4(glm::clamp(glm::vec3(s.tfColor), 0.0f, 1.0f), 1.0f));
        EXPECT_NEAR(list.spheres[k].radius, 0.05f / 3.0f, 1e-7f);
      } else {
        ++ghosts;
        EXPECT_EQ(list.spheres[k].colour, defaults.emptySampleColour);
        EXPECT_NEAR(list.spheres[k].radius, 0.05f / 3.0f * defaults.emptySampleScale, 1e-7f);
      }
      ++k;
    }
  }
  EXPECT_GT(ghosts, 0u) << "the shells volume has empty gaps along the rays";
  // Screen quads: the pixel's colour at the screen opacity, centred on the pixel's ray.
  const VirtualScreen& vs = t.scene.virtualScreen;
  for (int py = 0; py < 4; ++py) {
    for (int px = 0; px < 4; ++px) {
      const RayRecord& r = t.rays[std::size_t(py * 4 + px)];
      const MeshInstance& q = list.quads[std::size_t(py * 4 + px)];
      EXPECT_FLOAT_EQ(q.colour.w, 0.8f);
      const glm::vec3 centre(q.transform[3]);
      const glm::vec3 toCentre = glm::normalize(centre - r.origin);
      EXPECT_NEAR(glm::dot(toCentre, r.direction), 1.0f, 1e-5f) << px << "," << py;
      const glm::vec3 F = glm::normalize(vs.camera.target - vs.camera.eye);
      EXPECT_NEAR(glm::dot(centre - vs.camera.eye, F), vs.screenDistance, 1e-5f);
    }
  }

  // Preview off: the grey box appears, translucent.
  options.showPreview = false;
  list = buildTeachingScene(t.input(), options);
  ASSERT_EQ(list.boxes.size(), 2u);
  EXPECT_LT(list.boxes[1].colour.w, 1.0f);

  // Misses hidden: one cylinder per hit section only.
  options.hideMissedRays = true;
  list = buildTeachingScene(t.input(), options);
  EXPECT_EQ(list.cylinders.size(), 3 * hits + 1);

  // A selected pixel: only its ray and samples, and an outline on its quad.
  std::size_t selected = 0;
  while (!t.rays[selected].hitBox) ++selected;
  options.selectedPixel = glm::ivec2(int(selected % 4), int(selected / 4));
  list = buildTeachingScene(t.input(), options);
  EXPECT_EQ(list.spheres.size(), t.rays[selected].samples.size());
  EXPECT_EQ(list.cylinders.size(), 3u + 1u);
  EXPECT_EQ(list.boxEdges.size(), 3u);
  EXPECT_EQ(list.quads.size(), 16u) << "the screen still shows the whole image";
}

// The export (scene_export.h) read back through our own glTF loader: every pixel's quad in its
// colour (stored linear, as glTF wants), every sample and ray piece placed (the loader expands
// EXT_mesh_gpu_instancing), the box and the camera body; the frustum, box edges and grid as lines.
TEST(TeachingSceneExport, EveryPixelSampleAndRayReadsBackInItsColour) {
  const Traced t = traceScreen("shells", 32, 4, 4, 3.0f, false, 45.0f);
  TeachingSceneOptions options;
  options.showPreview = false;  // the export's box
  const GeometryList list = buildTeachingScene(t.input(), options);
  ASSERT_EQ(list.quads.size(), 16u);
  ASSERT_EQ(list.boxes.size(), 2u);  // the grey box and the camera body
  auto unitTriangles = [](GltfShape shape) {
    GltfExport one;
    one.addInstances("one", shape, {GltfTrs{}}, glm::vec4(1.0f), true);
    return one.counts().triangles;
  };
  std::size_t cylinders = 0;
  for (const auto* family : {&list.cylinders, &list.hazeCylinders})
    for (const CylinderInstance& c : *family) cylinders += glm::length(c.end - c.start) > 0.0f ? 1 : 0;
  GltfExport out;
  addTeachingScene(list, {}, out);
  const GltfExportCounts n = out.counts();
  EXPECT_EQ(n.instances, list.spheres.size() + cylinders);
  const std::size_t gridSegments = makeGridMesh(GeometryList::kGridCells).indices.size() / 2;
  EXPECT_EQ(n.lineSegments, gridSegments * list.grids.size() + 12 * list.boxEdges.size());
  const std::string glb = out.glb();
  const MeshAsset back =
      meshAssetFromMemory(reinterpret_cast<const std::uint8_t*>(glb.data()), glb.size(), "scene.glb", "");
  EXPECT_EQ(back.triangleCount(), 12 * list.boxes.size() + 2 * list.quads.size() +
                                      unitTriangles(GltfShape::Sphere) * list.spheres.size() +
                                      unitTriangles(GltfShape::Cylinder) * cylinders);
  auto stored = [](glm::vec4 c) {
    glm::vec4 s;
    for (int i = 0; i < 4; ++i) s[i] = float(std::lround(glm::clamp(c[i], 0.0f, 1.0f) * 255.0f)) / 255.0f;
    return glm::vec4(GltfExport::linearFromDisplay(s.x), GltfExport::linearFromDisplay(s.y),
                     GltfExport::linearFromDisplay(s.z), s.w);
  };
  auto trianglesIn = [&](glm::vec4 colour) {
    std::size_t count = 0;
    for (const MeshPart& p : back.parts)
      count += glm::length(p.baseColour - stored(colour)) < 1e-6f ? p.triangleCount() : 0;
    return count;
  };
  // Each pixel's colour is in the file; pixels of one colour share a primitive (2 triangles each).
  std::size_t screenTriangles = 0;
  std::vector<glm::vec4> seen;
  for (const MeshInstance& q : list.quads) {
    EXPECT_GT(trianglesIn(q.colour), 0u) << "pixel colour " << q.colour.x << "," << q.colour.y << "," << q.colour.z;
    if (std::find(seen.begin(), seen.end(), stored(q.colour)) == seen.end()) {
      seen.push_back(stored(q.colour));
      screenTriangles += trianglesIn(q.colour);
    }
  }
  EXPECT_EQ(screenTriangles, 2 * list.quads.size());
  EXPECT_EQ(trianglesIn(options.cameraColour), 12u);
  // A sample's sphere in its colour (a family shares one material).
  ASSERT_FALSE(list.spheres.empty());
  std::size_t sameColour = 0;
  for (const SphereInstance& s : list.spheres) sameColour += stored(s.colour) == stored(list.spheres[0].colour) ? 1 : 0;
  EXPECT_EQ(trianglesIn(list.spheres[0].colour), sameColour * unitTriangles(GltfShape::Sphere));
}

TEST(TeachingScene, EarlyTerminationEndsTheRayAtItsLastSample) {
  const Traced t = traceScreen("shells", 32, 3, 3, 2.0f, /*earlyTermination=*/true);
  const RayRecord* stopped = nullptr;
  for (const RayRecord& r : t.rays) {
    if (r.terminatedAt >= 0) stopped = &r;
  }
  ASSERT_NE(stopped, nullptr) << "no ray reached the cutoff";
  ASSERT_EQ(std::size_t(stopped->terminatedAt) + 1, stopped->samples.size()) << "records stop at the termination";
  TeachingSceneOptions options;
  options.selectedPixel = glm::ivec2(int((stopped - t.rays.data()) % 3), int((stopped - t.rays.data()) / 3));
  GeometryList list = buildTeachingScene(t.input(), options);
  ASSERT_EQ(list.cylinders.size(), 2u + 1u) << "before and inside, no after section; + the lens";
  const SampleRecord& last = stopped->samples.back();
  EXPECT_NEAR(glm::length(list.cylinders[1].end - stopped->origin), last.t + 0.5f * last.segmentLength, 1e-4f);
  options.cutRayAtTermination = false;
  list = buildTeachingScene(t.input(), options);
  EXPECT_EQ(list.cylinders.size(), 3u + 1u);
}

// ---- the animation (CPU) ----------------------------------------------------------------------

// Picking's tags (InstanceTag) and one query of the teaching geometry's Embree scene
// (scene_shapes.h), on the CPU.
// Empty-space skipping along the selected ray: one faint line box per skipped interval around
// its macro cells, and dashes in the skip colour over each interval's stretch of the ray, inside
// the box; nothing of it for a screen without a selection, or with showSkipped off.
TEST(TeachingScene, SelectedRayShowsTheSkippedIntervalsAndTheirCells) {
  const Traced& t = smallScreen();
  const TeachingSceneInput base = t.input();
  const TeachingSceneInput input{base.scene, base.volumeExtent, base.rays, base.up, t.volume.dims()};
  std::size_t pick = t.rays.size();
  for (std::size_t i = 0; i < t.rays.size() && pick == t.rays.size(); ++i)
    if (t.rays[i].skipped.size() >= 2) pick = i;
  ASSERT_LT(pick, t.rays.size()) << "no ray of the small screen skips twice";
  const RayRecord& ray = t.rays[pick];
  TeachingSceneOptions options;
  options.selectedPixel = glm::ivec2(int(pick) % 4, int(pick) / 4);
  const GeometryList list = buildTeachingScene(input, options);
  const auto isSkipColour = [&](glm::vec4 c) { return c == options.skipColour; };
  std::size_t dashes = 0;
  for (const CylinderInstance& c : list.cylinders) {
    if (!isSkipColour(c.colour)) continue;
    ++dashes;
    // On the ray, within one of its skipped stretches.
    const float a = glm::dot(c.start - ray.origin, ray.direction), b = glm::dot(c.end - ray.origin, ray.direction);
    bool inside = false;
    for (const SkippedInterval& k : ray.skipped) inside = inside || (a >= k.t0 - 1e-4f && b <= k.t1 + 1e-4f);
    EXPECT_TRUE(inside) << "a dash at t " << a << ".." << b << " outside every skipped interval";
    EXPECT_LT(glm::length(glm::cross(c.end - c.start, ray.direction)), 1e-4f);
  }
  EXPECT_GE(dashes, ray.skipped.size());
  std::size_t boxes = 0;
  for (const MeshInstance& e : list.boxEdges) {
    if (e.colour != options.skipCellColour) continue;
    // Within the volume box, and holding the middle of its interval (to the half voxel the skip
    // keeps to spare: a quarter of a one-cell box's half-width).
    const SkippedInterval& k = ray.skipped[boxes];
    const glm::vec3 mid = ray.origin + 0.5f * (k.t0 + k.t1) * ray.direction;
    const glm::vec3 local(glm::inverse(e.transform) * glm::vec4(mid, 1.0f));
    EXPECT_TRUE(glm::all(glm::lessThanEqual(glm::abs(local), glm::vec3(1.3f)))) << "interval " << boxes;
    const glm::vec3 half(glm::length(glm::vec3(e.transform[0])), glm::length(glm::vec3(e.transform[1])),
                         glm::length(glm::vec3(e.transform[2])));
    EXPECT_TRUE(glm::all(glm::lessThanEqual(half, 0.5f * t.volume.worldExtent() + 1e-5f)));
    ++boxes;
  }
  EXPECT_EQ(boxes, ray.skipped.size());
  // Faint: dimmer than the dashes.
  EXPECT_LT(glm::length(glm::vec3(options.skipCellColour)), 0.7f * glm::length(glm::vec3(options.skipColour)));

  TeachingSceneOptions whole;  // no selection: a screen of rays, no skips drawn
  TeachingSceneOptions hidden = options;
  hidden.showSkipped = false;
  for (const TeachingSceneOptions& o : {whole, hidden}) {
    const GeometryList other = buildTeachingScene(input, o);
    EXPECT_TRUE(std::none_of(other.cylinders.begin(), other.cylinders.end(),
                             [&](const CylinderInstance& c) { return isSkipColour(c.colour); }));
    EXPECT_TRUE(std::none_of(other.boxEdges.begin(), other.boxEdges.end(),
                             [&](const MeshInstance& e) { return e.colour == options.skipCellColour; }));
  }
}

TEST(TeachingScene, TagsNameEachSampleRayAndScreenPixel) {
  const Traced& t = smallScreen();
  const GeometryList list = buildTeachingScene(t.input(), TeachingSceneOptions{});
  ASSERT_EQ(list.sphereTags.size(), list.spheres.size());
  ASSERT_EQ(list.cylinderTags.size(), list.cylinders.size() - 1);  // the lens is not a ray
  ASSERT_EQ(list.quadTags.size(), list.quads.size());
  for (std::size_t i = 0; i < list.spheres.size(); ++i) {
    const InstanceTag& tag = list.sphereTags[i];
    ASSERT_GE(tag.ray, 0);
    ASSERT_GE(tag.sample, 0);
    const SampleRecord& s = t.rays[std::size_t(tag.ray)].samples[std::size_t(tag.sample)];
    EXPECT_EQ(s.position, list.spheres[i].centre);
    EXPECT_EQ(tag.pixel, tag.ray);  // one ray per pixel
  }
  for (std::size_t i = 0; i < list.quads.size(); ++i) EXPECT_EQ(list.quadTags[i].pixel, int(i));
}

TEST(SceneShapes, OneQueryPicksSamplesRaysPixelsAndPanels) {
  const Traced& t = smallScreen();
  const GeometryList list = buildTeachingScene(t.input(), TeachingSceneOptions{});
  SceneShapes shapes;
  const PickablePanel panel{glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 3.0f, 0.0f))};
  shapes.build(list, nullptr, observerView(glm::ivec2(640, 480)), {panel});
  // Samples, each aimed at through its centre from right next to it: that sample.
  std::size_t checked = 0;
  for (std::size_t i = 0; i < list.spheres.size(); i += 3) {
    // (A ghost sample, 0.7 of the size, lies inside its ray's pick radius: it picks as the ray.)
    if (list.spheres[i].colour.w < 1.0f) continue;
    const glm::vec3 c = list.spheres[i].centre;
    const float r = list.spheres[i].radius;
    const ScenePick p = shapes.pick(c + glm::vec3(1.5f * r, 0, 0), glm::vec3(-1, 0, 0), t.scene.virtualScreen.width);
    ASSERT_EQ(p.kind, PickKind::Sample) << i;
    EXPECT_EQ(p.tag.ray, list.sphereTags[i].ray);
    EXPECT_EQ(p.tag.sample, list.sphereTags[i].sample);
    EXPECT_NEAR(p.distance, 0.5f * r, 1e-4f);
    EXPECT_EQ(p.pixel, glm::ivec2(p.tag.pixel % 4, p.tag.pixel / 4));
    ++checked;
  }
  EXPECT_GE(checked, 5u);
  // A screen pixel's quad from in front (the virtual camera's side, halfway to the screen).
  const glm::mat4 q = screenPixelTransform(t.scene.virtualScreen, 3, 2, 0.0f);
  const glm::vec3 centre(q[3]), normal = glm::normalize(glm::cross(glm::vec3(q[0]), glm::vec3(q[1])));
  // Off the pixel's centre (where its own ray passes) by a third of its half-size.
  const glm::vec3 aim = centre + 0.33f * glm::vec3(q[0]) + 0.33f * glm::vec3(q[1]);
  const ScenePick px = shapes.pick(aim + 0.3f * normal, -normal, 4);
  ASSERT_EQ(px.kind, PickKind::ScreenPixel) << toString(px.kind);
  EXPECT_EQ(px.pixel, glm::ivec2(3, 2));
  EXPECT_NEAR(px.distance, 0.3f, 1e-3f);
  // The panel, at a known point of its texture.
  const ScenePick pp = shapes.pick(glm::vec3(0.5f, 3.5f, 2.0f), glm::vec3(0, 0, -1), 4);
  ASSERT_EQ(pp.kind, PickKind::Panel);
  EXPECT_EQ(pp.panel, 0);
  EXPECT_NEAR(pp.panelUv.x, 0.75f, 1e-4f);
  EXPECT_NEAR(pp.panelUv.y, 0.25f, 1e-4f);
  // Nothing there.
  EXPECT_EQ(shapes.pick(glm::vec3(0, -5, 0), glm::vec3(0, -1, 0), 4).kind, PickKind::Nothing);
}

TEST(RayAnimation, GrowsAllRaysTogetherAtTheSetSpeed) {
  RayAnimation animation;  // defaults: on, all at once, 2/3 units per second
  animation.setRayLengths({1.0f, 2.0f, 0.0f});
  EXPECT_FLOAT_EQ(animation.grownLength(0), 0.0f);
  EXPECT_FALSE(animation.finished());
  animation.advance(0.75);
  EXPECT_NEAR(animation.grownLength(0), 0.5f, 1e-6f);
  EXPECT_NEAR(animation.grownLength(1), 0.5f, 1e-6f);
  EXPECT_FLOAT_EQ(animation.grownLength(2), 0.0f);
  animation.advance(1.5);  // front at 1.5
  EXPECT_FLOAT_EQ(animation.grownLength(0), 1.0f);
  EXPECT_NEAR(animation.grownLength(1), 1.5f, 1e-6f);
  EXPECT_NEAR(animation.duration(), 3.0, 1e-6);
  animation.advance(0.75);
  EXPECT_TRUE(animation.finished());
  EXPECT_TRUE(std::isinf(animation.grownLength(1)));
  animation.reset();
  EXPECT_FLOAT_EQ(animation.grownLength(1), 0.0f);
  animation.advance(-1.0);  // ignored
  EXPECT_EQ(animation.time(), 0.0);
}

TEST(RayAnimation, SequentialModeGrowsOneRayAfterAnother) {
  RayAnimation animation({true, RayAnimationMode::Sequential, false, 1.0f, 1.0f});
  animation.setRayLengths({1.0f, 0.0f, 2.0f});  // the hidden ray (0) takes no time
  animation.advance(0.5);
  EXPECT_FLOAT_EQ(animation.grownLength(0), 0.5f);
  EXPECT_FLOAT_EQ(animation.grownLength(2), 0.0f);
  EXPECT_EQ(animation.growingRay(), 0);
  animation.advance(1.0);
  EXPECT_FLOAT_EQ(animation.grownLength(0), 1.0f);
  EXPECT_FLOAT_EQ(animation.grownLength(2), 0.5f);
  EXPECT_EQ(animation.growingRay(), 2);
  EXPECT_NEAR(animation.duration(), 3.0, 1e-9);
  animation.advance(1.5);
  EXPECT_TRUE(animation.finished());
  EXPECT_EQ(animation.growingRay(), -1);
}

TEST(RayAnimation, LoopsAfterAPauseAndIsDeterministic) {
  RayAnimationSettings settings;
  settings.loop = true;
  settings.speed = 1.0f;
  settings.loopPause = 0.5f;
  RayAnimation a(settings), b(settings);
  a.setRayLengths({1.0f});
  b.setRayLengths({1.0f});
  a.advance(1.25);  // in the pause: whole
  EXPECT_TRUE(std::isinf(a.grownLength(0)));
  EXPECT_FALSE(a.finished());
  a.advance(0.5);  // 1.75 = 0.25 into the second loop
  EXPECT_NEAR(a.grownLength(0), 0.25f, 1e-6f);
  for (int i = 0; i < 7; ++i) b.advance(0.25);  // the same time in other steps
  EXPECT_NEAR(b.grownLength(0), a.grownLength(0), 1e-6f);
  RayAnimationSettings off;
  off.enabled = false;
  RayAnimation disabled(off);
  disabled.setRayLengths({1.0f});
  EXPECT_TRUE(disabled.finished());
  EXPECT_TRUE(std::isinf(disabled.grownLength(0)));
}

TEST(TeachingScene, AnimationRevealsSamplesAsTheFrontPassesThem) {
  const Traced& t = smallScreen();
  const TeachingSceneOptions options;
  RayAnimation animation;
  animation.setRayLengths(teachingRayLengths(t.input(), options));
  GeometryList list = buildTeachingScene(t.input(), options, &animation);
  EXPECT_EQ(list.spheres.size(), 0u);
  EXPECT_EQ(list.cylinders.size(), 1u) << "only the lens at t = 0";
  std::size_t previous = 0;
  while (!animation.finished()) {
    animation.advance(0.2);
    list = buildTeachingScene(t.input(), options, &animation);
    EXPECT_GE(list.spheres.size(), previous);
    previous = list.spheres.size();
    // Each shown sphere is one the front has passed.
    std::size_t k = 0;
    for (std::size_t i = 0; i < t.rays.size(); ++i) {
      for (const SampleRecord& s : t.rays[i].samples) {
        if (s.t <= animation.grownLength(i)) {
          ASSERT_LT(k, list.spheres.size());
          EXPECT_EQ(list.spheres[k++].centre, s.position);
        }
      }
    }
    EXPECT_EQ(k, list.spheres.size());
  }
  EXPECT_EQ(list.spheres.size(), t.sampleCount());
}

// The build time is printed, not asserted: it is the machine's (docs/performance.md measures it).
TEST(TeachingScene, HundredThousandSamplesBuildOneSphereEach) {
  const auto traceStart = Clock::now();
  const Traced t = traceScreen("shells", 64, 64, 64, 0.5f, false, 45.0f);
  const double traceMs = msSince(traceStart);
  const std::size_t samples = t.sampleCount();
  ASSERT_GE(samples, 100000u);
  GeometryList list;
  TeachingSceneOptions options;
  options.maxGhostRays = 1 << 30;                         // every sample an instance, ghosts too: the worst case
  buildTeachingScene(t.input(), options, nullptr, list);  // warm: capacity
  const auto start = Clock::now();
  constexpr int kBuilds = 5;
  for (int i = 0; i < kBuilds; ++i) buildTeachingScene(t.input(), options, nullptr, list);
  const double buildMs = msSince(start) / kBuilds;
  EXPECT_EQ(list.spheres.size(), samples);
  EXPECT_EQ(list.quads.size(), 64u * 64u);
  std::cout << "64x64 screen, " << samples << " samples, " << list.instanceCount() << " instances: trace " << traceMs
            << " ms, build " << buildMs << " ms\n";

  // By default a dense screen (more rays than maxGhostRays) leaves the transparent samples out,
  // and only those: every sample the TF makes visible is still drawn.
  std::size_t visible = 0;
  for (const RayRecord& r : t.rays)
    for (const SampleRecord& sr : r.samples) visible += sr.tfColor.w > 0.0f ? 1 : 0;
  GeometryList dense;
  buildTeachingScene(t.input(), TeachingSceneOptions{}, nullptr, dense);
  EXPECT_EQ(dense.spheres.size(), visible);
  EXPECT_LT(visible, samples);
}

// ---- the geometry pass on OSMesa --------------------------------------------------------------

TEST_F(TeachingSceneGl, ProgramsBuild) { EXPECT_TRUE(pass_->ready()); }

TEST_F(TeachingSceneGl, SampleSpheresShowTheirColourAndDepth) {
  const Traced& t = smallScreen();
  TeachingSceneOptions options;
  options.showScreen = false;  // nothing translucent over the samples
  options.showGrid = false;
  const GeometryList list = buildTeachingScene(t.input(), options);
  // Close enough that a sample's sphere is several pixels across.
  const View view =
      pinholeView(glm::vec3(1.5f, 0.8f, 1.5f), glm::vec3(0.0f, 0.0f, 0.1f), glm::vec3(0, 1, 0), 40.0f, {384, 384});
  const Rendered image = render(list, view);
  writePng(image, "teaching_scene_samples.png");

  const glm::mat3 eyeToWorld = glm::mat3(glm::inverse(view.view));
  const glm::vec3 lightWorld = eyeToWorld * glm::normalize(pass_->shading().lightDirectionEye);
  const glm::vec3 eye = view.eyePosition();
  int checked = 0;
  for (std::size_t si = 0; si < list.spheres.size(); ++si) {
    const SphereInstance& s = list.spheres[si];
    const Projected p = project(view, s.centre);
    const float radiusPx = s.radius * pixelsPerUnit(view, p.eyeDepth);
    const glm::ivec2 px(glm::floor(p.pixel));
    if (!p.inFront || radiusPx < 2.5f || px.x < 0 || px.y < 0 || px.x >= 384 || px.y >= 384) continue;
    // A clear colour (one channel dominant) and nothing nearer over its centre.
    const glm::vec3 c(s.colour);
    const float top = std::max({c.x, c.y, c.z});
    const float second = c.x + c.y + c.z - top - std::min({c.x, c.y, c.z});
    if (top - second < 0.3f) continue;
    const glm::vec2 centrePx = glm::vec2(px) + 0.5f;
    bool occluded = false;
    for (std::size_t oi = 0; oi < list.spheres.size() && !occluded; ++oi) {
      if (oi == si) continue;
      const Projected q = project(view, list.spheres[oi].centre);
      const float rq = list.spheres[oi].radius * pixelsPerUnit(view, q.eyeDepth);
      occluded = q.eyeDepth < p.eyeDepth + s.radius && glm::length(q.pixel - centrePx) < rq + 1.5f;
    }
    for (const CylinderInstance& cyl : list.cylinders) {
      if (occluded) break;
      const Projected a = project(view, cyl.start), b = project(view, cyl.end);
      float along = 0;
      const float d = segmentDistance(centrePx, a.pixel, b.pixel, along);
      const float depth = a.eyeDepth + along * (b.eyeDepth - a.eyeDepth);
      const float rc = std::max(cyl.radius * pixelsPerUnit(view, depth), cyl.minPixelRadius);
      occluded = d < rc + 1.5f && depth < p.eyeDepth - s.radius;
    }
    if (occluded) continue;

    // Colour: c·(ambient + diffuse·N·L) with N the sphere's normal towards the observer.
    const glm::vec3 N = glm::normalize(eye - s.centre);
    const GeometryShading& shading = pass_->shading();
    const glm::vec3 expected = c * (shading.ambient + shading.diffuse * std::max(glm::dot(N, lightWorld), 0.0f));
    const glm::vec3 got = image.colourAt(px.x, px.y);
    const auto dominant = [](glm::vec3 v) { return v.x >= v.y && v.x >= v.z ? 0 : (v.y >= v.z ? 1 : 2); };
    EXPECT_EQ(dominant(got), dominant(c)) << "sample " << si << " at " << px.x << "," << px.y;
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(got[ch], expected[ch], 0.06f) << "sample " << si << " channel " << ch;
    }
    // Depth: the sphere's near surface (the tessellation is within 6 % of the radius).
    const float depth = linearDepth(image.depthAt(px.x, px.y), 0.01f, 100.0f);
    const float surface = p.eyeDepth - s.radius;
    EXPECT_NEAR(depth, surface, 0.15f * s.radius) << "sample " << si;
    ++checked;
  }
  EXPECT_GE(checked, 3) << "too few unoccluded samples to check";
  std::cout << "checked " << checked << " of " << list.spheres.size() << " samples\n";
}

TEST_F(TeachingSceneGl, WholeSceneDrawsCleanly) {
  const Traced& t = smallScreen();
  gl::LogCapture capture(gl::LogLevel::Warning);
  TeachingSceneOptions options;
  const View view = observerView({512, 512});
  Rendered preview = render(buildTeachingScene(t.input(), options), view);
  writePng(preview, "teaching_scene_preview_on.png");

  options.showPreview = false;  // the grey box
  Rendered grey = render(buildTeachingScene(t.input(), options), view);
  writePng(grey, "teaching_scene_preview_off.png");
  options.selectedPixel = glm::ivec2(1, 2);
  Rendered selected = render(buildTeachingScene(t.input(), options), view);
  writePng(selected, "teaching_scene_selected.png");
  // From the virtual camera's side, behind it: the frustum, the screen and the rays end-on.
  const Camera& cam = t.scene.virtualScreen.camera;
  options.selectedPixel.reset();
  const View behind =
      pinholeView(cam.eye + glm::vec3(0.35f, 0.25f, 0.9f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 45.0f, {512, 512});
  Rendered back = render(buildTeachingScene(t.input(), options), behind);
  writePng(back, "teaching_scene_behind_camera.png");
  const View closeUp = pinholeView(cam.eye + glm::vec3(0.25f, 0.12f, 0.3f), cam.eye + glm::vec3(0.0f, 0.0f, -0.2f),
                                   glm::vec3(0, 1, 0), 45.0f, {512, 512});
  Rendered close = render(buildTeachingScene(t.input(), options), closeUp);
  writePng(close, "teaching_scene_camera_close.png");
  EXPECT_EQ(capture.count(gl::LogLevel::Warning), 0u) << capture.text();
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));

  // The grey box changes the picture; the background stays where nothing is.
  std::size_t changed = 0, drawn = 0;
  for (std::size_t i = 0; i < preview.rgb.size(); ++i) changed += preview.rgb[i] != grey.rgb[i] ? 1 : 0;
  const glm::ivec3 bg = glm::ivec3(glm::round(kBackground * 255.0f));
  for (std::size_t i = 0; i < preview.rgb.size(); i += 3) {
    drawn += glm::ivec3(preview.rgb[i], preview.rgb[i + 1], preview.rgb[i + 2]) != bg ? 1 : 0;
  }
  EXPECT_GT(changed, 1000u);
  EXPECT_GT(drawn, 5000u);
  EXPECT_LT(drawn, preview.rgb.size() / 3);
}

TEST_F(TeachingSceneGl, AnimationStartsEmptyAndEndsWhole) {
  const Traced& t = smallScreen();
  const TeachingSceneOptions options;
  const View view = observerView({256, 256});
  RayAnimation animation;
  animation.setRayLengths(teachingRayLengths(t.input(), options));
  // t = 0: no ray and no sample (the one cylinder is the camera's lens), and the picture is
  // the still scene with the rays and samples taken out.
  const GeometryList start = buildTeachingScene(t.input(), options, &animation);
  EXPECT_EQ(start.spheres.size(), 0u);
  ASSERT_EQ(start.cylinders.size(), 1u);
  GeometryList still = buildTeachingScene(t.input(), options);
  ASSERT_GT(still.spheres.size(), 0u);
  still.spheres.clear();
  still.cylinders = {still.cylinders.back()};
  const Rendered atStart = render(start, view, false);
  EXPECT_EQ(atStart.rgb, render(still, view, false).rgb);
  writePng(atStart, "teaching_scene_animation_start.png");

  // Part way (the front inside the box): some spheres; at the end exactly the still picture.
  animation.advance(0.6 * animation.duration());
  const std::size_t half = buildTeachingScene(t.input(), options, &animation).spheres.size();
  EXPECT_GT(half, 0u);
  EXPECT_LT(half, t.sampleCount());
  animation.advance(animation.duration());
  ASSERT_TRUE(animation.finished());
  const Rendered atEnd = render(buildTeachingScene(t.input(), options, &animation), view, false);
  const Rendered whole = render(buildTeachingScene(t.input(), options), view, false);
  EXPECT_EQ(atEnd.rgb, whole.rgb);
  writePng(atEnd, "teaching_scene_animation_end.png");
}

TEST_F(TeachingSceneGl, SequentialAnimationGrowsPixelAfterPixel) {
  const Traced& t = smallScreen();
  const TeachingSceneOptions options;
  RayAnimationSettings settings;
  settings.mode = RayAnimationMode::Sequential;
  settings.speed = 4.0f;
  RayAnimation animation(settings);
  const std::vector<float> lengths = teachingRayLengths(t.input(), options);
  animation.setRayLengths(lengths);
  int lastGrowing = -1;
  int frame = 0;
  while (!animation.finished()) {
    animation.advance(1.0 / 30.0);
    // At every moment: rays before the growing one are whole, those after it have not started.
    const int growing = animation.growingRay();
    if (growing >= 0) {
      EXPECT_GE(growing, lastGrowing) << "pixels in order";
      lastGrowing = growing;
      for (std::size_t i = 0; i < lengths.size(); ++i) {
        const float g = animation.grownLength(i);
        if (int(i) < growing) {
          EXPECT_FLOAT_EQ(g, lengths[i]);
        } else if (int(i) > growing) {
          EXPECT_FLOAT_EQ(g, 0.0f);
        }
      }
    }
    if (frame++ == 40) {
      const Rendered mid = render(buildTeachingScene(t.input(), options, &animation), observerView({256, 256}), false);
      writePng(mid, "teaching_scene_sequential.png");
    }
  }
  EXPECT_EQ(lastGrowing, 15);
}

// Impostor spheres against the analytic sphere, pixel by pixel: for each pixel centre's ray
// (unprojected through the view's own projection, so off-axis stereo and orthographic views
// are checked as they are), the nearest hit among the spheres decides which sphere the pixel
// shows, its depth and its shaded colour. Big spheres, some intersecting, one reaching past the
// frustum's edge, and a translucent one in front blended over the rest. Pixels on a silhouette
// (an analytic neighbour that shows something else) are left out of the comparison.
TEST_F(TeachingSceneGl, SphereImpostorsMatchTheAnalyticSpheres) {
  const PlainShading plain;
  GeometryList list;
  list.spheres = {{{0.0f, 0.0f, 0.0f}, 0.35f, {0.9f, 0.3f, 0.2f, 1.0f}},
                  {{0.4f, 0.1f, -0.2f}, 0.3f, {0.2f, 0.8f, 0.3f, 1.0f}},       // cuts into the first
                  {{-1.3f, 0.5f, -0.4f}, 0.45f, {0.3f, 0.4f, 1.0f, 1.0f}},     // past the left eye's edge
                  {{0.05f, -0.15f, 0.55f}, 0.18f, {0.9f, 0.9f, 0.9f, 0.5f}}};  // a ghost in front
  const float zNear = 0.05f, zFar = 20.0f;
  std::vector<View> views = stereoViews(glm::vec3(0.3f, 0.2f, 2.2f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 60.0f,
                                        {160, 160}, 0.6f, 1.5f, zNear, zFar);
  View ortho = views[0];
  ortho.projection = glm::ortho(-1.2f, 1.2f, -1.2f, 1.2f, zNear, zFar);
  views.push_back(ortho);
  const GeometryShading& shading = pass_->shading();
  const glm::vec3 L = glm::normalize(shading.lightDirectionEye);
  const auto shade = [&](glm::vec3 c, glm::vec3 N) {
    return c * (shading.ambient + shading.diffuse * std::max(glm::dot(N, L), 0.0f));
  };
  for (std::size_t vi = 0; vi < views.size(); ++vi) {
    const View& view = views[vi];
    const Rendered image = render(list, view);
    writePng(image, "teaching_scene_impostors_" + std::to_string(vi) + ".png");
    const int w = view.viewport.z, h = view.viewport.w;
    const glm::mat4 unproject = glm::inverse(view.projection);
    // Per pixel: the nearest opaque sphere and the ghost, each with its eye-space hit.
    struct Hit {
      int sphere = -1;
      glm::vec3 eye{0.0f};
      glm::vec3 normal{0.0f};
    };
    std::vector<Hit> opaque(std::size_t(w * h)), ghost(std::size_t(w * h));
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const glm::vec2 ndc((float(x) + 0.5f) / float(w) * 2.0f - 1.0f, (float(y) + 0.5f) / float(h) * 2.0f - 1.0f);
        const glm::vec4 n4 = unproject * glm::vec4(ndc, -1.0f, 1.0f), f4 = unproject * glm::vec4(ndc, 1.0f, 1.0f);
        const glm::vec3 o = glm::vec3(n4) / n4.w, d = glm::normalize(glm::vec3(f4) / f4.w - o);
        float nearestT = INFINITY;
        for (std::size_t si = 0; si < list.spheres.size(); ++si) {
          const SphereInstance& s = list.spheres[si];
          const glm::vec3 oc = o - glm::vec3(view.view * glm::vec4(s.centre, 1.0f));
          const float b = glm::dot(oc, d);
          const float h2 = s.radius * s.radius - glm::dot(oc - b * d, oc - b * d);
          if (h2 < 0.0f) continue;
          const float t = -b - std::sqrt(h2);
          Hit& slot = s.colour.w < 1.0f ? ghost[std::size_t(y * w + x)] : opaque[std::size_t(y * w + x)];
          if (s.colour.w < 1.0f || t < nearestT) {
            if (s.colour.w >= 1.0f) nearestT = t;
            slot = {int(si), o + t * d, (oc + t * d) / s.radius};
          }
        }
      }
    }
    const auto onSilhouette = [&](const std::vector<Hit>& map, int x, int y) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = std::clamp(x + dx, 0, w - 1), ny = std::clamp(y + dy, 0, h - 1);
          if (map[std::size_t(ny * w + nx)].sphere != map[std::size_t(y * w + x)].sphere) return true;
        }
      }
      return false;
    };
    int compared = 0, blended = 0, wrong = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (onSilhouette(opaque, x, y) || onSilhouette(ghost, x, y)) continue;
        const Hit& a = opaque[std::size_t(y * w + x)];
        const Hit& g = ghost[std::size_t(y * w + x)];
        const int yTop = h - 1 - y;
        glm::vec3 expected = kBackground;
        float expectedDepth = 1.0f;
        if (a.sphere >= 0) {
          expected = shade(glm::vec3(list.spheres[std::size_t(a.sphere)].colour), a.normal);
          const glm::vec4 clip = view.projection * glm::vec4(a.eye, 1.0f);
          expectedDepth = 0.5f * clip.z / clip.w + 0.5f;
        }
        const bool ghostInFront = g.sphere >= 0 && (a.sphere < 0 || g.eye.z > a.eye.z);
        if (ghostInFront) {
          const glm::vec4 c = list.spheres[std::size_t(g.sphere)].colour;
          expected = c.w * shade(glm::vec3(c), g.normal) + (1.0f - c.w) * expected;
          ++blended;
        }
        const glm::vec3 got = image.colourAt(x, yTop);
        const float gotDepth = image.depthAt(x, yTop);
        const bool ok = glm::all(glm::lessThanEqual(glm::abs(got - expected), glm::vec3(3.0f / 255.0f))) &&
                        std::abs(gotDepth - expectedDepth) < 2e-5f;
        if (!ok && ++wrong <= 5) {
          ADD_FAILURE() << "view " << vi << " pixel " << x << "," << yTop << ": sphere " << a.sphere << " ghost "
                        << g.sphere << ", colour " << got.x << " " << got.y << " " << got.z << " expected "
                        << expected.x << " " << expected.y << " " << expected.z << ", depth " << gotDepth
                        << " expected " << expectedDepth;
        }
        ++compared;
      }
    }
    EXPECT_EQ(wrong, 0) << "view " << vi;
    EXPECT_GT(compared, w * h / 2) << "view " << vi;
    EXPECT_GT(blended, 100) << "view " << vi << ": the ghost should cover some pixels";
  }
}

// ---- cylinder impostors ------------------------------------------------------------------------

// The nearest hit of the ray o + t·d with the closed cylinder from A to B of radius r (eye space):
// its t (INFINITY when it misses) and normal.
struct CylinderHit {
  float t = INFINITY;
  glm::vec3 normal{0.0f};
};
CylinderHit intersectCylinder(glm::vec3 o, glm::vec3 d, glm::vec3 A, glm::vec3 B, float r) {
  CylinderHit hit;
  const glm::vec3 axis = B - A;
  const float L = glm::length(axis);
  const glm::vec3 w = axis / L;
  const glm::vec3 m = o - A;
  const float mw = glm::dot(m, w), dw = glm::dot(d, w);
  const glm::vec3 mp = m - mw * w, dp = d - dw * w;
  const float a = glm::dot(dp, dp);
  if (a > 1e-12f) {
    const float t0 = -glm::dot(mp, dp) / a;
    const glm::vec3 closest = mp + t0 * dp;
    const float h2 = r * r - glm::dot(closest, closest);
    if (h2 >= 0.0f) {
      const float t = t0 - std::sqrt(h2 / a);
      const float s = mw + t * dw;
      if (s >= 0.0f && s <= L && t > 0.0f) hit = {t, (mp + t * dp) / r};
    }
  }
  for (int cap = 0; cap < 2; ++cap) {
    if (std::abs(dw) < 1e-8f) break;
    const float t = ((cap == 0 ? 0.0f : L) - mw) / dw;
    const glm::vec3 q = mp + t * dp;
    if (t > 0.0f && t < hit.t && glm::dot(q, q) <= r * r) hit = {t, cap == 0 ? -w : w};
  }
  return hit;
}

// Per pixel centre: the eye ray through it, unprojected through the view's own projection.
void pixelRay(const View& view, int x, int y, glm::vec3& o, glm::vec3& d) {
  const glm::mat4 unproject = glm::inverse(view.projection);
  const float w = float(view.viewport.z), h = float(view.viewport.w);
  const glm::vec2 ndc((float(x) + 0.5f) / w * 2.0f - 1.0f, (float(y) + 0.5f) / h * 2.0f - 1.0f);
  const glm::vec4 n4 = unproject * glm::vec4(ndc, -1.0f, 1.0f), f4 = unproject * glm::vec4(ndc, 1.0f, 1.0f);
  o = glm::vec3(n4) / n4.w;
  d = glm::normalize(glm::vec3(f4) / f4.w - o);
}

// Thick cylinders (several pixels across, no pixel floor) as impostors against the analytic closed
// cylinder, pixel by pixel as the spheres above: which cylinder a pixel shows, its depth (that of
// the true surface, to 2e-5) and its colour. Cylinders seen from the side, at a slant (a cap in
// view), end-on, crossing one another, and reaching out of the frustum; perspective, off-axis
// stereo and orthographic.
TEST_F(TeachingSceneGl, CylinderImpostorsMatchTheAnalyticCylinders) {
  const PlainShading plain;
  GeometryList list;
  list.cylinders = {
      {{-0.8f, -0.3f, 0.0f}, 0.12f, {0.8f, -0.2f, 0.1f}, 0.0f, {0.9f, 0.3f, 0.2f, 1.0f}},
      {{0.1f, -0.7f, -0.3f}, 0.15f, {0.3f, 0.5f, 0.4f}, 0.0f, {0.2f, 0.8f, 0.3f, 1.0f}},    // slant
      {{-0.4f, 0.45f, -0.2f}, 0.1f, {-0.35f, 0.5f, 0.6f}, 0.0f, {0.3f, 0.4f, 1.0f, 1.0f}},  // end-on
      {{-1.6f, 0.1f, -0.5f}, 0.2f, {-0.9f, 0.9f, -0.5f}, 0.0f, {0.9f, 0.8f, 0.3f, 1.0f}}};  // past the edge
  const float zNear = 0.05f, zFar = 20.0f;
  std::vector<View> views = stereoViews(glm::vec3(0.3f, 0.2f, 2.2f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 60.0f,
                                        {160, 160}, 0.6f, 1.5f, zNear, zFar);
  View ortho = views[0];
  ortho.projection = glm::ortho(-1.2f, 1.2f, -1.2f, 1.2f, zNear, zFar);
  views.push_back(ortho);
  const GeometryShading& shading = pass_->shading();
  const glm::vec3 L = glm::normalize(shading.lightDirectionEye);
  ASSERT_EQ(pass_->cylinderDrawing(), CylinderDrawing::Impostor);
  for (std::size_t vi = 0; vi < views.size(); ++vi) {
    const View& view = views[vi];
    const Rendered image = render(list, view);
    writePng(image, "teaching_scene_cylinder_impostors_" + std::to_string(vi) + ".png");
    const int w = view.viewport.z, h = view.viewport.w;
    std::vector<int> shows(std::size_t(w * h), -1);
    std::vector<CylinderHit> hits(std::size_t(w * h));
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        glm::vec3 o, d;
        pixelRay(view, x, y, o, d);
        for (std::size_t ci = 0; ci < list.cylinders.size(); ++ci) {
          const CylinderInstance& c = list.cylinders[ci];
          const CylinderHit hit = intersectCylinder(o, d, glm::vec3(view.view * glm::vec4(c.start, 1.0f)),
                                                    glm::vec3(view.view * glm::vec4(c.end, 1.0f)), c.radius);
          if (hit.t < hits[std::size_t(y * w + x)].t) {
            hits[std::size_t(y * w + x)] = hit;
            shows[std::size_t(y * w + x)] = int(ci);
          }
        }
      }
    }
    int compared = 0, covered = 0, wrong = 0;
    for (int y = 1; y + 1 < h; ++y) {
      for (int x = 1; x + 1 < w; ++x) {
        bool edge = false;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            edge |= shows[std::size_t((y + dy) * w + x + dx)] != shows[std::size_t(y * w + x)];
        if (edge) continue;
        const int ci = shows[std::size_t(y * w + x)];
        glm::vec3 expected = kBackground;
        float expectedDepth = 1.0f;
        if (ci >= 0) {
          glm::vec3 o, d;
          pixelRay(view, x, y, o, d);
          const CylinderHit& hit = hits[std::size_t(y * w + x)];
          const glm::vec4 clip = view.projection * glm::vec4(o + hit.t * d, 1.0f);
          expectedDepth = 0.5f * clip.z / clip.w + 0.5f;
          expected = glm::vec3(list.cylinders[std::size_t(ci)].colour) *
                     (shading.ambient + shading.diffuse * std::max(glm::dot(hit.normal, L), 0.0f));
          ++covered;
        }
        const int yTop = h - 1 - y;
        const glm::vec3 got = image.colourAt(x, yTop);
        const float gotDepth = image.depthAt(x, yTop);
        const bool ok = glm::all(glm::lessThanEqual(glm::abs(got - expected), glm::vec3(3.0f / 255.0f))) &&
                        std::abs(gotDepth - expectedDepth) < 2e-5f;
        if (!ok && ++wrong <= 5) {
          ADD_FAILURE() << "view " << vi << " pixel " << x << "," << yTop << ": cylinder " << ci << ", colour " << got.x
                        << " " << got.y << " " << got.z << " expected " << expected.x << " " << expected.y << " "
                        << expected.z << ", depth " << gotDepth << " expected " << expectedDepth;
        }
        ++compared;
      }
    }
    EXPECT_EQ(wrong, 0) << "view " << vi;
    EXPECT_GT(compared, w * h / 2) << "view " << vi;
    EXPECT_GT(covered, w * h / 20) << "view " << vi;
  }
}

// Impostors (thick and thin) against the 8-sided meshes they replaced, on the teaching scene's
// own rays (their pixel floors included) and on a set of slanted, end-on and near-plane-crossing
// cylinders: every pixel one covers, the other covers within a pixel of it, and where both cover
// a pixel their depths agree to the cylinder's radius (a mesh facet lies within 8 % of the radius
// of the surface; the thin program's depth within the radius).
TEST_F(TeachingSceneGl, CylinderImpostorsCoverTheMeshesWithinAPixel) {
  const Traced& t = smallScreen();
  TeachingSceneOptions options;
  options.showSamples = false;
  options.showScreen = false;
  options.showGrid = false;
  options.showBoxEdges = false;
  GeometryList scene = buildTeachingScene(t.input(), options);
  scene.boxes.clear();  // the camera body: rays and the lens only
  GeometryList shapes;
  shapes.cylinders = {
      {{-0.8f, -0.3f, 0.0f}, 0.05f, {0.8f, -0.2f, 0.1f}, 0.0f, {0.9f, 0.3f, 0.2f, 1.0f}},
      {{0.1f, -0.7f, -0.3f}, 0.003f, {0.3f, 0.5f, 0.4f}, 1.0f, {0.2f, 0.8f, 0.3f, 1.0f}},
      {{-0.4f, 0.45f, -0.2f}, 0.08f, {-0.35f, 0.5f, 0.6f}, 0.0f, {0.3f, 0.4f, 1.0f, 1.0f}},
      {{0.6f, 0.5f, -3.0f}, 0.002f, {0.2f, 0.1f, 3.0f}, 0.5f, {0.9f, 0.8f, 0.3f, 1.0f}},  // through the eye plane
      {{-0.7f, -0.6f, 1.0f}, 0.02f, {0.9f, 0.7f, -2.0f}, 2.5f, {0.8f, 0.8f, 0.8f, 1.0f}}};
  struct Case {
    const GeometryList* list;
    View view;
    std::string name;
  };
  std::vector<Case> cases = {
      {&scene, observerView({256, 256}), "scene"},
      {&shapes,
       pinholeView(glm::vec3(0.3f, 0.2f, 2.2f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 60.0f, {200, 200}, 0.05f, 20.0f),
       "shapes"}};
  View ortho = cases[1].view;
  ortho.projection = glm::ortho(-1.2f, 1.2f, -1.2f, 1.2f, 0.05f, 20.0f);
  cases.push_back({&shapes, ortho, "shapes-ortho"});
  const Camera& cam = t.scene.virtualScreen.camera;
  cases.push_back(
      {&scene,
       pinholeView(cam.eye + glm::vec3(0.35f, 0.25f, 0.9f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 45.0f, {256, 256}),
       "behind-camera"});
  for (const Case& c : cases) {
    pass_->setCylinderDrawing(CylinderDrawing::Mesh);
    const Rendered mesh = render(*c.list, c.view);
    pass_->setCylinderDrawing(CylinderDrawing::Impostor);
    const Rendered impostor = render(*c.list, c.view);
    writePng(mesh, "teaching_scene_cylinders_mesh_" + c.name + ".png");
    writePng(impostor, "teaching_scene_cylinders_impostor_" + c.name + ".png");
    const int w = c.view.viewport.z, h = c.view.viewport.w;
    const glm::ivec3 bg = glm::ivec3(glm::round(kBackground * 255.0f));
    const auto covers = [&](const Rendered& r, int x, int y) {
      if (x < 0 || y < 0 || x >= w || y >= h) return false;
      const std::size_t i = (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3;
      return glm::ivec3(r.rgb[i], r.rgb[i + 1], r.rgb[i + 2]) != bg || r.depthAt(x, y) < 1.0f;
    };
    // Within a pixel of the other's outline: a 1-pixel-wide ray sampled at pixel centres breaks
    // into dashes, and two shapes that differ by a tenth of a pixel may pick neighbouring pixels
    // of a dash; so "near" is 2 pixels in the raster, a pixel in the geometry.
    const auto near = [&](const Rendered& r, int x, int y) {
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx)
          if (covers(r, x + dx, y + dy)) return true;
      return false;
    };
    const float zNear = c.name == "scene" || c.name == "behind-camera" ? 0.01f : 0.05f;
    const float zFar = c.name == "scene" || c.name == "behind-camera" ? 100.0f : 20.0f;
    const bool orthographic = c.view.projection[2][3] == 0.0f;
    const auto eyeDepth = [&](float window) {
      return orthographic ? zNear + window * (zFar - zNear) : linearDepth(window, zNear, zFar);
    };
    float maxRadius = 0.0f;
    for (const CylinderInstance& cyl : c.list->cylinders) maxRadius = std::max(maxRadius, cyl.radius);
    int onlyMesh = 0, onlyImpostor = 0, both = 0, stray = 0, depthOff = 0, smoothPixels = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const bool m = covers(mesh, x, y), i = covers(impostor, x, y);
        if (m && i) {
          ++both;
          const float dm = eyeDepth(mesh.depthAt(x, y)), di = eyeDepth(impostor.depthAt(x, y));
          // The pixel floor widens a thin ray: its radius there is up to 2.5 pixels.
          const float pixel = orthographic ? 2.4f / float(h) : dm * 2.0f / (c.view.projection[1][1] * float(h));
          const float tolerance = 1.1f * std::max(maxRadius, 2.5f * pixel);
          // Depth, where both show one smooth surface (no outline of either in the 3×3 around).
          bool smooth = true;
          for (int dy = -1; dy <= 1 && smooth; ++dy) {
            for (int dx = -1; dx <= 1 && smooth; ++dx) {
              smooth = covers(mesh, x + dx, y + dy) && covers(impostor, x + dx, y + dy) &&
                       std::abs(eyeDepth(mesh.depthAt(x + dx, y + dy)) - dm) < tolerance &&
                       std::abs(eyeDepth(impostor.depthAt(x + dx, y + dy)) - di) < tolerance;
            }
          }
          if (!smooth) continue;
          ++smoothPixels;
          if (std::abs(dm - di) > tolerance && ++depthOff <= 5) {
            ADD_FAILURE() << c.name << " pixel " << x << "," << y << ": mesh depth " << dm << ", impostor " << di;
          }
          continue;
        }
        if (m) ++onlyMesh;
        if (i) ++onlyImpostor;
        if ((m && !near(impostor, x, y)) || (i && !near(mesh, x, y))) {
          if (++stray <= 5) {
            ADD_FAILURE() << c.name << " pixel " << x << "," << y << " is covered by the " << (m ? "mesh" : "impostor")
                          << " only, with nothing of the other within a pixel";
          }
        }
      }
    }
    std::cout << c.name << ": " << both << " pixels covered by both, " << onlyMesh << " by the mesh only, "
              << onlyImpostor << " by the impostor only\n";
    EXPECT_EQ(stray, 0) << c.name;
    EXPECT_EQ(depthOff, 0) << c.name;
    EXPECT_GT(both, 200) << c.name;
    EXPECT_GT(smoothPixels, 20) << c.name << ": too few pixels to compare depths";
    EXPECT_LT(onlyMesh + onlyImpostor, both / 2) << c.name;
  }
}

// A thin cylinder (a ray: under 2 pixels in radius, drawn as one quad without per-fragment depth)
// is shaded as the round cylinder it stands for: across its width the normal turns from the
// lower side through the one facing the eye to the upper side, N = (0, y/r, √(1 − (y/r)²)) for a
// cylinder along x seen from +z, and each pixel shows c·(ambient + diffuse·max(N·L, 0)). The
// light comes from above left, so the upper edge is lit more than the lower one.
TEST_F(TeachingSceneGl, ThinCylindersAreShadedAsRoundCylinders) {
  const PlainShading plain;
  const int side = 96;
  const View view = pinholeView(glm::vec3(0.0f, 0.0f, 2.0f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 30.0f, {side, side});
  const float pixelsPerUnitAt2 = pixelsPerUnit(view, 2.0f);
  const float r = 1.95f / pixelsPerUnitAt2;  // under 2 pixels: the thin program's; rows at u ≈ ±0.26, ±0.77
  const glm::vec4 colour(0.9f, 0.6f, 0.3f, 1.0f);
  GeometryList list;
  list.cylinders = {{{-0.3f, 0.0f, 0.0f}, r, {0.3f, 0.0f, 0.0f}, 0.0f, colour}};
  const Rendered image = render(list, view);
  const GeometryShading& shading = pass_->shading();
  const glm::vec3 L = glm::normalize(shading.lightDirectionEye);
  int compared = 0, off = 0;
  float upper = 0.0f, lower = 0.0f;
  for (int yTop = 0; yTop < side; ++yTop) {
    // The pixel centre's height above the axis in world units at the axis's depth (the quad's
    // depth is nearer by r: its outline larger by r/2, under 1 %).
    const float y = (float(side) * 0.5f - (float(yTop) + 0.5f)) / pixelsPerUnitAt2;
    const float u = y / r;
    if (std::abs(u) > 0.85f) continue;  // the outline's pixels are partly the rasteriser's choice
    for (int x = side / 2 - 10; x <= side / 2 + 10; ++x) {
      const glm::vec3 got = image.colourAt(x, yTop);
      const glm::vec3 N(0.0f, u, std::sqrt(std::max(1.0f - u * u, 0.0f)));
      const glm::vec3 expected =
          glm::vec3(colour) * (shading.ambient + shading.diffuse * std::max(glm::dot(N, L), 0.0f));
      ++compared;
      if (glm::length(got - expected) > 0.04f && ++off <= 5) {
        ADD_FAILURE() << "pixel " << x << "," << yTop << " (u " << u << "): " << got.x << " " << got.y << " " << got.z
                      << ", expected " << expected.x << " " << expected.y << " " << expected.z;
      }
      if (u > 0.5f) upper = std::max(upper, got.y);
      if (u < -0.5f) lower = std::max(lower, got.y);
    }
  }
  EXPECT_GE(compared, 21 * 2) << "the ray should cover at least two rows of pixels";
  EXPECT_EQ(off, 0);
  EXPECT_GT(upper, lower + 0.02f) << "the side towards the light is the brighter one";
}

// Every ray and sample shows whatever its colour: a near-black ray on the dark background gets
// light edge pixels, a near-white sample a dark ring (off: neither has any).
TEST_F(TeachingSceneGl, DarkRaysAndLightSamplesGetAContrastingRim) {
  const int side = 96;
  const View view = pinholeView(glm::vec3(0.0f, 0.0f, 2.0f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 30.0f, {side, side});
  const float pixelsPerUnitAt2 = pixelsPerUnit(view, 2.0f);
  GeometryList list;
  list.cylinders = {
      {{-0.3f, 0.1f, 0.0f}, 2.4f / pixelsPerUnitAt2, {0.3f, 0.1f, 0.0f}, 0.0f, {0.02f, 0.02f, 0.02f, 1.0f}},
      {{-0.3f, 0.25f, 0.0f}, 0.9f / pixelsPerUnitAt2, {0.3f, 0.25f, 0.0f}, 0.0f, {0.02f, 0.02f, 0.02f, 1.0f}}};
  list.spheres = {{{0.0f, -0.2f, 0.0f}, 0.12f, {0.97f, 0.97f, 0.97f, 1.0f}}};
  const auto count = [&](const Rendered& image, int y0, int y1, bool bright) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < side; ++x) {
        const glm::vec3 c = image.colourAt(x, y);
        const float lum = 0.3f * c.x + 0.59f * c.y + 0.11f * c.z;
        n += bright ? lum > 0.45f : (lum < 0.12f && glm::length(c - kBackground) > 0.05f);
      }
    return n;
  };
  const Rendered rim = render(list, view);
  Rendered plain;
  {
    const PlainShading off;
    plain = render(list, view);
  }
  // Rows (from the top) of the thick ray, the thin one and the sphere.
  const int thickY = side / 2 - int(0.1f * pixelsPerUnitAt2), thinY = side / 2 - int(0.25f * pixelsPerUnitAt2);
  const int sphereY = side / 2 + int(0.2f * pixelsPerUnitAt2), sphereR = int(0.12f * pixelsPerUnitAt2);
  EXPECT_EQ(count(plain, thickY - 4, thickY + 4, true), 0);
  EXPECT_GT(count(rim, thickY - 4, thickY + 4, true), 20) << "the dark ray has no light edge";
  EXPECT_EQ(count(plain, thinY - 3, thinY + 3, true), 0);
  int thinLifted = 0;  // a ray too thin for an edge is tinted towards the light rim colour
  for (int y = thinY - 3; y < thinY + 3; ++y)
    for (int x = 0; x < side; ++x) thinLifted += rim.colourAt(x, y).x > plain.colourAt(x, y).x + 0.2f;
  EXPECT_GT(thinLifted, 20);
  EXPECT_EQ(count(plain, sphereY - sphereR, sphereY + sphereR, false), 0);
  EXPECT_GT(count(rim, sphereY - sphereR, sphereY + sphereR, false), 10) << "the light sample has no dark ring";
}

// A dense screen's haze is one layer per pixel (GeometryPass, drawHazeOnce): where six faded
// rays lie one behind the other, the pixel is the nearest one's blended once over what is
// behind, exactly as with that ray alone; an opaque ray in front hides them all; the target's
// depth keeps only the opaque things (the volume is cut there). Drawn into a target that does
// not allow it (the default framebuffer), every layer is blended, as before.
TEST_F(TeachingSceneGl, HazeIsDrawnNearFirstOneLayerAPixel) {
  const int side = 64;
  const View view = pinholeView(glm::vec3(0.0f, 0.0f, 2.0f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 30.0f, {side, side});
  const float r = 3.0f / pixelsPerUnit(view, 2.0f);  // a few pixels wide: the thin and the thick program
  const glm::vec4 red(0.9f, 0.2f, 0.1f, 0.25f), blue(0.1f, 0.3f, 0.9f, 0.25f);
  const auto ray = [&](float z, float radius, glm::vec4 colour) {
    return CylinderInstance{{-0.3f, 0.0f, z}, radius, {0.3f, 0.0f, z}, 0.0f, colour};
  };
  for (const float radius : {0.4f * r, r}) {
    SCOPED_TRACE(radius < r ? "thin" : "thick");
    GeometryList alone, stack;
    alone.hazeCylinders = {ray(0.2f, radius, red)};
    // The nearest (z 0.2) neither first nor last in the list.
    stack.hazeCylinders = {ray(-0.1f, radius, blue), ray(0.0f, radius, blue), ray(0.2f, radius, red),
                           ray(-0.2f, radius, blue), ray(0.1f, radius, blue), ray(-0.3f, radius, blue)};
    const Rendered one = render(alone, view), six = render(stack, view);
    EXPECT_TRUE(pass_->stats().hazeNearFirst);
    int covered = 0, differ = 0;
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const glm::vec3 a = one.colourAt(x, y), b = six.colourAt(x, y);
        if (glm::length(a - kBackground) < 0.02f) continue;  // outside the nearest ray
        ++covered;
        differ += glm::length(a - b) > 1.5f / 255.0f;
      }
    EXPECT_GT(covered, 40);
    // Its outline may show a farther ray's edge beside it (the rays' outlines differ a pixel).
    EXPECT_LE(differ, covered / 10) << "the stack is not the nearest ray's layer alone";
    const glm::vec3 centre = six.colourAt(side / 2, side / 2);
    EXPECT_NEAR(centre.x, one.colourAt(side / 2, side / 2).x, 1.5f / 255.0f);
    EXPECT_LT(centre.z, kBackground.z + 0.25f * 0.9f + 0.02f) << "the blue layers behind show through";
    for (float d : six.depth) ASSERT_EQ(d, 1.0f) << "the haze wrote the target's depth";

    // An opaque ray in front hides the haze.
    GeometryList hidden = stack;
    hidden.cylinders = {ray(0.4f, 2.0f * r, {0.2f, 0.9f, 0.2f, 1.0f})};
    GeometryList opaqueOnly;
    opaqueOnly.cylinders = hidden.cylinders;
    const Rendered covered1 = render(hidden, view), plain = render(opaqueOnly, view);
    const glm::vec3 c = covered1.colourAt(side / 2, side / 2), p = plain.colourAt(side / 2, side / 2);
    EXPECT_LT(glm::length(c - p), 1.5f / 255.0f);
  }
  // The default framebuffer: every layer blended.
  GeometryList stack;
  for (int k = 0; k < 6; ++k) stack.hazeCylinders.push_back(ray(0.05f * float(k), r, red));
  gl::Framebuffer::bindDefault();
  glViewport(0, 0, side, side);
  glClearColor(kBackground.x, kBackground.y, kBackground.z, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  pass_->draw(stack, view);
  EXPECT_FALSE(pass_->stats().hazeNearFirst);
  std::uint8_t pixel[4] = {};
  glReadPixels(side / 2, side / 2, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, pixel);
  GeometryList alone;
  alone.hazeCylinders = {stack.hazeCylinders.back()};
  const Rendered one = render(alone, view);
  EXPECT_GT(float(pixel[0]) / 255.0f, one.colourAt(side / 2, side / 2).x + 0.1f) << "six layers, blended";
}

// ---- hidden-sphere culling -------------------------------------------------------------------

// A dense screen's samples (10^5, ray behind ray from the side): the pass leaves most of them out
// as hidden, and the picture, colour and depth, is the same to the bit as with all of them drawn.
// Perspective, both stereo eyes (off-axis), orthographic, and close to the samples (some cut by
// the near plane, many off-screen).
TEST_F(TeachingSceneGl, HiddenSphereCullingChangesNoPixel) {
  static const Traced dense = traceScreen("shells", 64, 48, 48, 0.5f, false, 45.0f);
  TeachingSceneOptions options;
  options.maxGhostRays = 1 << 30;  // ghosts too (translucent: never culled, never hiding)
  // Samples 3× VVRT's size: several pixels across in these small views, so that many are hidden
  // whole and a culling that hid one sphere too many would show.
  options.sampleRadius *= 3.0f;
  const GeometryList list = buildTeachingScene(dense.input(), options);
  ASSERT_GT(list.spheres.size(), 50000u);
  std::vector<std::pair<std::string, View>> views = {{"observer", observerView({320, 320})}};
  const std::vector<View> eyes = stereoViews(glm::vec3(2.4f, 1.5f, 3.4f), glm::vec3(0.0f, 0.05f, 0.85f),
                                             glm::vec3(0, 1, 0), 45.0f, {320, 320}, 0.3f, 3.0f);
  views.push_back({"left", eyes[0]});
  views.push_back({"right", eyes[1]});
  View ortho = views[0].second;
  ortho.projection = glm::ortho(-1.5f, 1.5f, -1.5f, 1.5f, 0.01f, 100.0f);
  views.push_back({"ortho", ortho});
  views.push_back({"close", pinholeView(glm::vec3(0.3f, 0.2f, 0.9f), glm::vec3(0.0f, 0.0f, 0.3f), glm::vec3(0, 1, 0),
                                        60.0f, {256, 256})});
  for (const auto& [name, view] : views) {
    pass_->setSphereCulling(false);
    const Rendered all = render(list, view);
    EXPECT_EQ(pass_->stats().culledSpheres, 0u);
    pass_->setSphereCulling(true);
    const Rendered culled = render(list, view);
    const std::size_t left = pass_->stats().culledSpheres;
    writePng(culled, "teaching_scene_culled_" + name + ".png");
    std::cout << name << ": " << left << " of " << list.spheres.size() << " spheres left out\n";
    EXPECT_GT(left, list.spheres.size() / 20) << name << ": the culling should find hidden samples here";
    std::size_t colourDiffers = 0, depthDiffers = 0;
    for (std::size_t i = 0; i < all.rgb.size(); ++i) colourDiffers += all.rgb[i] != culled.rgb[i] ? 1 : 0;
    for (std::size_t i = 0; i < all.depth.size(); ++i) depthDiffers += all.depth[i] != culled.depth[i] ? 1 : 0;
    EXPECT_EQ(colourDiffers, 0u) << name;
    EXPECT_EQ(depthDiffers, 0u) << name;
  }
}

// The pass skips re-uploading a family that did not change; one that changed must still show.
TEST_F(TeachingSceneGl, ChangedInstancesAreUploadedUnchangedOnesKept) {
  GeometryList list;
  list.spheres = {{{0.0f, 0.0f, 0.0f}, 0.4f, {0.9f, 0.2f, 0.2f, 1.0f}}};
  list.cylinders = {{{-0.8f, -0.6f, 0.0f}, 0.08f, {0.8f, -0.6f, 0.0f}, 0.0f, {0.2f, 0.9f, 0.2f, 1.0f}}};
  const View view = pinholeView(glm::vec3(0.0f, 0.0f, 2.5f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 60.0f, {96, 96});
  const Rendered first = render(list, view, false);
  EXPECT_EQ(render(list, view, false).rgb, first.rgb) << "the same list, uploaded or not, draws the same";
  list.spheres[0].colour = {0.2f, 0.2f, 0.9f, 1.0f};
  const Rendered recoloured = render(list, view, false);
  EXPECT_GT(recoloured.colourAt(48, 48).z, recoloured.colourAt(48, 48).x) << "the sphere's new colour";
  list.cylinders[0].start.y = list.cylinders[0].end.y = 0.6f;
  const Rendered moved = render(list, view, false);
  const glm::vec3 below = moved.colourAt(48, 48 + 20), above = moved.colourAt(48, 48 - 20);
  EXPECT_NEAR(below.x, kBackground.x, 0.02f) << "the cylinder left y = −0.6";
  EXPECT_GT(above.y, above.x + 0.2f) << "and shows at y = +0.6";
  // Opaque lines (the box edges, the frustum) are drawn with the opaque families.
  list.boxEdges = {{glm::scale(glm::mat4(1.0f), glm::vec3(0.5f)), {1.0f, 1.0f, 0.0f, 1.0f}}};
  const Rendered edges = render(list, view, false);
  int yellow = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) yellow += edges.colourAt(x, y).x > 0.9f && edges.colourAt(x, y).z < 0.2f ? 1 : 0;
  EXPECT_GT(yellow, 60) << "the box's edges";
  list.boxEdges.clear();
  // The pass's own GeometryList capacity aside, an emptied family draws nothing.
  list.cylinders.clear();
  list.spheres.clear();
  const Rendered empty = render(list, view, false);
  EXPECT_NEAR(empty.colourAt(48, 48 - 20).y, kBackground.y, 0.02f);
  EXPECT_NEAR(empty.colourAt(48, 48).z, kBackground.z, 0.02f);
}

// Frame times (upload + draw + finish) of a 16×16 screen (~6k samples) and a 64×64 screen at
// step 0.25 on 64³ (> 10^5 samples) at 512² and 1024², sample spheres as ray-cast impostors and
// as the 12×8 meshes they replaced. Printed, not asserted: llvmpipe's speed is the machine's.
// The meshes take seconds a frame at 10^5 samples, so that comparison runs only when
// VVRT_COMPARE_SPHERE_MESHES is set.
TEST_F(TeachingSceneGl, PrintsFrameTimes) {
  struct Case {
    const char* name;
    Traced traced;
  };
  const auto traceStart = Clock::now();
  const std::vector<Case> cases = {{"16x16 screen", traceScreen("shells", 32, 16, 16, 1.0f)},
                                   {"64x64 screen", traceScreen("shells", 64, 64, 64, 0.25f, false, 45.0f)}};
  std::cout << "traced both screens in " << msSince(traceStart) << " ms\n";
  ASSERT_GE(cases[1].traced.sampleCount(), 100000u);
  const bool compareBigMeshes = std::getenv("VVRT_COMPARE_SPHERE_MESHES") != nullptr;
  const TeachingSceneOptions options;
  for (const Case& c : cases) {
    GeometryList list;
    const auto buildStart = Clock::now();
    buildTeachingScene(c.traced.input(), options, nullptr, list);
    const double buildMs = msSince(buildStart);
    for (int side : {512, 1024}) {
      for (SphereDrawing drawing : {SphereDrawing::Impostor, SphereDrawing::Mesh}) {
        const bool mesh = drawing == SphereDrawing::Mesh;
        if (mesh && &c != &cases.front() && !compareBigMeshes) continue;
        pass_->setSphereDrawing(drawing);
        const View view = observerView({side, side});
        gl::Framebuffer target({side, side});
        ASSERT_TRUE(target.bind());
        const auto frame = [&] {
          glClearColor(kBackground.x, kBackground.y, kBackground.z, 1.0f);
          glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
          pass_->draw(list, view);
          glFinish();
        };
        // Warm-up: llvmpipe compiles each program's state variants on first use (tens of ms).
        const auto warmStart = Clock::now();
        frame();
        if (msSince(warmStart) < 1000.0) frame();
        // At least one frame, more while they take under a second together.
        int frames = 0;
        const auto start = Clock::now();
        while (frames < 1 || (frames < 20 && msSince(start) < 1000.0)) {
          frame();
          ++frames;
        }
        const double frameMs = msSince(start) / frames;
        if (side == 512 && !mesh) {
          const Rendered r{{side, side}, target.readPixelsRgb8(), {}};
          writePng(r, &c == &cases.front() ? "teaching_scene_16x16.png" : "teaching_scene_64x64.png");
        }
        gl::Framebuffer::bindDefault();
        std::cout << c.name << ", " << c.traced.sampleCount() << " samples, " << list.instanceCount()
                  << " instances, spheres as " << (mesh ? "meshes" : "impostors") << ", " << side << "x" << side
                  << " on " << context_->info().renderer << ": build " << buildMs << " ms, frame " << frameMs << " ms ("
                  << frames << " frames), " << pass_->stats().drawCalls << " draw calls\n";
      }
    }
  }
  pass_->setSphereDrawing(SphereDrawing::Impostor);
}

// The bundled MRI's teaching scene as docs/performance.md measures it (scripts/bench_live_view.sh
// --geometry runs it): the default scene with an N×N virtual screen at a step, seen by the
// observer camera `vvrt render --view scene` picks at 1024×768, the geometry alone (preview
// off: upload + opaque + copy + transparent, FrameRenderer's timed passes), the camera moving a
// little every frame so the per-view culling runs each time. Prints the median and min wall time
// and the median CPU time of all threads (llvmpipe's too: steadier than wall time on a busy
// machine). Runs only with VVRT_TEACHING_BENCH="16:1 64:0.5 ..." (side:step pairs; frames from
// VVRT_TEACHING_BENCH_FRAMES, default 9; VVRT_TEACHING_BENCH_PNG=PREFIX writes the last frame);
// asserts nothing.
double processCpuMs() {  // CPU time of every thread of this process (llvmpipe's included)
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

TEST(TeachingSceneBench, BundledMriGeometryFrameTimes) {
  const char* spec = std::getenv("VVRT_TEACHING_BENCH");
  if (spec == nullptr || *spec == '\0') GTEST_SKIP() << "set VVRT_TEACHING_BENCH=\"SIDE:STEP ...\" to run";
  const int frames =
      std::getenv("VVRT_TEACHING_BENCH_FRAMES") ? std::atoi(std::getenv("VVRT_TEACHING_BENCH_FRAMES")) : 9;
  const glm::ivec2 size(1024, 768);
  std::string error;
  auto context = gl::createContext(gl::ContextKind::OSMesa, size, "teaching bench", error);
  ASSERT_NE(context, nullptr) << error;
  const Volume volume = loadSceneVolume(defaultScene(VVRT_SOURCE_DIR "/assets").volume);
  std::istringstream pairs(spec);
  std::string pair;
  while (pairs >> pair) {
    const int side = std::atoi(pair.c_str());
    const float step =
        pair.find(':') != std::string::npos ? std::strtof(pair.c_str() + pair.find(':') + 1, nullptr) : 1.0f;
    Scene scene = defaultScene(VVRT_SOURCE_DIR "/assets");
    scene.virtualScreen.width = scene.virtualScreen.height = side;
    scene.render.stepVoxels = step;
    const Tracer tracer(volume, scene.transferFunction, scene.render, scene.model);
    const std::vector<RayRecord> rays = tracer.traceScreen(scene.virtualScreen.camera, side, side);
    const TeachingSceneInput input{scene, volume.worldExtent(), rays};
    TeachingSceneOptions options;
    options.showPreview = false;
    // VVRT_TEACHING_BENCH_DENSE_RAYS=N: the dense-screen fading starts beyond N rays (default 256;
    // a large N turns the haze off, the rays drawn opaque as before it), to time what it costs.
    if (const char* dense = std::getenv("VVRT_TEACHING_BENCH_DENSE_RAYS")) options.denseRays = std::atoi(dense);
    GeometryList list;
    buildTeachingScene(input, options, nullptr, list);
    const Camera observer = observerCameraFor(scene, volume);
    FrameRenderer renderer;
    gl::Framebuffer target(size, gl::DepthFormat::Depth24);
    ASSERT_TRUE(target.ready()) << target.error();
    // VVRT_TEACHING_BENCH_PART=no-spheres|no-cylinders|no-inside|no-outside|no-quads|nothing times the
    // list without that part (what the part costs: the difference).
    const std::string part = std::getenv("VVRT_TEACHING_BENCH_PART") ? std::getenv("VVRT_TEACHING_BENCH_PART") : "";
    const auto strip = [&](GeometryList& l) {
      const float inside = options.insideRadius * scene.model.scale;
      const auto drop = [&](auto pred) {
        l.cylinders.erase(std::remove_if(l.cylinders.begin(), l.cylinders.end(), pred), l.cylinders.end());
      };
      if (part == "no-spheres") l.spheres.clear();
      if (part == "no-cylinders") l.cylinders.clear();
      if (part == "no-inside") drop([&](const CylinderInstance& c) { return c.radius == inside; });
      if (part == "no-outside") drop([&](const CylinderInstance& c) { return c.radius < inside; });
      if (part == "no-quads") l.quads.clear();
      if (part == "nothing") {
        l.spheres.clear();
        l.cylinders.clear();
      }
    };
    FrameInput in;
    in.geometry = &list;
    in.showPreview = false;
    std::vector<double> total, opaque, cull, cpu;
    std::size_t culled = 0;
    for (int i = -2; i < frames; ++i) {  // two warm-up frames
      Camera c = observer;
      const float angle = 0.002f * float(i + 3);  // a slow orbit about the up axis
      const glm::vec3 offset = c.eye - c.target;
      c.eye = c.target + glm::vec3(glm::rotate(glm::mat4(1.0f), angle, glm::normalize(c.up)) * glm::vec4(offset, 0.0f));
      const std::vector<View> views = {pinholeView(c.eye, c.target, c.up, c.fovDegrees, size)};
      buildTeachingScene(input, options, nullptr, list);
      strip(list);
      const auto start = Clock::now();
      const double cpuStart = processCpuMs();
      renderer.render(views, {target.id(), size}, in, true);
      glFinish();
      const double ms = msSince(start);
      if (i < 0) continue;
      total.push_back(ms);
      cpu.push_back(processCpuMs() - cpuStart);
      opaque.push_back(renderer.stats().geometryMs);
      cull.push_back(renderer.geometry().stats().cullMs);
      culled = renderer.geometry().stats().culledSpheres;
    }
    const auto medianOf = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::size_t cylinders = 0;
    for (const CylinderInstance& c : list.cylinders) cylinders += c.colour.w >= 1.0f ? 1 : 0;
    std::cout << "bench " << side << "x" << side << " step " << step << ": " << list.spheres.size() << " spheres ("
              << culled << " culled), " << cylinders << " opaque cylinders, " << list.hazeCylinders.size()
              << " haze cylinders; geometry median " << medianOf(total) << " ms (min "
              << *std::min_element(total.begin(), total.end()) << "), opaque median " << medianOf(opaque)
              << " ms, cull median " << medianOf(cull) << " ms, CPU time (all threads) median " << medianOf(cpu)
              << " ms (" << total.size() << " frames)\n";
    if (std::getenv("VVRT_TEACHING_BENCH_PNG")) {
      const std::vector<std::uint8_t> rgb = target.readPixelsRgb8();
      writePngRgb8(std::string(std::getenv("VVRT_TEACHING_BENCH_PNG")) + std::to_string(side) + ".png", size.x, size.y,
                   rgb);
    }
  }
}

}  // namespace
}  // namespace vvrt::engine
