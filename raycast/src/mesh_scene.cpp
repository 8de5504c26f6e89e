// Embree 3 for the meshes of a hybrid scene (RENDERING.md §10): one BVH over every triangle of
// every placed mesh, built robust (watertight: a ray through a shared edge hits one of the two
// triangles, never slips between them), and the per-pixel layer the tracer composites over.
#include "vvrt/raycast/mesh_scene.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include <embree3/rtcore.h>

#include "embree_ray.h"
#include "vvrt/raycast/camera_frame.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/surface_shading.h"

namespace vvrt {

struct MeshScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {
std::string embreeError(RTCDevice device) {
  switch (rtcGetDeviceError(device)) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_UNSUPPORTED_CPU: return "this CPU is not supported";
    case RTC_ERROR_CANCELLED: return "cancelled";
    default: return "unknown error";
  }
}
}  // namespace

MeshScene::MeshScene(const std::vector<MeshAsset>& meshes) : impl_(std::make_unique<Impl>()), meshes_(meshes) {
  const auto start = std::chrono::steady_clock::now();
  // One worker thread per call of ours is Embree's default; "verbose=0" keeps it quiet.
  impl_->device = rtcNewDevice("verbose=0");
  if (!impl_->device) throw InputError("meshes: Embree could not start (rtcNewDevice failed)");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    for (std::size_t p = 0; p < meshes[m].parts.size(); ++p) {
      const MeshPart& part = meshes[m].parts[p];
      if (part.triangleCount() == 0) continue;
      RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
      // Embree's own buffers carry the padding its SIMD loads read past the last vertex.
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), part.positions.size()));
      auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), part.triangleCount()));
      if (!v || !idx) {
        rtcReleaseGeometry(g);
        throw InputError(meshes[m].name + ": Embree could not hold the mesh (" + embreeError(impl_->device) + ")");
      }
      for (std::size_t i = 0; i < part.positions.size(); ++i) {
        v[3 * i] = part.positions[i].x;
        v[3 * i + 1] = part.positions[i].y;
        v[3 * i + 2] = part.positions[i].z;
      }
      std::copy(part.indices.begin(), part.indices.begin() + std::ptrdiff_t(part.triangleCount() * 3), idx);
      rtcCommitGeometry(g);
      const unsigned id = rtcAttachGeometry(impl_->scene, g);
      rtcReleaseGeometry(g);
      if (geometryParts_.size() <= id) geometryParts_.resize(id + 1, {-1, -1});
      geometryParts_[id] = {int(m), int(p)};
      triangles_ += part.triangleCount();
    }
  }
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE)
    throw InputError("meshes: Embree could not build the scene's BVH (" + embreeError(impl_->device) + ")");
  buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

MeshScene::~MeshScene() = default;

MeshHit MeshScene::intersect(glm::vec3 origin, glm::vec3 direction, float tMin) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh =
      detail::embreeRayHit(origin, direction, std::max(tMin, 0.0f), std::numeric_limits<float>::infinity(), ~0u);
  rtcIntersect1(impl_->scene, &context, &rh);
  MeshHit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID || rh.hit.geomID >= geometryParts_.size()) return h;
  h.hit = true;
  h.t = rh.ray.tfar;
  h.mesh = geometryParts_[rh.hit.geomID].first;
  h.part = geometryParts_[rh.hit.geomID].second;
  h.triangle = rh.hit.primID;
  h.barycentric = glm::vec2(rh.hit.u, rh.hit.v);
  return h;
}

glm::vec3 MeshScene::colourAt(const MeshHit& hit, glm::vec3 origin, glm::vec3 direction,
                              const RenderSettings& s) const {
  return meshColourAt(meshes_[std::size_t(hit.mesh)], hit.part, hit.triangle, hit.barycentric, hit.t, origin, direction,
                      s);
}

glm::vec3 meshColourAt(const MeshAsset& mesh, int partIndex, unsigned int triangle, glm::vec2 barycentric,
                       float distance, glm::vec3 origin, glm::vec3 direction, const RenderSettings& s) {
  const MeshPart& part = mesh.parts[std::size_t(partIndex)];
  const std::size_t t = std::size_t(triangle) * 3;
  const std::uint32_t i0 = part.indices[t], i1 = part.indices[t + 1], i2 = part.indices[t + 2];
  const float u = barycentric.x, v = barycentric.y, w = 1.0f - u - v;
  // The vertex normals interpolated as the rasteriser does (perspective-correct barycentrics are
  // the ray's own), then normalised (§10).
  glm::vec3 N = part.normals[i0] * w + part.normals[i1] * u + part.normals[i2] * v;
  const float len = glm::length(N);
  N = len > 0.0f ? N / len : glm::vec3(0.0f, 0.0f, 1.0f);
  glm::vec4 base = part.baseColour;
  if (part.texture >= 0 && !part.uvs.empty()) {
    const glm::vec2 uv = part.uvs[i0] * w + part.uvs[i1] * u + part.uvs[i2] * v;
    base *= mesh.textures[std::size_t(part.texture)].sample(uv);
  }
  const glm::vec3 P = origin + direction * distance;
  const glm::vec3 V = -direction;
  const glm::vec3 L = s.pointLight ? glm::normalize(*s.pointLight - P) : V;
  return shadeSurface(glm::vec3(base), N, L, V, s.ambient, s.diffuse, s.specular, s.shininess);
}

glm::vec3 MeshScene::storedColourAt(const MeshHit& hit, glm::vec3 origin, glm::vec3 direction,
                                    const RenderSettings& settings) const {
  const glm::vec3 g = glm::clamp(colourAt(hit, origin, direction, settings), 0.0f, 1.0f);
  return glm::floor(g * 255.0f + 0.5f) / 255.0f;
}

MeshLayer MeshScene::layer(const Camera& camera, int width, int height, const RenderSettings& settings,
                           int threads) const {
  camera.validate();
  MeshLayer out;
  const std::size_t n = std::size_t(width) * std::size_t(height);
  out.distance.assign(n, std::numeric_limits<float>::infinity());
  out.colour.assign(n, glm::vec3(0.0f));
  const CameraFrame frame(camera);
  const int count =
      std::max(1, std::min(threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency())), height));
  std::atomic<int> nextRow{0};
  std::vector<std::size_t> hits(std::size_t(count), 0);
  auto worker = [&](int id) {
    for (int py = nextRow.fetch_add(1); py < height; py = nextRow.fetch_add(1)) {
      for (int px = 0; px < width; ++px) {
        const glm::vec3 D = frame.pixelDirection(float(px), float(py), width, height);
        // The near cut of §3 applies to meshes too (§10): t ≥ n/(D·F).
        const float tMin = camera.nearCut > 0.0f ? camera.nearCut / glm::dot(D, frame.F) : 0.0f;
        const MeshHit h = intersect(camera.eye, D, tMin);
        if (!h.hit) continue;
        const std::size_t i = std::size_t(py) * std::size_t(width) + std::size_t(px);
        out.distance[i] = h.t;
        out.colour[i] = storedColourAt(h, camera.eye, D, settings);
        ++hits[std::size_t(id)];
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < count; ++i) pool.emplace_back(worker, i);
  worker(0);
  for (auto& t : pool) t.join();
  for (std::size_t h : hits) out.hits += h;
  return out;
}

}  // namespace vvrt
