// The one settings model of a running app: the scene (volume source, TF, render settings,
// model transform, virtual camera and screen), the loaded volume, and what is derived from
// them — the CPU tracer's per-ray records for the virtual screen. A change reaches both paths in
// the same frame: the live raycaster reads the same RenderSettings each frame, and the tracer
// re-traces only when an input it depends on changed (nothing is re-traced for an observer
// camera move, a preview toggle or an animation step).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/mesh_scene.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/raycast/up_axis.h"
#include "vvrt/raycast/volume.h"

namespace vvrt::engine {

class TeachingSession {
 public:
  TeachingSession(Scene scene, std::shared_ptr<const Volume> volume);

  const Scene& scene() const { return scene_; }
  const Volume& volume() const { return *volume_; }
  std::shared_ptr<const Volume> volumePtr() const { return volume_; }
  // The world's up (up_axis.h), resolved when the scene or a volume arrives, not on every model
  // change: turning the volume by hand does not tip the floor.
  const UpAxis& upAxis() const { return up_; }
  glm::vec3 up() const { return up_.up; }

  // Setters mark what they change; records are rebuilt lazily by records().
  void setVolume(std::shared_ptr<const Volume> volume, const VolumeSource& source);
  void setTransferFunction(const TransferFunction& tf);
  void setRenderSettings(const RenderSettings& settings);
  void setModel(const ModelTransform& model);
  void setVirtualScreen(const VirtualScreen& screen);
  void setObserverCamera(const Camera& camera);  // the image/observer camera: no re-trace
  void setImageSize(glm::ivec2 size);            // no re-trace
  // The scene's meshes in world space (RENDERING.md §10): the virtual screen's rays stop at them
  // and their colour stands behind (Embree, one BVH rebuilt here when they change). Re-traces.
  void setMeshes(std::shared_ptr<const std::vector<MeshAsset>> meshes);
  // Where mesh `index` of the scene file stands (scene().meshes, what Save writes), after the
  // gizmo moved it; the placed mesh itself comes through setMeshes. No re-trace. An index past the
  // scene's meshes is ignored.
  void setMeshPlacement(std::size_t index, const MeshPlacement& placement);
  // All of them at once (a scene file loaded in the panels, with its meshes through setMeshes).
  void setMeshPlacements(const std::vector<MeshPlacement>& placements);

  // The virtual screen's rays (W·H·k², rows top to bottom, a pixel's k² rays together:
  // superSampleIndex), re-traced if needed.
  const std::vector<RayRecord>& records();
  const Tracer& tracer();
  // Hands a tracer of this session's volume what is built once per volume and kept across TF and
  // settings changes: the macro cells, the gradient table (when its march reads one) and the
  // bricked copy (a uint8 volume). The CPU scene view's image tracer takes them here instead of
  // building a second set beside the session's.
  void shareVolumeData(Tracer& tracer);
  // The same without the bricked copy, for a tracer that renders no large image (the copy is
  // 2.1x the volume; a thumbnail's rays read the volume itself).
  void shareCellsAndGradients(Tracer& tracer);

  // Counters for tests and the UI: how often each derived thing was rebuilt.
  std::uint64_t traceCount() const { return traceCount_; }
  // Bumped on every change that the live raycaster must see (volume, TF, settings, model).
  std::uint64_t volumeRevision() const { return volumeRevision_; }
  std::uint64_t tfRevision() const { return tfRevision_; }
  std::uint64_t settingsRevision() const { return settingsRevision_; }

 private:
  Scene scene_;
  std::shared_ptr<const Volume> volume_;
  UpAxis up_;
  std::shared_ptr<const MacroCellGrid> cells_;
  std::shared_ptr<const GradientTable> gradients_;  // the volume's, for lit tracers (tracer())
  std::shared_ptr<const VoxelBricks> bricks_;       // the volume's bricked copy, for image renders
  std::unique_ptr<Tracer> tracer_;
  std::vector<RayRecord> records_;
  std::shared_ptr<const std::vector<MeshAsset>> meshes_;
  std::unique_ptr<MeshScene> meshScene_;  // over *meshes_; null without meshes
  bool tracerStale_ = true;
  bool recordsStale_ = true;
  std::uint64_t traceCount_ = 0;
  std::uint64_t volumeRevision_ = 1, tfRevision_ = 1, settingsRevision_ = 1;
};

}  // namespace vvrt::engine
