// Embree 3 for the teaching scene's shapes (shape_scene.h): one scene, one geometry per batch,
// the batch's layers as its ray mask (Debian's Embree is built with ray masks).
#include "vvrt/raycast/shape_scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include <embree3/rtcore.h>

#include "embree_ray.h"
#include "vvrt/raycast/error.h"

namespace vvrt {

struct ShapeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  bool dirty = true;
  void newScene(ShapeBuild build) {
    if (scene) rtcReleaseScene(scene);
    scene = rtcNewScene(device);
    // Robust: a ray through a shared triangle edge hits one of the two, never slips between.
    const bool fast = build == ShapeBuild::Fast;
    rtcSetSceneFlags(scene,
                     fast ? RTCSceneFlags(RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_DYNAMIC) : RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, fast ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_MEDIUM);
    dirty = true;
  }
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  // Commits a filled geometry and attaches it with `layers` as its ray mask.
  unsigned attach(RTCGeometry g, unsigned layers) {
    rtcSetGeometryMask(g, layers);
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    dirty = true;
    return id;
  }
};

namespace {
void* newBuffer(RTCDevice device, RTCGeometry g, RTCBufferType type, RTCFormat format, std::size_t stride,
                std::size_t count) {
  void* p = rtcSetNewGeometryBuffer(g, type, 0, format, stride, count);
  if (!p) {
    rtcReleaseGeometry(g);
    throw InputError("teaching scene shapes: Embree could not allocate " + std::to_string(count) + " shapes (error " +
                     std::to_string(int(rtcGetDeviceError(device))) + ")");
  }
  return p;
}
}  // namespace

ShapeScene::ShapeScene() : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice("verbose=0");
  if (!impl_->device) throw InputError("teaching scene shapes: Embree could not start (rtcNewDevice failed)");
  impl_->newScene(ShapeBuild::Medium);
}

ShapeScene::~ShapeScene() = default;

void ShapeScene::clear(ShapeBuild build) {
  impl_->newScene(build);
  shapes_ = 0;
}

unsigned ShapeScene::addSpheres(const std::vector<glm::vec4>& centreRadius, unsigned layers) {
  if (centreRadius.empty()) return RTC_INVALID_GEOMETRY_ID;
  RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  auto* v = static_cast<glm::vec4*>(
      newBuffer(impl_->device, g, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT4, sizeof(glm::vec4), centreRadius.size()));
  std::copy(centreRadius.begin(), centreRadius.end(), v);
  shapes_ += centreRadius.size();
  return impl_->attach(g, layers);
}

namespace {
// Linear curves, each segment its own two vertices (segment i starts at vertex 2i).
RTCGeometry newCurves(RTCDevice device, RTCGeometryType type, const std::vector<glm::vec4>& ends) {
  const std::size_t n = ends.size() / 2;
  RTCGeometry g = rtcNewGeometry(device, type);
  auto* v = static_cast<glm::vec4*>(
      newBuffer(device, g, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT4, sizeof(glm::vec4), 2 * n));
  std::copy(ends.begin(), ends.begin() + std::ptrdiff_t(2 * n), v);
  auto* idx = static_cast<unsigned*>(newBuffer(device, g, RTC_BUFFER_TYPE_INDEX, RTC_FORMAT_UINT, sizeof(unsigned), n));
  for (std::size_t i = 0; i < n; ++i) idx[i] = unsigned(2 * i);
  return g;
}
}  // namespace

unsigned ShapeScene::addCones(const std::vector<glm::vec4>& ends, unsigned layers) {
  if (ends.size() < 2) return RTC_INVALID_GEOMETRY_ID;
  shapes_ += ends.size() / 2;
  return impl_->attach(newCurves(impl_->device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE, ends), layers);
}

unsigned ShapeScene::addRibbons(const std::vector<glm::vec4>& ends, unsigned layers) {
  if (ends.size() < 2) return RTC_INVALID_GEOMETRY_ID;
  shapes_ += ends.size() / 2;
  return impl_->attach(newCurves(impl_->device, RTC_GEOMETRY_TYPE_FLAT_LINEAR_CURVE, ends), layers);
}

unsigned ShapeScene::addTriangles(const std::vector<glm::vec3>& positions, const std::vector<unsigned>& indices,
                                  unsigned layers) {
  const std::size_t n = indices.size() / 3;
  if (n == 0 || positions.empty()) return RTC_INVALID_GEOMETRY_ID;
  for (unsigned i : indices) {
    if (i >= positions.size()) throw InputError("teaching scene shapes: a triangle index past its vertices");
  }
  RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree's own buffers carry the padding its SIMD loads read past the last vertex.
  auto* v = static_cast<float*>(
      newBuffer(impl_->device, g, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT3, 3 * sizeof(float), positions.size()));
  for (std::size_t i = 0; i < positions.size(); ++i) {
    v[3 * i] = positions[i].x;
    v[3 * i + 1] = positions[i].y;
    v[3 * i + 2] = positions[i].z;
  }
  auto* idx = static_cast<unsigned*>(
      newBuffer(impl_->device, g, RTC_BUFFER_TYPE_INDEX, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
  std::copy(indices.begin(), indices.begin() + std::ptrdiff_t(3 * n), idx);
  shapes_ += n;
  return impl_->attach(g, layers);
}

void ShapeScene::commit() {
  const auto start = std::chrono::steady_clock::now();
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE)
    throw InputError("teaching scene shapes: Embree could not build the BVH");
  impl_->dirty = false;
  buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

ShapeHit ShapeScene::intersect(glm::vec3 origin, glm::vec3 direction, unsigned layers, float tMin, float tMax) const {
  ShapeHit h;
  if (impl_->dirty) return h;  // not committed: nothing to hit (commit() first)
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = detail::embreeRayHit(origin, direction, std::max(tMin, 0.0f), tMax, layers);
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.hit = true;
  h.t = rh.ray.tfar;
  h.batch = rh.hit.geomID;
  h.index = rh.hit.primID;
  h.normal = glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  h.uv = glm::vec2(rh.hit.u, rh.hit.v);
  return h;
}

std::size_t ShapeScene::hitsAlong(glm::vec3 origin, glm::vec3 direction, unsigned layers, float tMin, float tMax,
                                  std::size_t maxHits, std::vector<ShapeHit>& out) const {
  out.clear();
  float from = tMin;
  // A sphere or a cone is met twice (in and out) and only its first counts: 2·maxHits + a few
  // steps bound the walk.
  for (std::size_t step = 0; step < 2 * maxHits + 8 && out.size() < maxHits; ++step) {
    const ShapeHit h = intersect(origin, direction, layers, from, tMax);
    if (!h.hit) break;
    const bool seen = std::any_of(out.begin(), out.end(),
                                  [&](const ShapeHit& o) { return o.batch == h.batch && o.index == h.index; });
    if (!seen) out.push_back(h);
    // Just past this hit (relative, so it moves at any distance).
    from = std::nextafter(h.t + std::abs(h.t) * 1e-6f, std::numeric_limits<float>::infinity());
  }
  return out.size();
}

}  // namespace vvrt
