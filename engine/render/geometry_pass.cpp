// The geometry pass: one program per primitive family (cylinders, spheres, matrix-placed meshes,
// lines), one instanced draw per family and pass, a per-view back-to-front sort of the few
// transparent instances. GLSL 3.30 so it runs on the 3.3 fallback context as well. The shaders
// are engine/shaders/geometry_*, the instance layouts instance_families.h, the hidden-sphere
// culling sphere_culling.h; this file builds the programs and draws.
//
// Spheres are ray-cast impostors: one quad per instance that covers the sphere's projection, a
// fragment shader that intersects the eye ray with the sphere, discards misses and writes the
// hit's depth and normal. Sample spheres are most of the teaching scene (10^5 of them), and a
// 12×8 mesh costs 168 triangles each where the impostor costs 2 and is exactly round.
//
// What keeps 10^5 samples interactive on llvmpipe (docs/performance.md has the figures):
//   - cylinders are one quad each too: the ray-cast impostor for thick ones, and for the thin
//     ones (nearly every ray: 1–4 pixels wide) a quad with analytic shading across its width and
//     no per-fragment depth, so that llvmpipe tests depth before shading;
//   - the opaque spheres that nearer spheres hide are found on the CPU per view and left out
//     (conservatively: the picture does not change), and the visible set is kept while the view
//     and the spheres stay;
//   - spheres are drawn before the rays, so what they hide of the rays is never shaded;
//   - an unchanged family is not uploaded again (the teaching scene is rebuilt every frame).
#include "vvrt/engine/render/geometry_pass.h"

#include <glad/gl.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "vvrt/engine/gl/gl_check.h"
#include "vvrt/engine/gl/gl_handle.h"
#include "vvrt/engine/gl/shader.h"
#include "vvrt/engine/render/instance_families.h"
#include "vvrt/engine/render/mesh.h"
#include "vvrt/engine/render/sphere_culling.h"

namespace vvrt::embedded {
extern const std::string_view geometryShadingCore;
extern const std::string_view geometryShading;
extern const std::string_view geometryMeshFragment;
extern const std::string_view geometryCommonVertex;
extern const std::string_view geometryMeshVertex;
extern const std::string_view geometryLineVertex;
extern const std::string_view geometrySphereMeshVertex;
extern const std::string_view geometryCylinderMeshVertex;
extern const std::string_view geometrySphereImpostorVertex;
extern const std::string_view geometrySphereImpostorFragment;
extern const std::string_view geometryImpostorCommonVertex;
extern const std::string_view geometryCylinderImpostorVertex;
extern const std::string_view geometryCylinderImpostorFragment;
extern const std::string_view geometryThinCylinderVertex;
extern const std::string_view geometryThinCylinderFragment;
}  // namespace vvrt::embedded

namespace vvrt::engine {

using namespace geometry;  // the instance families: Family, kStride, kLit, centreOf, ...

namespace {

enum Program {
  kCylinderProgram,
  kSphereProgram,
  kMeshProgram,
  kLineProgram,
  kSphereMeshProgram,
  kCylinderMeshProgram,
  kThinCylinderProgram,
  kProgramCount
};

constexpr std::array<Program, kFamilyCount> kProgramOf = {kCylinderProgram, kSphereProgram, kMeshProgram,
                                                          kMeshProgram,     kLineProgram,   kLineProgram};

// Cylinders whose ends' radii are at most this many pixels take the thin program (no per-fragment
// depth; see geometry_thin_cylinder.vert), the rest the ray-cast impostor.
constexpr float kThinCylinderPixels = 2.0f;

// Below this many opaque spheres the pass draws them all (the culling costs ~50 ns a sphere;
// sphere_culling.h).
constexpr std::size_t kCullFrom = 2048;

}  // namespace

struct GeometryPass::Impl {
  std::array<gl::ShaderProgram, kProgramCount> programs{
      gl::ShaderProgram("geometry-cylinders"),     gl::ShaderProgram("geometry-sphere-impostors"),
      gl::ShaderProgram("geometry-meshes"),        gl::ShaderProgram("geometry-lines"),
      gl::ShaderProgram("geometry-sphere-meshes"), gl::ShaderProgram("geometry-cylinder-meshes"),
      gl::ShaderProgram("geometry-thin-cylinders")};
  std::array<Mesh, kFamilyCount> meshes;  // spheres: the impostor quad
  Mesh sphereMesh;                        // the mesh path's UV sphere
  Mesh cylinderMesh;                      // the mesh path's 8-sided cylinder
  SphereDrawing sphereDrawing = SphereDrawing::Impostor;
  CylinderDrawing cylinderDrawing = CylinderDrawing::Impostor;
  std::array<gl::BufferHandle, kFamilyCount> opaqueBuffers;
  std::array<gl::BufferHandle, kFamilyCount> transparentBuffers;
  gl::BufferHandle hazeBuffer;  // GeometryList::hazeCylinders, as given
  std::size_t hazeCount = 0;
  // drawHazeNearFirst's framebuffer: the bound target's colour texture with a depth of its own
  // (the target's opaque depth copied, then the haze's), so the target's depth, which the volume
  // pass cuts its rays at, keeps only the opaque things.
  gl::FramebufferHandle hazeFramebuffer;
  gl::TextureHandle hazeDepth;
  glm::ivec2 hazeDepthSize{0};
  GLenum hazeDepthFormat = 0;
  // The haze as given (its list order), and per view in hazeDrawOrder, in its own buffer.
  std::vector<CylinderInstance> haze;
  std::vector<std::uint32_t> hazeOrder;
  std::vector<CylinderInstance> hazeSorted;
  gl::BufferHandle hazeSortedBuffer;
  // The haze's instances in `buffer` drawn with the pass's cylinder program(s), in the GL state set.
  void drawHazeInstances(const View& view, const GeometryShading& shading, GLuint buffer, GeometryPassStats& stats);
  bool drawHazeNearFirst(const View& view, const GeometryShading& shading, GeometryPassStats& stats);
  // The bound target as drawHazeNearFirst needs it, and its framebuffer of our own beside it.
  struct HazeTarget {
    GLuint draw = 0, read = 0;  // the framebuffers bound before
    GLuint colour = 0;          // the draw framebuffer's colour texture
    GLenum depthFormat = 0;     // its depth attachment's internal format
    bool stencil = false, floatDepth = false;
  };
  std::optional<HazeTarget> hazeTarget();
  bool bindHazeFramebuffer(const HazeTarget& target, glm::ivec2 size);
  void drawHazeBlended(const View& view, const GeometryShading& shading, GeometryPassStats& stats);
  // Opaque instances are uploaded; transparent ones stay here for each view's sort.
  std::array<std::size_t, kFamilyCount> opaqueCounts{};
  std::vector<CylinderInstance> transparentCylinders;
  std::vector<SphereInstance> transparentSpheres;
  std::array<std::vector<MeshInstance>, kFamilyCount> transparentMeshes;  // boxes, quads, lines
  // Reused per view: the transparent draw order.
  struct Item {
    float distance2;
    Family family;
    std::uint32_t index;
  };
  std::vector<Item> items;

  // What each opaque buffer holds, to skip re-uploading an unchanged family (the teaching scene
  // is rebuilt every frame, and mostly the same).
  std::array<std::vector<unsigned char>, kFamilyCount> uploadedOpaque;
  std::array<bool, kFamilyCount> opaqueUploaded{};
  bool cullSpheres = true;
  SphereCulling culling;
  std::vector<SphereInstance> visibleSpheres;
  // The spheres last culled from, and a generation that changes with them; per view (two, for
  // stereo) the visible set found, in its own buffer, reused while view and spheres stay.
  std::vector<SphereInstance> culledFrom;
  std::uint64_t sphereGeneration = 1;
  struct CullSlot {
    glm::mat4 view{0.0f}, projection{0.0f};
    glm::ivec4 viewport{0};
    std::uint64_t generation = 0;
    gl::BufferHandle buffer;
    std::size_t visible = 0;
    std::uint64_t lastUse = 0;
  };
  std::array<CullSlot, 2> cullSlots;
  std::uint64_t cullUses = 0;

  // The slot holding `view`'s visible spheres, culled now if it has none for this generation.
  CullSlot& culledFor(const View& view, GeometryPassStats& stats) {
    ++cullUses;
    for (CullSlot& slot : cullSlots) {
      if (slot.generation == sphereGeneration && slot.viewport == view.viewport && slot.view == view.view &&
          slot.projection == view.projection) {
        slot.lastUse = cullUses;
        stats.culledSpheres = opaqueCounts[kSpheres] - slot.visible;
        return slot;
      }
    }
    CullSlot& slot = cullSlots[0].lastUse <= cullSlots[1].lastUse ? cullSlots[0] : cullSlots[1];
    visibleSpheres.clear();
    const auto start = std::chrono::steady_clock::now();
    culling.cull(opaqueSpheres, view, visibleSpheres);
    stats.cullMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    upload(slot.buffer, visibleSpheres.data(), visibleSpheres.size() * sizeof(SphereInstance));
    slot.view = view.view;
    slot.projection = view.projection;
    slot.viewport = view.viewport;
    slot.generation = sphereGeneration;
    slot.visible = visibleSpheres.size();
    slot.lastUse = cullUses;
    stats.culledSpheres = opaqueCounts[kSpheres] - slot.visible;
    return slot;
  }

  // Spheres are culled per view (and uploaded then) when there are many opaque impostors.
  bool cullingApplies() const { return cullSpheres && impostors() && opaqueCounts[kSpheres] >= kCullFrom; }

  void uploadOpaque(Family family, const void* data, std::size_t bytes) {
    std::vector<unsigned char>& last = uploadedOpaque[family];
    if (opaqueUploaded[family] && last.size() == bytes && (bytes == 0 || std::memcmp(last.data(), data, bytes) == 0)) {
      return;
    }
    upload(opaqueBuffers[family], data, bytes);
    const auto* begin = static_cast<const unsigned char*>(data);
    last.assign(begin, begin + bytes);
    opaqueUploaded[family] = true;
  }

  template <class T>
  void split(Family family, const std::vector<T>& all, std::vector<T>& transparent, std::vector<T>& opaque) {
    transparent.clear();
    opaque.clear();
    for (const T& t : all) (opacityOf(t) < 1.0f ? transparent : opaque).push_back(t);
    opaqueCounts[family] = opaque.size();
    if constexpr (std::is_same_v<T, SphereInstance>) {
      if (cullingApplies()) {  // culled and uploaded per view, in drawOpaque
        if (culledFrom.size() != opaque.size() ||
            std::memcmp(culledFrom.data(), opaque.data(), opaque.size() * sizeof(SphereInstance)) != 0) {
          culledFrom.assign(opaque.begin(), opaque.end());
          ++sphereGeneration;
        }
        return;
      }
    }
    uploadOpaque(family, opaque.data(), opaque.size() * sizeof(T));
  }

  static void upload(const gl::BufferHandle& buffer, const void* data, std::size_t bytes) {
    glBindBuffer(GL_ARRAY_BUFFER, buffer.get());
    // Orphan, then fill: the driver need not wait for last frame's draws from this buffer.
    VVRT_GL_CHECK(glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), nullptr, GL_STREAM_DRAW));
    if (bytes > 0) glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), data);
  }

  // Spheres as impostors unless switched off or their program failed to build.
  bool impostors() const {
    return sphereDrawing == SphereDrawing::Impostor && programs[kSphereProgram].state() == gl::ProgramState::Ready;
  }
  // Cylinders likewise.
  bool cylinderImpostors() const {
    return cylinderDrawing == CylinderDrawing::Impostor &&
           programs[kCylinderProgram].state() == gl::ProgramState::Ready &&
           programs[kThinCylinderProgram].state() == gl::ProgramState::Ready;
  }
  Program programIdFor(Family f) const {
    if (f == kSpheres && !impostors()) return kSphereMeshProgram;
    if (f == kCylinders && !cylinderImpostors()) return kCylinderMeshProgram;
    return kProgramOf[f];
  }
  gl::ShaderProgram& programFor(Family f) { return programs[programIdFor(f)]; }
  const Mesh& meshFor(Family f) const {
    if (f == kSpheres && !impostors()) return sphereMesh;
    if (f == kCylinders && !cylinderImpostors()) return cylinderMesh;
    return meshes[f];
  }
  // Closed meshes hide their back faces; quads, lines and impostors (a quad facing the eye) are
  // drawn from both sides.
  bool cullBackFaces(Family f) const {
    return f == kBoxes || (f == kSpheres && !impostors()) || (f == kCylinders && !cylinderImpostors());
  }

  // drawTransparent, 1: every transparent instance by its centre's distance from the eye, far
  // first (into items).
  void sortTransparent(glm::vec3 eye) {
    items.clear();
    const auto add = [&](Family f, std::size_t i, glm::vec3 centre) {
      const glm::vec3 d = centre - eye;
      items.push_back({glm::dot(d, d), f, std::uint32_t(i)});
    };
    for (std::size_t i = 0; i < transparentCylinders.size(); ++i) add(kCylinders, i, centreOf(transparentCylinders[i]));
    for (std::size_t i = 0; i < transparentSpheres.size(); ++i) add(kSpheres, i, centreOf(transparentSpheres[i]));
    for (Family f : {kBoxes, kQuads}) {
      for (std::size_t i = 0; i < transparentMeshes[f].size(); ++i) add(f, i, centreOf(transparentMeshes[f][i]));
    }
    std::stable_sort(items.begin(), items.end(),
                     [](const Item& a, const Item& b) { return a.distance2 > b.distance2; });
  }

  // drawTransparent, 2: each family's instances uploaded in that order, so a run of consecutive
  // items of one family is a contiguous range of its buffer. Returns each item's place in its
  // family's buffer.
  std::vector<std::uint32_t> uploadTransparentInOrder() {
    std::array<std::size_t, kFamilyCount> position{};
    std::vector<std::uint32_t> slot(items.size());
    std::vector<CylinderInstance> cylinders;
    std::vector<SphereInstance> spheres;
    std::array<std::vector<MeshInstance>, kFamilyCount> meshInstances;
    for (std::size_t k = 0; k < items.size(); ++k) {
      const Item& item = items[k];
      slot[k] = std::uint32_t(position[item.family]++);
      switch (item.family) {
        case kCylinders: cylinders.push_back(transparentCylinders[item.index]); break;
        case kSpheres: spheres.push_back(transparentSpheres[item.index]); break;
        default: meshInstances[item.family].push_back(transparentMeshes[item.family][item.index]); break;
      }
    }
    upload(transparentBuffers[kCylinders], cylinders.data(), cylinders.size() * sizeof(CylinderInstance));
    upload(transparentBuffers[kSpheres], spheres.data(), spheres.size() * sizeof(SphereInstance));
    for (Family f : {kBoxes, kQuads}) {
      upload(transparentBuffers[f], meshInstances[f].data(), meshInstances[f].size() * sizeof(MeshInstance));
    }
    return slot;
  }

  // Scratch for the opaque halves (kept to reuse their capacity).
  std::vector<CylinderInstance> opaqueCylinders;
  std::vector<SphereInstance> opaqueSpheres;
  std::vector<MeshInstance> opaqueMeshes;
};

GeometryPass::GeometryPass() : impl_(std::make_unique<Impl>()) {
  // Each program: a shared vertex prelude and its own vertex body; shade() and its own fragment
  // body (engine/shaders/geometry_*, in Program's order).
  struct Sources {
    std::string_view common, vertex, fragment;
  };
  const std::string_view rasterised = embedded::geometryCommonVertex, impostor = embedded::geometryImpostorCommonVertex;
  const std::array<Sources, kProgramCount> sources = {{
      {impostor, embedded::geometryCylinderImpostorVertex, embedded::geometryCylinderImpostorFragment},
      {rasterised, embedded::geometrySphereImpostorVertex, embedded::geometrySphereImpostorFragment},
      {rasterised, embedded::geometryMeshVertex, embedded::geometryMeshFragment},
      {rasterised, embedded::geometryLineVertex, embedded::geometryMeshFragment},
      {rasterised, embedded::geometrySphereMeshVertex, embedded::geometryMeshFragment},
      {rasterised, embedded::geometryCylinderMeshVertex, embedded::geometryMeshFragment},
      {impostor, embedded::geometryThinCylinderVertex, embedded::geometryThinCylinderFragment},
  }};
  const std::string version = "#version 330 core";
  const std::string thinPixelsDefine = "#define THIN_PIXELS " + std::to_string(kThinCylinderPixels) + "\n";
  for (std::size_t p = 0; p < sources.size(); ++p) {
    const Sources& s = sources[p];
    impl_->programs[p].build(
        gl::ShaderStageSource{version, {thinPixelsDefine, std::string(s.common), std::string(s.vertex)}},
        gl::ShaderStageSource{version,
                              {std::string(embedded::geometryShadingCore), std::string(embedded::geometryShading),
                               std::string(s.fragment)}});
  }
  // Cylinder impostors are quads; the mesh fallback has 8 sides (rays are a few pixels wide:
  // they look as round as 16 there, at half the triangles).
  impl_->meshes[kCylinders] = Mesh(makeQuadMesh());
  impl_->cylinderMesh = Mesh(makeCylinderMesh(8));
  impl_->meshes[kSpheres] = Mesh(makeQuadMesh());
  impl_->sphereMesh = Mesh(makeSphereMesh(12, 8));
  impl_->meshes[kBoxes] = Mesh(makeBoxMesh());
  impl_->meshes[kQuads] = Mesh(makeQuadMesh());
  impl_->meshes[kBoxEdges] = Mesh(makeBoxEdgesMesh());
  impl_->meshes[kGrids] = Mesh(makeGridMesh(GeometryList::kGridCells));
  for (gl::BufferHandle& buffer : impl_->opaqueBuffers) buffer = gl::makeBuffer();
  for (gl::BufferHandle& buffer : impl_->transparentBuffers) buffer = gl::makeBuffer();
  impl_->hazeBuffer = gl::makeBuffer();
  impl_->hazeSortedBuffer = gl::makeBuffer();
  for (Impl::CullSlot& slot : impl_->cullSlots) slot.buffer = gl::makeBuffer();
}

GeometryPass::~GeometryPass() = default;

bool GeometryPass::ready() const {
  return std::all_of(impl_->programs.begin(), impl_->programs.end(),
                     [](const gl::ShaderProgram& p) { return p.state() == gl::ProgramState::Ready; });
}

bool GeometryPass::hasHaze() const { return impl_->hazeCount > 0; }

void GeometryPass::setSphereDrawing(SphereDrawing drawing) { impl_->sphereDrawing = drawing; }
void GeometryPass::setSphereCulling(bool on) { impl_->cullSpheres = on; }
void GeometryPass::setCylinderDrawing(CylinderDrawing drawing) { impl_->cylinderDrawing = drawing; }
CylinderDrawing GeometryPass::cylinderDrawing() const { return impl_->cylinderDrawing; }

void GeometryPass::upload(const GeometryList& list) {
  Impl& m = *impl_;
  m.split(kCylinders, list.cylinders, m.transparentCylinders, m.opaqueCylinders);
  m.split(kSpheres, list.spheres, m.transparentSpheres, m.opaqueSpheres);
  m.split(kBoxes, list.boxes, m.transparentMeshes[kBoxes], m.opaqueMeshes);
  m.split(kQuads, list.quads, m.transparentMeshes[kQuads], m.opaqueMeshes);
  m.split(kBoxEdges, list.boxEdges, m.transparentMeshes[kBoxEdges], m.opaqueMeshes);
  m.split(kGrids, list.grids, m.transparentMeshes[kGrids], m.opaqueMeshes);
  // Translucent lines are the background layer: uploaded now, drawn first in drawOpaque.
  for (Family f : {kBoxEdges, kGrids}) {
    Impl::upload(m.transparentBuffers[f], m.transparentMeshes[f].data(),
                 m.transparentMeshes[f].size() * sizeof(MeshInstance));
  }
  Impl::upload(m.hazeBuffer, list.hazeCylinders.data(), list.hazeCylinders.size() * sizeof(CylinderInstance));
  m.hazeCount = list.hazeCylinders.size();
  m.haze.assign(list.hazeCylinders.begin(), list.hazeCylinders.end());
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  stats_ = {};
  for (std::size_t count : m.opaqueCounts) stats_.opaqueInstances += count;
  stats_.transparentInstances = m.transparentCylinders.size() + m.transparentSpheres.size() + m.hazeCount;
  for (const auto& v : m.transparentMeshes) stats_.transparentInstances += v.size();
}

namespace {

// A parameter of the bound draw framebuffer's attachment (glGetFramebufferAttachmentParameteriv).
GLint drawAttachment(GLenum which, GLenum what) {
  GLint value = 0;
  glGetFramebufferAttachmentParameteriv(GL_DRAW_FRAMEBUFFER, which, what, &value);
  return value;
}

// Per-view uniforms of one program; returns false when the program is unusable. Each program
// gets only the uniforms it reads (the others are compiled out, and setting them would warn):
// the pixel size for the cylinders' radius floor, uPerspective for them and the impostors, the
// inverse projection and viewport size for the cylinder impostors' screen-space quads.
bool useProgram(gl::ShaderProgram& program, Program id, const View& view, const GeometryShading& shading, bool lit,
                bool thickOnly = false, bool quadRim = false) {
  if (!program.use()) return false;
  const bool pixelSized = id == kCylinderProgram || id == kCylinderMeshProgram || id == kThinCylinderProgram;
  const bool readsPerspective = pixelSized || id == kSphereProgram;
  program.setUniform("uView", view.view);
  program.setUniform("uProjection", view.projection);
  if (pixelSized) {
    const float height = float(std::max(view.viewport.w, 1));
    program.setUniform("uPixelScale", 2.0f / (std::abs(view.projection[1][1]) * height));
  }
  if (readsPerspective) program.setUniform("uPerspective", view.projection[2][3] != 0.0f ? 1 : 0);
  if (id == kCylinderProgram) {
    program.setUniform("uInverseProjection", glm::inverse(view.projection));
    program.setUniform("uViewportSize", glm::vec2(std::max(view.viewport.z, 1), std::max(view.viewport.w, 1)));
    program.setUniform("uThickOnly", thickOnly ? 1 : 0);
  }
  program.setUniform("uLit", lit ? 1 : 0);
  program.setUniform("uContrastRim", shading.contrastRim);  // every fragment stage has the rim
  const bool meshFragment =
      id == kMeshProgram || id == kLineProgram || id == kSphereMeshProgram || id == kCylinderMeshProgram;
  if (meshFragment) program.setUniform("uQuadRim", quadRim ? 1 : 0);
  if (lit) {
    program.setUniform("uLightEye", glm::normalize(shading.lightDirectionEye));
    program.setUniform("uAmbient", shading.ambient);
    program.setUniform("uDiffuse", shading.diffuse);
  }
  return true;
}

void setCulling(bool cullBack) {
  if (cullBack) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
  } else {
    glDisable(GL_CULL_FACE);
  }
}

void restoreDefaults() {
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glUseProgram(0);
}

}  // namespace

void GeometryPass::Impl::drawHazeInstances(const View& view, const GeometryShading& shading, GLuint buffer,
                                           GeometryPassStats& stats) {
  const bool twoPrograms = cylinderImpostors();
  if (!useProgram(programFor(kCylinders), programIdFor(kCylinders), view, shading, kLit[kCylinders], twoPrograms)) {
    return;
  }
  setCulling(cullBackFaces(kCylinders));
  glBindVertexArray(meshFor(kCylinders).vertexArray());
  pointInstanceAttributes(kCylinders, buffer, 0);
  meshFor(kCylinders).drawInstanced(int(hazeCount));
  ++stats.drawCalls;
  if (twoPrograms &&
      useProgram(programs[kThinCylinderProgram], kThinCylinderProgram, view, shading, kLit[kCylinders])) {
    meshFor(kCylinders).drawInstanced(int(hazeCount));
    ++stats.drawCalls;
  }
}

// Every haze fragment blended over what is drawn, depth tested, not written, in list order: where
// a dense bundle overlaps itself each pixel is shaded and blended once per layer (~13 for a 64×64
// screen). The fallback of drawHazeNearFirst.
void GeometryPass::Impl::drawHazeBlended(const View& view, const GeometryShading& shading, GeometryPassStats& stats) {
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  drawHazeInstances(view, shading, hazeBuffer.get(), stats);
}

// The haze near first (hazeDrawOrder), blended and depth tested with depth written, so a haze
// fragment behind one drawn before it at that pixel fails llvmpipe's early depth test and is
// neither shaded nor blended: a pixel is mostly one layer, the nearest ray's, where blending
// every layer shaded the ~13 a 64×64 bundle stacks and cost ~25 % of the frame
// (docs/performance.md; a depth pre-pass and then GL_EQUAL, exactly one layer, cost more: it
// rasterises the haze twice). The pass goes to a framebuffer of our own holding the bound
// target's colour texture and a copy of its depth, so the target's depth stays the opaque
// things' (the volume is cut there, and the haze stands behind it). False where the bound target
// does not allow this (the default framebuffer, multisampling, a renderbuffer or layered colour,
// a depth format not listed): nothing was drawn, the caller blends the haze instead.
bool GeometryPass::Impl::drawHazeNearFirst(const View& view, const GeometryShading& shading, GeometryPassStats& stats) {
  const std::optional<HazeTarget> target = hazeTarget();
  if (!target) return false;
  const glm::ivec4 vp = view.viewport;
  if (!bindHazeFramebuffer(*target, glm::ivec2(vp.x + vp.z, vp.y + vp.w))) return false;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, target->draw);
  VVRT_GL_CHECK(glBlitFramebuffer(vp.x, vp.y, vp.x + vp.z, vp.y + vp.w, vp.x, vp.y, vp.x + vp.z, vp.y + vp.w,
                                  GL_DEPTH_BUFFER_BIT, GL_NEAREST));

  hazeDrawOrder(haze, view.eyePosition(), hazeOrder);
  hazeSorted.resize(haze.size());
  for (std::size_t k = 0; k < hazeOrder.size(); ++k) hazeSorted[k] = haze[hazeOrder[k]];
  upload(hazeSortedBuffer, hazeSorted.data(), hazeSorted.size() * sizeof(CylinderInstance));
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  drawHazeInstances(view, shading, hazeSortedBuffer.get(), stats);
  glDepthFunc(GL_LESS);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target->draw);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, target->read);
  return true;
}

// The bound target, where drawHazeNearFirst can draw beside it: a framebuffer object (not the
// default one), single-sampled, with a level-0 2D colour texture and a depth attachment in a
// format the copy can be made in (glBlitFramebuffer copies depth only between equal formats).
std::optional<GeometryPass::Impl::HazeTarget> GeometryPass::Impl::hazeTarget() {
  GLint draw = 0, read = 0, samples = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
  if (draw == 0) return std::nullopt;
  glGetIntegerv(GL_SAMPLES, &samples);
  if (samples != 0) return std::nullopt;
  if (drawAttachment(GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE) != GL_TEXTURE ||
      drawAttachment(GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_TEXTURE_LEVEL) != 0 ||
      drawAttachment(GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_TEXTURE_CUBE_MAP_FACE) != 0 ||
      drawAttachment(GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_LAYERED) != GL_FALSE ||
      drawAttachment(GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_TEXTURE_LAYER) != 0 ||
      drawAttachment(GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE) == GL_NONE) {
    return std::nullopt;
  }
  HazeTarget t;
  t.draw = GLuint(draw);
  t.read = GLuint(read);
  t.colour = GLuint(drawAttachment(GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_NAME));
  const GLint depthBits = drawAttachment(GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE);
  const GLint stencilBits = drawAttachment(GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE);
  t.stencil = stencilBits > 0;
  t.floatDepth = drawAttachment(GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE) == GL_FLOAT;
  if (stencilBits == 0) {
    if (t.floatDepth) t.depthFormat = depthBits == 32 ? GL_DEPTH_COMPONENT32F : 0;
    else t.depthFormat = depthBits == 16 ? GL_DEPTH_COMPONENT16 : depthBits == 24 ? GL_DEPTH_COMPONENT24 : 0;
  } else if (stencilBits == 8) {
    t.depthFormat = t.floatDepth ? GL_DEPTH32F_STENCIL8 : depthBits == 24 ? GL_DEPTH24_STENCIL8 : 0;
  }
  if (t.depthFormat == 0) return std::nullopt;
  return t;
}

// hazeFramebuffer bound for drawing, with a depth texture of the target's format and size (made
// again when either changes) and the target's colour texture. False, with the target bound
// again, where the colour cannot be attached or the framebuffer is not complete.
bool GeometryPass::Impl::bindHazeFramebuffer(const HazeTarget& t, glm::ivec2 size) {
  if (!hazeFramebuffer) hazeFramebuffer = gl::makeFramebuffer();
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, hazeFramebuffer.get());
  if (!hazeDepth || hazeDepthSize != size || hazeDepthFormat != t.depthFormat) {
    glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_TEXTURE_2D, 0, 0);
    GLint previousTexture = 0;
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &previousTexture);
    hazeDepth = gl::makeTexture();
    glBindTexture(GL_TEXTURE_2D, hazeDepth.get());
    const GLenum base = t.stencil ? GL_DEPTH_STENCIL : GL_DEPTH_COMPONENT;
    const GLenum type = t.stencil ? (t.floatDepth ? GL_FLOAT_32_UNSIGNED_INT_24_8_REV : GL_UNSIGNED_INT_24_8)
                                  : (t.floatDepth ? GL_FLOAT : GL_UNSIGNED_INT);
    VVRT_GL_CHECK(glTexImage2D(GL_TEXTURE_2D, 0, GLint(t.depthFormat), size.x, size.y, 0, base, type, nullptr));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, GLuint(previousTexture));
    glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, t.stencil ? GL_DEPTH_STENCIL_ATTACHMENT : GL_DEPTH_ATTACHMENT,
                           GL_TEXTURE_2D, hazeDepth.get(), 0);
    hazeDepthSize = size;
    hazeDepthFormat = t.depthFormat;
  }
  // The target's colour, attached each time (a target resized has a new texture, maybe under
  // the old name). A colour texture that is not 2D (an array's layer 0) fails to attach: then
  // the error is taken here and the caller blends the haze.
  glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.colour, 0);
  const bool attached =
      GLuint(drawAttachment(GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_NAME)) == t.colour &&
      drawAttachment(GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE) == GL_TEXTURE;
  if (!attached || glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    if (!attached) glGetError();
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, t.draw);
    return false;
  }
  return true;
}

void GeometryPass::drawOpaque(const View& view) {
  Impl& m = *impl_;
  stats_.drawCalls = 0;
  stats_.hazeNearFirst = false;
  glViewport(view.viewport.x, view.viewport.y, view.viewport.z, view.viewport.w);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);

  // 1. Background lines (the floor grid): blended over the clear colour, no depth, so they never
  // hide an object or cut the volume's rays.
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  for (Family f : {kGrids, kBoxEdges}) {
    const std::size_t n = m.transparentMeshes[f].size();
    if (n == 0 || !useProgram(m.programs[kLineProgram], kLineProgram, view, shading_, false)) continue;
    glBindVertexArray(m.meshes[f].vertexArray());
    pointInstanceAttributes(f, m.transparentBuffers[f].get(), 0);
    m.meshes[f].drawInstanced(int(n));
    ++stats_.drawCalls;
  }

  // 2. Opaque instances, depth written: this is the depth the volume pass composites against.
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  // Spheres first: the thin rays test depth before shading, so whatever the samples hide of them
  // costs no shading.
  stats_.culledSpheres = 0;
  stats_.cullMs = 0;
  for (Family f : {kSpheres, kBoxes, kQuads, kCylinders, kBoxEdges, kGrids}) {
    std::size_t n = m.opaqueCounts[f];
    GLuint buffer = m.opaqueBuffers[f].get();
    if (f == kSpheres && n > 0 && m.cullingApplies()) {
      const Impl::CullSlot& slot = m.culledFor(view, stats_);
      buffer = slot.buffer.get();
      n = slot.visible;
    }
    // Cylinder impostors: two programs over the same instances, the ray-cast one for the thick
    // cylinders and the thin one for the rest (each drops the other's in its vertex shader).
    const bool twoCylinderPrograms = f == kCylinders && m.cylinderImpostors();
    if (n == 0 ||
        !useProgram(m.programFor(f), m.programIdFor(f), view, shading_, kLit[f], twoCylinderPrograms, f == kQuads)) {
      continue;
    }
    setCulling(m.cullBackFaces(f));
    glBindVertexArray(m.meshFor(f).vertexArray());
    pointInstanceAttributes(f, buffer, 0);
    if (twoCylinderPrograms) {
      m.meshFor(f).drawInstanced(int(n));
      if (useProgram(m.programs[kThinCylinderProgram], kThinCylinderProgram, view, shading_, kLit[f])) {
        m.meshFor(f).drawInstanced(int(n));
        ++stats_.drawCalls;
      }
    } else {
      m.meshFor(f).drawInstanced(int(n));
    }
    ++stats_.drawCalls;
  }

  // 3. The haze (a dense screen's faded rays): near first, each fragment behind the haze drawn
  // before it dropped (Impl::drawHazeNearFirst), or where the target does not allow that, every
  // haze fragment blended (Impl::drawHazeBlended).
  if (m.hazeCount > 0) {
    stats_.hazeNearFirst = m.drawHazeNearFirst(view, shading_, stats_);
    if (!stats_.hazeNearFirst) m.drawHazeBlended(view, shading_, stats_);
  }
  restoreDefaults();
}

void GeometryPass::drawTransparent(const View& view) {
  Impl& m = *impl_;
  m.sortTransparent(view.eyePosition());
  if (m.items.empty()) return;
  const std::vector<std::uint32_t> slot = m.uploadTransparentInOrder();

  // Draw the runs: blended, depth tested against the opaque pass, not written (the grey box
  // must not hide the rays inside it, nor the screen the rays behind it).
  glViewport(view.viewport.x, view.viewport.y, view.viewport.z, view.viewport.w);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  for (std::size_t k = 0; k < m.items.size();) {
    const Family f = m.items[k].family;
    std::size_t end = k + 1;
    while (end < m.items.size() && m.items[end].family == f) ++end;
    if (useProgram(m.programFor(f), m.programIdFor(f), view, shading_, kLit[f], false, f == kQuads)) {
      glBindVertexArray(m.meshFor(f).vertexArray());
      pointInstanceAttributes(f, m.transparentBuffers[f].get(), slot[k]);
      const int count = int(end - k);
      if (f == kBoxes) {
        // A box seen through itself: its far faces first, then its near ones.
        glEnable(GL_CULL_FACE);
        glCullFace(GL_FRONT);
        m.meshes[f].drawInstanced(count);
        glCullFace(GL_BACK);
        m.meshes[f].drawInstanced(count);
        stats_.drawCalls += 2;
      } else {
        setCulling(m.cullBackFaces(f));
        m.meshFor(f).drawInstanced(count);
        ++stats_.drawCalls;
      }
    }
    k = end;
  }
  restoreDefaults();
}

void GeometryPass::draw(const GeometryList& list, const View& view) {
  upload(list);
  drawOpaque(view);
  drawTransparent(view);
}

void GeometryPass::drawOver(const GeometryList& list, const View& view) {
  glEnable(GL_SCISSOR_TEST);
  glScissor(view.viewport.x, view.viewport.y, view.viewport.z, view.viewport.w);
  glDepthMask(GL_TRUE);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  draw(list, view);
}

}  // namespace vvrt::engine
