#include "vvrt/engine/session/teaching_session.h"

#include <cmath>

#include "vvrt/raycast/camera_frame.h"
#include "vvrt/raycast/error.h"

namespace vvrt::engine {

namespace {
bool sameSettings(const RenderSettings& a, const RenderSettings& b) {
  return a.compositing == b.compositing && a.stepVoxels == b.stepVoxels && a.earlyTermination == b.earlyTermination &&
         a.opacityCutoff == b.opacityCutoff && a.isoValue == b.isoValue && a.lighting == b.lighting &&
         a.opacityCorrection == b.opacityCorrection && a.background == b.background && a.ambient == b.ambient &&
         a.diffuse == b.diffuse && a.specular == b.specular && a.shininess == b.shininess &&
         a.pointLight == b.pointLight && a.maxSegments == b.maxSegments && a.skipEmptySpace == b.skipEmptySpace &&
         a.jitter == b.jitter && a.clipPlanes == b.clipPlanes && a.clipBox == b.clipBox;
}
bool sameCamera(const Camera& a, const Camera& b) {
  return a.eye == b.eye && a.target == b.target && a.up == b.up && a.fovDegrees == b.fovDegrees &&
         a.nearCut == b.nearCut;
}
}  // namespace

TeachingSession::TeachingSession(Scene scene, std::shared_ptr<const Volume> volume)
    : scene_(std::move(scene)), volume_(std::move(volume)) {
  VVRT_CHECK(volume_ != nullptr, "a session needs a volume");
  scene_.validate();
  up_ = resolveUpAxis(scene_, *volume_);
}

void TeachingSession::setVolume(std::shared_ptr<const Volume> volume, const VolumeSource& source) {
  VVRT_CHECK(volume != nullptr, "setVolume needs a volume");
  volume_ = std::move(volume);
  scene_.volume = source;
  up_ = resolveUpAxis(scene_, *volume_);
  cells_.reset();
  gradients_.reset();
  bricks_.reset();
  tracerStale_ = recordsStale_ = true;
  ++volumeRevision_;
}

void TeachingSession::setTransferFunction(const TransferFunction& tf) {
  if (tf.points().size() == scene_.transferFunction.points().size()) {
    bool same = true;
    for (std::size_t i = 0; i < tf.points().size() && same; ++i) {
      same = tf.points()[i].density == scene_.transferFunction.points()[i].density &&
             tf.points()[i].rgba == scene_.transferFunction.points()[i].rgba;
    }
    if (same) return;
  }
  scene_.transferFunction = tf;
  tracerStale_ = recordsStale_ = true;
  ++tfRevision_;
}

void TeachingSession::setRenderSettings(const RenderSettings& settings) {
  if (sameSettings(settings, scene_.render)) return;
  settings.validate();
  scene_.render = settings;
  tracerStale_ = recordsStale_ = true;
  ++settingsRevision_;
}

void TeachingSession::setModel(const ModelTransform& model) {
  if (model.translation == scene_.model.translation && model.rotationDegrees == scene_.model.rotationDegrees &&
      model.scale == scene_.model.scale) {
    return;
  }
  model.validate();
  scene_.model = model;
  tracerStale_ = recordsStale_ = true;
  ++settingsRevision_;
}

void TeachingSession::setVirtualScreen(const VirtualScreen& screen) {
  const VirtualScreen& old = scene_.virtualScreen;
  if (screen.width == old.width && screen.height == old.height && screen.supersample == old.supersample &&
      screen.screenDistance == old.screenDistance && sameCamera(screen.camera, old.camera)) {
    return;
  }
  screen.validate();
  // The screen's distance only moves where its quads are drawn, not the rays.
  const bool raysChange = screen.width != old.width || screen.height != old.height ||
                          screen.supersample != old.supersample || !sameCamera(screen.camera, old.camera);
  scene_.virtualScreen = screen;
  if (raysChange) recordsStale_ = true;
}

void TeachingSession::setObserverCamera(const Camera& camera) {
  camera.validate();
  scene_.camera = camera;
}

void TeachingSession::setImageSize(glm::ivec2 size) { scene_.imageSize = size; }

const Tracer& TeachingSession::tracer() {
  if (tracerStale_ || !tracer_) {
    tracer_ = std::make_unique<Tracer>(*volume_, scene_.transferFunction, scene_.render, scene_.model);
    // The records trace rays one by one (no image render, which alone reads the bricked copy).
    shareCellsAndGradients(*tracer_);
    tracerStale_ = false;
  }
  return *tracer_;
}

void TeachingSession::shareVolumeData(Tracer& tracer) {
  shareCellsAndGradients(tracer);
  if (VoxelBricks::suits(*volume_)) {
    if (!bricks_) bricks_ = std::make_shared<const VoxelBricks>(*volume_);
    tracer.setVoxelBricks(bricks_);
  }
}

// The macro cells and the lit march's gradient table depend on the volume only: built when first
// asked for, kept across TF and settings changes, dropped with the volume.
void TeachingSession::shareCellsAndGradients(Tracer& tracer) {
  if (!cells_) cells_ = std::make_shared<const MacroCellGrid>(*volume_);
  tracer.setMacroCells(cells_);
  if (tracer.readsGradientTable()) {
    if (!gradients_) gradients_ = std::make_shared<const GradientTable>(*volume_);
    tracer.setGradientTable(gradients_);
  }
}

void TeachingSession::setMeshes(std::shared_ptr<const std::vector<MeshAsset>> meshes) {
  meshScene_.reset();
  meshes_ = std::move(meshes);
  if (meshes_ && !meshes_->empty()) meshScene_ = std::make_unique<MeshScene>(*meshes_);
  recordsStale_ = true;
}

void TeachingSession::setMeshPlacement(std::size_t index, const MeshPlacement& placement) {
  if (index >= scene_.meshes.size()) return;
  placement.transform.validate();
  scene_.meshes[index] = placement;
}

void TeachingSession::setMeshPlacements(const std::vector<MeshPlacement>& placements) {
  for (const MeshPlacement& p : placements) p.transform.validate();
  scene_.meshes = placements;
}

const std::vector<RayRecord>& TeachingSession::records() {
  if (recordsStale_ || tracerStale_) {
    const Tracer& t = tracer();
    const VirtualScreen& vs = scene_.virtualScreen;
    if (!meshScene_) {
      records_ = t.traceScreen(vs.camera, vs.width, vs.height, vs.supersample);
    } else {
      // Each ray (each of a pixel's k² sub-rays) cut at its nearest triangle (t ≥ the near cut),
      // the mesh's colour behind (§10).
      vs.camera.validate();
      const CameraFrame frame(vs.camera);
      const int subRays = superSampleCount(vs.supersample);
      records_.clear();
      for (int py = 0; py < vs.height; ++py) {
        for (int px = 0; px < vs.width; ++px) {
          for (int sub = 0; sub < subRays; ++sub) {
            glm::vec3 o, d;
            Tracer::subPixelRay(vs.camera, vs.width, vs.height, px, py, vs.supersample, sub, o, d);
            const float tMin = vs.camera.nearCut > 0.0f ? vs.camera.nearCut / glm::dot(d, frame.F) : 0.0f;
            const MeshHit hit = meshScene_->intersect(o, d, tMin);
            records_.push_back(
                t.trace(o, d, hit.t, hit.hit ? meshScene_->storedColourAt(hit, o, d, scene_.render) : glm::vec3(-1.0f),
                        NearCut{vs.camera.nearCut, frame.F}));
          }
        }
      }
    }
    ++traceCount_;
    recordsStale_ = false;
  }
  return records_;
}

}  // namespace vvrt::engine
