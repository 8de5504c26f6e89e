// The geometry pass: one program per primitive family (cylinders, spheres, matrix-placed meshes,
// lines), one instanced draw per family and pass, a per-view back-to-front sort of the few
// transparent instances. GLSL 3.30 so it runs on the 3.3 fallback context as well.
//
// Spheres are ray-cast impostors: one quad per instance that covers the sphere's projection, a
// fragment shader that intersects the eye ray with the sphere, discards misses and writes the
// hit's depth and normal. Sample spheres are most of the teaching scene (10^5 of them), and a
// 12×8 mesh costs 168 triangles each where the impostor costs 2 and is exactly round.
#include "render/geometry_pass.h"

#include <glad/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "gl/gl_check.h"
#include "gl/gl_log.h"
#include "gl/shader.h"
#include "render/mesh.h"

namespace vvrt::engine {

void GeometryList::clear() {
  cylinders.clear();
  spheres.clear();
  boxes.clear();
  quads.clear();
  boxEdges.clear();
  grids.clear();
}

std::size_t GeometryList::instanceCount() const {
  return cylinders.size() + spheres.size() + boxes.size() + quads.size() + boxEdges.size() + grids.size();
}

namespace {

// ---- shaders ----------------------------------------------------------------------------------

// GeometryShading's ambient + Lambert, in eye space (the view matrix is rigid, so its 3×3 part
// maps normals). N is unit length.
constexpr const char* kShading = R"(
uniform vec3 uLightEye;
uniform float uAmbient;
uniform float uDiffuse;
vec3 shade(vec3 colour, vec3 N) {
  return colour * (uAmbient + uDiffuse * max(dot(N, uLightEye), 0.0));
}
)";

// Shared by the rasterised families. Back faces (the grey box's far side, a quad from behind)
// are lit as front faces.
constexpr const char* kFragment = R"(
in vec3 vNormalEye;
in vec4 vColour;
uniform int uLit;
out vec4 fragColour;
void main() {
  vec3 c = vColour.rgb;
  if (uLit != 0) {
    vec3 N = normalize(vNormalEye);
    if (!gl_FrontFacing) N = -N;
    c = shade(c, N);
  }
  fragColour = vec4(c, vColour.a);
}
)";

constexpr const char* kCommonVertex = R"(
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uView;
uniform mat4 uProjection;
// World size of one pixel at eye distance 1 (perspective) or anywhere (orthographic).
uniform float uPixelScale;
uniform int uPerspective;
out vec3 vNormalEye;
out vec4 vColour;
float worldPerPixel(vec3 world) {
  float distance = max(-(uView * vec4(world, 1.0)).z, 0.0);
  return uPerspective != 0 ? uPixelScale * distance : uPixelScale;
}
void emit(vec3 world, vec3 normal, vec4 colour) {
  vNormalEye = mat3(uView) * normal;
  vColour = colour;
  gl_Position = uProjection * (uView * vec4(world, 1.0));
}
)";

// The unit cylinder (z from 0 to 1, radius 1) laid along start→end in an orthonormal frame
// (u, v, w) with u × v = w, so the winding stays counter-clockwise outside.
constexpr const char* kCylinderVertex = R"(
layout(location = 2) in vec4 iStartRadius;
layout(location = 3) in vec4 iEndMinPixels;
layout(location = 4) in vec4 iColour;
void main() {
  vec3 a = iStartRadius.xyz;
  vec3 axis = iEndMinPixels.xyz - a;
  float len = length(axis);
  vec3 w = len > 0.0 ? axis / len : vec3(0.0, 0.0, 1.0);
  vec3 helper = abs(w.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
  vec3 u = normalize(cross(helper, w));
  vec3 v = cross(w, u);
  vec3 centre = a + axis * aPosition.z;
  float r = max(iStartRadius.w, iEndMinPixels.w * worldPerPixel(centre));
  vec3 world = centre + (u * aPosition.x + v * aPosition.y) * r;
  emit(world, u * aNormal.x + v * aNormal.y + w * aNormal.z, iColour);
}
)";

// The unit sphere mesh scaled and moved (the fallback when impostors are switched off).
constexpr const char* kSphereMeshVertex = R"(
layout(location = 2) in vec4 iCentreRadius;
layout(location = 4) in vec4 iColour;
void main() {
  emit(iCentreRadius.xyz + aPosition * iCentreRadius.w, aNormal, iColour);
}
)";

// Sphere impostor, vertex half: the unit quad's corner (aPosition.xy in [−1,1]²) placed in eye
// space on the plane that touches the sphere's near side, perpendicular to the eye→centre
// direction F. Every eye ray that meets the sphere crosses that plane inside the tangent cone
// (half-angle asin(r/D) for centre distance D), whose radius there is (D − r)·r/√(D² − r²); a
// square of that half-size holds the cone's section, so the quad covers the sphere's projection
// under any projection matrix with the eye at the origin (symmetric, off-axis, stereo).
// Orthographic: rays along −z, the quad faces +z at the sphere's front with half-size r.
constexpr const char* kSphereImpostorVertex = R"(
layout(location = 2) in vec4 iCentreRadius;
layout(location = 4) in vec4 iColour;
out vec3 vQuadEye;           // the quad point in eye space (a point on this fragment's eye ray)
out vec3 vQuadFromCentre;    // the same point relative to the sphere's centre (small numbers)
flat out float vRadius;
void main() {
  vec3 C = (uView * vec4(iCentreRadius.xyz, 1.0)).xyz;
  float r = iCentreRadius.w;
  vec3 F = vec3(0.0, 0.0, -1.0);
  float halfSize = r;
  vec3 planeCentre = C + vec3(0.0, 0.0, r);
  if (uPerspective != 0) {
    float D = length(C);
    if (D <= r) {  // the eye inside the sphere: nothing to see from outside, drop it
      gl_Position = vec4(0.0, 0.0, 2.0, 1.0);
      vQuadEye = vQuadFromCentre = vec3(0.0);
      vRadius = 0.0;
      vColour = iColour;
      vNormalEye = vec3(0.0, 0.0, 1.0);
      return;
    }
    F = C / D;
    halfSize = (D - r) * r / sqrt((D - r) * (D + r));
    planeCentre = F * (D - r);
  }
  // A frame (R, U, −F), right-handed, so the quad winds counter-clockwise towards the eye.
  vec3 helper = abs(F.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  vec3 R = normalize(cross(F, helper));
  vec3 U = cross(R, F);
  vec3 offset = (R * aPosition.x + U * aPosition.y) * halfSize;
  vQuadEye = planeCentre + offset;
  vQuadFromCentre = -F * r + offset;  // planeCentre − C, without cancelling two large vectors
  vRadius = r;
  vColour = iColour;
  vNormalEye = -F;
  gl_Position = uProjection * vec4(vQuadEye, 1.0);
}
)";

// Sphere impostor, fragment half: the eye ray through this fragment, o + t·d with o the quad
// point, against |p − C| = r. Solved from the ray's closest approach to the centre (not the
// textbook quadratic, whose b² − c cancels to nothing for a 10⁻³ sphere three units away):
// closest = (o − C) − ((o − C)·d) d, h² = r² − |closest|², hit at t = −(o − C)·d − h, normal
// (closest − h d)/r. The depth is the hit's, through the same projection and depth range as
// the rasterised geometry, so the volume pass composites against the true surface.
constexpr const char* kSphereImpostorFragment = R"(
in vec3 vQuadEye;
in vec3 vQuadFromCentre;
flat in float vRadius;
in vec4 vColour;
uniform mat4 uProjection;
uniform int uPerspective;
uniform int uLit;
out vec4 fragColour;
void main() {
  vec3 d = uPerspective != 0 ? normalize(vQuadEye) : vec3(0.0, 0.0, -1.0);
  float along = dot(vQuadFromCentre, d);
  vec3 closest = vQuadFromCentre - along * d;
  float h2 = vRadius * vRadius - dot(closest, closest);
  if (h2 < 0.0) discard;
  float h = sqrt(h2);
  vec3 hitEye = vQuadEye + (-along - h) * d;
  vec4 clip = uProjection * vec4(hitEye, 1.0);
  if (clip.z < -clip.w) discard;  // before the near plane: clipped, as a mesh would be
  gl_FragDepth = 0.5 * (gl_DepthRange.diff * (clip.z / clip.w) + gl_DepthRange.near + gl_DepthRange.far);
  vec3 N = (closest - h * d) / vRadius;
  fragColour = vec4(uLit != 0 ? shade(vColour.rgb, normalize(N)) : vColour.rgb, vColour.a);
}
)";

// Boxes and quads: affine placements (rotation, non-uniform scale, translation). Their normals
// are axis-aligned in the unit mesh, so M·n keeps the right direction under any axis scaling.
constexpr const char* kMeshVertex = R"(
layout(location = 2) in mat4 iTransform;
layout(location = 6) in vec4 iColour;
void main() {
  vec4 world = iTransform * vec4(aPosition, 1.0);
  vec3 n = mat3(iTransform) * aNormal;
  emit(world.xyz / world.w, length(n) > 0.0 ? normalize(n) : vec3(0.0, 0.0, 1.0), iColour);
}
)";

// Lines may be placed projectively (a frustum is the cube's edges under an inverse
// view-projection): clip = P·V·(M·p) with no divide in between, which is the same projective
// point and keeps straight lines straight.
constexpr const char* kLineVertex = R"(
layout(location = 2) in mat4 iTransform;
layout(location = 6) in vec4 iColour;
void main() {
  vNormalEye = vec3(0.0, 0.0, 1.0);
  vColour = iColour;
  gl_Position = uProjection * (uView * (iTransform * vec4(aPosition, 1.0)));
}
)";

// ---- families ---------------------------------------------------------------------------------

enum Family { kCylinders, kSpheres, kBoxes, kQuads, kBoxEdges, kGrids, kFamilyCount };
enum Program { kCylinderProgram, kSphereProgram, kMeshProgram, kLineProgram, kSphereMeshProgram, kProgramCount };

constexpr std::array<Program, kFamilyCount> kProgramOf = {kCylinderProgram, kSphereProgram, kMeshProgram,
                                                          kMeshProgram,     kLineProgram,   kLineProgram};
constexpr std::array<std::size_t, kFamilyCount> kStride = {sizeof(CylinderInstance), sizeof(SphereInstance),
                                                           sizeof(MeshInstance),     sizeof(MeshInstance),
                                                           sizeof(MeshInstance),     sizeof(MeshInstance)};
constexpr std::array<bool, kFamilyCount> kLit = {true, true, true, false, false, false};

static_assert(sizeof(CylinderInstance) == 48 && sizeof(SphereInstance) == 32 && sizeof(MeshInstance) == 80,
              "instance structs must be tightly packed floats (their layout is the vertex format)");

const void* offset(std::size_t bytes) { return reinterpret_cast<const void*>(bytes); }

// Points the instance attributes of `family` at `buffer`, starting at instance `first`
// (an attribute offset stands in for GL 4.2's base instance).
void pointInstanceAttributes(Family family, GLuint buffer, std::size_t first) {
  const GLsizei stride = GLsizei(kStride[std::size_t(family)]);
  const std::size_t base = first * kStride[std::size_t(family)];
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  const auto attribute = [&](GLuint location, std::size_t bytes) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, 4, GL_FLOAT, GL_FALSE, stride, offset(base + bytes));
    glVertexAttribDivisor(location, 1);
  };
  switch (family) {
    case kCylinders:
      attribute(2, offsetof(CylinderInstance, start));
      attribute(3, offsetof(CylinderInstance, end));
      attribute(4, offsetof(CylinderInstance, colour));
      break;
    case kSpheres:
      attribute(2, offsetof(SphereInstance, centre));
      attribute(4, offsetof(SphereInstance, colour));
      break;
    default:
      for (GLuint column = 0; column < 4; ++column) {
        attribute(2 + column, offsetof(MeshInstance, transform) + column * sizeof(glm::vec4));
      }
      attribute(6, offsetof(MeshInstance, colour));
      break;
  }
}

// The family's vectors in the list, as bytes (all instance structs are plain floats).
struct FamilyData {
  const void* data = nullptr;
  std::size_t count = 0;
};

glm::vec3 centreOf(const CylinderInstance& c) { return 0.5f * (c.start + c.end); }
glm::vec3 centreOf(const SphereInstance& s) { return s.centre; }
glm::vec3 centreOf(const MeshInstance& m) {
  const glm::vec4 c = m.transform[3];
  return c.w != 0.0f ? glm::vec3(c) / c.w : glm::vec3(c);
}
float opacityOf(const CylinderInstance& c) { return c.colour.w; }
float opacityOf(const SphereInstance& s) { return s.colour.w; }
float opacityOf(const MeshInstance& m) { return m.colour.w; }

}  // namespace

struct GeometryPass::Impl {
  std::array<gl::ShaderProgram, kProgramCount> programs{
      gl::ShaderProgram("geometry-cylinders"), gl::ShaderProgram("geometry-sphere-impostors"),
      gl::ShaderProgram("geometry-meshes"), gl::ShaderProgram("geometry-lines"),
      gl::ShaderProgram("geometry-sphere-meshes")};
  std::array<Mesh, kFamilyCount> meshes;  // spheres: the impostor quad
  Mesh sphereMesh;                        // the mesh path's UV sphere
  SphereDrawing sphereDrawing = SphereDrawing::Impostor;
  std::array<GLuint, kFamilyCount> opaqueBuffers{};
  std::array<GLuint, kFamilyCount> transparentBuffers{};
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

  template <class T>
  void split(Family family, const std::vector<T>& all, std::vector<T>& transparent, std::vector<T>& opaque) {
    transparent.clear();
    opaque.clear();
    for (const T& t : all) (opacityOf(t) < 1.0f ? transparent : opaque).push_back(t);
    upload(opaqueBuffers[family], opaque.data(), opaque.size() * sizeof(T));
    opaqueCounts[family] = opaque.size();
  }

  static void upload(GLuint buffer, const void* data, std::size_t bytes) {
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    // Orphan, then fill: the driver need not wait for last frame's draws from this buffer.
    VVRT_GL_CHECK(glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), nullptr, GL_STREAM_DRAW));
    if (bytes > 0) glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), data);
  }

  // Spheres as impostors unless switched off or their program failed to build.
  bool impostors() const {
    return sphereDrawing == SphereDrawing::Impostor && programs[kSphereProgram].state() == gl::ProgramState::Ready;
  }
  gl::ShaderProgram& programFor(Family f) {
    return programs[f == kSpheres && !impostors() ? kSphereMeshProgram : kProgramOf[f]];
  }
  const Mesh& meshFor(Family f) const { return f == kSpheres && !impostors() ? sphereMesh : meshes[f]; }
  // Closed meshes hide their back faces; quads, lines and impostors (a quad facing the eye) are
  // drawn from both sides.
  bool cullBackFaces(Family f) const {
    return f == kCylinders || f == kBoxes || (f == kSpheres && !impostors());
  }

  // Scratch for the opaque halves (kept to reuse their capacity).
  std::vector<CylinderInstance> opaqueCylinders;
  std::vector<SphereInstance> opaqueSpheres;
  std::vector<MeshInstance> opaqueMeshes;
};

GeometryPass::GeometryPass() : impl_(std::make_unique<Impl>()) {
  const std::string version = "#version 330 core";
  const std::array<const char*, kProgramCount> vertexBodies = {kCylinderVertex, kSphereImpostorVertex, kMeshVertex,
                                                               kLineVertex, kSphereMeshVertex};
  for (int p = 0; p < kProgramCount; ++p) {
    const char* fragment = p == kSphereProgram ? kSphereImpostorFragment : kFragment;
    impl_->programs[std::size_t(p)].build(gl::ShaderStageSource{version, {kCommonVertex, vertexBodies[std::size_t(p)]}},
                                          gl::ShaderStageSource{version, {kShading, fragment}});
  }
  // Rays are a few pixels wide: 8 sides look as round as 16 there, at half the triangles.
  impl_->meshes[kCylinders] = Mesh(makeCylinderMesh(8));
  impl_->meshes[kSpheres] = Mesh(makeQuadMesh());
  impl_->sphereMesh = Mesh(makeSphereMesh(12, 8));
  impl_->meshes[kBoxes] = Mesh(makeBoxMesh());
  impl_->meshes[kQuads] = Mesh(makeQuadMesh());
  impl_->meshes[kBoxEdges] = Mesh(makeBoxEdgesMesh());
  impl_->meshes[kGrids] = Mesh(makeGridMesh(GeometryList::kGridCells));
  glGenBuffers(kFamilyCount, impl_->opaqueBuffers.data());
  glGenBuffers(kFamilyCount, impl_->transparentBuffers.data());
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

GeometryPass::~GeometryPass() {
  if (!impl_) return;
  glDeleteBuffers(kFamilyCount, impl_->opaqueBuffers.data());
  glDeleteBuffers(kFamilyCount, impl_->transparentBuffers.data());
}

bool GeometryPass::ready() const {
  return std::all_of(impl_->programs.begin(), impl_->programs.end(),
                     [](const gl::ShaderProgram& p) { return p.state() == gl::ProgramState::Ready; });
}

void GeometryPass::setSphereDrawing(SphereDrawing drawing) { impl_->sphereDrawing = drawing; }
SphereDrawing GeometryPass::sphereDrawing() const { return impl_->sphereDrawing; }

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
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  stats_ = {};
  for (std::size_t count : m.opaqueCounts) stats_.opaqueInstances += count;
  stats_.transparentInstances = m.transparentCylinders.size() + m.transparentSpheres.size();
  for (const auto& v : m.transparentMeshes) stats_.transparentInstances += v.size();
}

namespace {

// Per-view uniforms of one program; returns false when the program is unusable. Only the
// cylinders read the pixel size (their radius floor) and only they and the impostors read
// uPerspective; the others have them compiled out, and setting them would warn.
bool useProgram(gl::ShaderProgram& program, const View& view, const GeometryShading& shading, bool lit,
                bool pixelSized, bool readsPerspective) {
  if (!program.use()) return false;
  program.setUniform("uView", view.view);
  program.setUniform("uProjection", view.projection);
  if (pixelSized) {
    const float height = float(std::max(view.viewport.w, 1));
    program.setUniform("uPixelScale", 2.0f / (std::abs(view.projection[1][1]) * height));
  }
  if (pixelSized || readsPerspective) program.setUniform("uPerspective", view.projection[2][3] != 0.0f ? 1 : 0);
  program.setUniform("uLit", lit ? 1 : 0);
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

void GeometryPass::drawOpaque(const View& view) {
  Impl& m = *impl_;
  stats_.drawCalls = 0;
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
    if (n == 0 || !useProgram(m.programs[kLineProgram], view, shading_, false, false, false)) continue;
    glBindVertexArray(m.meshes[f].vertexArray());
    pointInstanceAttributes(f, m.transparentBuffers[f], 0);
    m.meshes[f].drawInstanced(int(n));
    ++stats_.drawCalls;
  }

  // 2. Opaque instances, depth written: this is the depth the volume pass composites against.
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  for (int fi = 0; fi < kFamilyCount; ++fi) {
    const Family f = Family(fi);
    const std::size_t n = m.opaqueCounts[f];
    if (n == 0 || !useProgram(m.programFor(f), view, shading_, kLit[f], f == kCylinders,
                               f == kSpheres && m.impostors())) {
      continue;
    }
    setCulling(m.cullBackFaces(f));
    glBindVertexArray(m.meshFor(f).vertexArray());
    pointInstanceAttributes(f, m.opaqueBuffers[f], 0);
    m.meshFor(f).drawInstanced(int(n));
    ++stats_.drawCalls;
  }
  restoreDefaults();
}

void GeometryPass::drawTransparent(const View& view) {
  Impl& m = *impl_;
  // 1. Order: every transparent instance by its centre's distance from the eye, far first.
  const glm::vec3 eye = view.eyePosition();
  m.items.clear();
  const auto add = [&](Family f, std::size_t i, glm::vec3 centre) {
    const glm::vec3 d = centre - eye;
    m.items.push_back({glm::dot(d, d), f, std::uint32_t(i)});
  };
  for (std::size_t i = 0; i < m.transparentCylinders.size(); ++i) add(kCylinders, i, centreOf(m.transparentCylinders[i]));
  for (std::size_t i = 0; i < m.transparentSpheres.size(); ++i) add(kSpheres, i, centreOf(m.transparentSpheres[i]));
  for (Family f : {kBoxes, kQuads}) {
    for (std::size_t i = 0; i < m.transparentMeshes[f].size(); ++i) add(f, i, centreOf(m.transparentMeshes[f][i]));
  }
  if (m.items.empty()) return;
  std::stable_sort(m.items.begin(), m.items.end(),
                   [](const Impl::Item& a, const Impl::Item& b) { return a.distance2 > b.distance2; });

  // 2. Each family's instances uploaded in that order, so a run of consecutive items of one
  // family is a contiguous range of its buffer.
  std::array<std::size_t, kFamilyCount> position{};
  std::vector<std::uint32_t> slot(m.items.size());
  {
    std::vector<CylinderInstance> cylinders;
    std::vector<SphereInstance> spheres;
    std::array<std::vector<MeshInstance>, kFamilyCount> meshes;
    for (std::size_t k = 0; k < m.items.size(); ++k) {
      const Impl::Item& item = m.items[k];
      slot[k] = std::uint32_t(position[item.family]++);
      switch (item.family) {
        case kCylinders: cylinders.push_back(m.transparentCylinders[item.index]); break;
        case kSpheres: spheres.push_back(m.transparentSpheres[item.index]); break;
        default: meshes[item.family].push_back(m.transparentMeshes[item.family][item.index]); break;
      }
    }
    Impl::upload(m.transparentBuffers[kCylinders], cylinders.data(), cylinders.size() * sizeof(CylinderInstance));
    Impl::upload(m.transparentBuffers[kSpheres], spheres.data(), spheres.size() * sizeof(SphereInstance));
    for (Family f : {kBoxes, kQuads}) {
      Impl::upload(m.transparentBuffers[f], meshes[f].data(), meshes[f].size() * sizeof(MeshInstance));
    }
  }

  // 3. Draw the runs: blended, depth tested against the opaque pass, not written (the grey box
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
    if (useProgram(m.programFor(f), view, shading_, kLit[f], f == kCylinders, f == kSpheres && m.impostors())) {
      glBindVertexArray(m.meshFor(f).vertexArray());
      pointInstanceAttributes(f, m.transparentBuffers[f], slot[k]);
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

}  // namespace vvrt::engine
