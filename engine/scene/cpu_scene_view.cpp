// The teaching scene's observer view on the CPU (cpu_scene_view.h), in the GL frame's order
// (engine/render/frame_renderer.cpp): geometry target, volume over it, translucent geometry.
#include "vvrt/engine/scene/cpu_scene_view.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include "vvrt/engine/render/geometry_pass.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/engine/scene/scene_shapes.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/engine/session/teaching_session.h"
#include "vvrt/raycast/camera_frame.h"
#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/tracer.h"

namespace vvrt::engine {

namespace {
glm::vec3 quantise(glm::vec3 c) { return glm::floor(glm::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f) / 255.0f; }

template <class F>
void forRows(int height, int threads, F&& row) {
  const int count =
      std::max(1, std::min(threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency())), height));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int y = next.fetch_add(1); y < height; y = next.fetch_add(1)) row(y);
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < count; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}
}  // namespace

CpuSceneView renderSceneViewCpu(const Scene& scene, std::shared_ptr<const Volume> volume,
                                const CpuSceneViewOptions& viewOptions) {
  const int threads = viewOptions.threads;
  const auto start = std::chrono::steady_clock::now();
  CpuSceneView out;
  const int W = scene.imageSize.x, H = scene.imageSize.y;
  // The session as the GL scene view's LiveScene holds it: the screen's rays stop at the meshes.
  const auto meshes = std::make_shared<const std::vector<MeshAsset>>(loadSceneMeshes(scene.meshes));
  TeachingSession session(scene, volume);
  session.setMeshes(meshes);
  const TeachingSceneOptions& options = viewOptions.scene;
  const std::vector<RayRecord>& rays = session.records();
  const TeachingSceneInput input{session.scene(), session.volume().worldExtent(), rays, session.up(),
                                 session.volume().dims()};
  const GeometryList list = buildTeachingScene(input, options, nullptr);  // the whole picture, no animation

  const Camera& camera = scene.camera;
  const View view = pinholeView(camera.eye, camera.target, camera.up, camera.fovDegrees, scene.imageSize);
  SceneShapes shapes;
  shapes.build(list, meshes.get(), view);
  out.bvhMs = shapes.buildMs();
  out.shapes = shapes.shapeCount();

  const GeometryShading shading;  // the geometry pass's defaults
  const RenderSettings& settings = session.scene().render;
  const CameraFrame frame(camera);
  // The views' near plane clips geometry (pinholeView's zNear).
  constexpr float kZNear = 0.01f;
  const std::size_t n = std::size_t(W) * std::size_t(H);
  std::vector<float> distance(n);
  std::vector<glm::vec3> behind(n);
  std::vector<SceneShapes::RayContext> contexts(n);
  std::atomic<std::size_t> geometryPixels{0};
  // With haze in the frame, the volume takes the geometry's colour where there is no depth too
  // (volume_pass.frag geometryColourWithoutDepth).
  const bool colourWithoutDepth = !list.hazeCylinders.empty() || !options.showPreview;
  forRows(H, threads, [&](int py) {
    std::size_t hitsHere = 0;
    for (int px = 0; px < W; ++px) {
      const std::size_t i = std::size_t(py) * std::size_t(W) + std::size_t(px);
      SceneShapes::RayContext& ray = contexts[i];
      ray.origin = camera.eye;
      ray.direction = frame.pixelDirection(float(px), float(py), W, H);
      ray.dx = frame.pixelDirection(float(px + 1), float(py), W, H);
      ray.dy = frame.pixelDirection(float(px), float(py + 1), W, H);
      ray.tMin = kZNear / glm::dot(ray.direction, frame.F);
      const SceneShapes::Behind b = shapes.behind(ray, settings.background, shading, settings);
      if (b.any) ++hitsHere;
      behind[i] = b.colour;
      // A finite distance makes the tracer take the colour; past any box it cuts nothing.
      distance[i] = std::isfinite(b.distance) ? b.distance
                    : colourWithoutDepth      ? std::numeric_limits<float>::max()
                                              : std::numeric_limits<float>::infinity();
    }
    geometryPixels += hitsHere;
  });
  out.geometryPixels = geometryPixels;

  Image picture(W, H);
  if (options.showPreview) {
    RenderSettings picked = settings;
    Tracer tracer(session.volume(), session.scene().transferFunction, picked, session.scene().model);
    // The macro cells and gradient table the session built for the screen's rays (and its
    // bricked copy), not a second set of its own.
    session.shareVolumeData(tracer);
    ImageRenderOptions io;
    io.threads = threads;
    io.geometry = GeometryLayer{distance.data(), behind.data()};
    picture = tracer.render(camera, W, H, io);
  } else {
    picture.pixels = behind;
  }
  // The volume pass writes an 8-bit target; the translucent geometry blends over it.
  forRows(H, threads, [&](int py) {
    for (int px = 0; px < W; ++px) {
      const std::size_t i = std::size_t(py) * std::size_t(W) + std::size_t(px);
      const float opaque = std::isfinite(distance[i]) && distance[i] < std::numeric_limits<float>::max()
                               ? distance[i]
                               : std::numeric_limits<float>::infinity();
      picture.pixels[i] = shapes.over(contexts[i], quantise(picture.pixels[i]), opaque, shading);
    }
  });
  out.image = std::move(picture);
  if (viewOptions.silhouettes) {
    out.silhouette.assign(n, false);
    std::atomic<std::size_t> count{0};
    forRows(H, threads, [&](int py) {
      std::size_t here = 0;
      for (int px = 0; px < W; ++px) {
        const std::size_t i = std::size_t(py) * std::size_t(W) + std::size_t(px);
        const SceneShapes::RayContext& ray = contexts[i];
        const SceneShapes::RayIdentity centre =
            shapes.identity(ray.origin, ray.direction, ray.tMin, colourWithoutDepth);
        bool differs = false;
        for (const bool thin : {true, false}) {
          const float d = thin ? viewOptions.thinOffset : viewOptions.solidOffset;
          for (const glm::vec2 o : {glm::vec2(d, 0), glm::vec2(-d, 0), glm::vec2(0, d), glm::vec2(0, -d)}) {
            if (differs) break;
            const glm::vec3 D = frame.pixelDirection(float(px) + o.x, float(py) + o.y, W, H);
            const SceneShapes::RayIdentity moved =
                shapes.identity(ray.origin, D, kZNear / glm::dot(D, frame.F), colourWithoutDepth);
            differs = thin ? moved.thin != centre.thin : moved.solid != centre.solid;
          }
        }
        out.silhouette[i] = differs;
        here += differs ? 1 : 0;
      }
      count += here;
    });
    out.silhouettePixels = count;
  }
  out.totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace vvrt::engine
