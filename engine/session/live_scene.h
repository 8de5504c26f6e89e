// What a running app draws: the one settings model (TeachingSession) plus the teaching scene's
// view options, the ray animation and the per-frame geometry — and the uploads that keep the
// live raycaster in step with the model. The desktop window, the headset, the UI's panels and
// the headless scene view all share one LiveScene per app, so a change made anywhere reaches
// every view in the same frame.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/engine/render/geometry_pass.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/engine/render/world_texture_pass.h"
#include "vvrt/engine/scene/ray_animation.h"
#include "vvrt/engine/scene/scene_shapes.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/engine/session/teaching_session.h"

namespace vvrt::engine {

class LiveScene {
 public:
  // Loads the scene's meshes (scene.meshes, RENDERING.md §10); a bad mesh file throws MeshError.
  LiveScene(const Scene& scene, std::shared_ptr<const Volume> volume);

  // The meshes every view draws (world space), and a replacement for them (uploaded by the next
  // prepare()).
  const std::vector<MeshAsset>& meshes() const { return *meshes_; }
  void setMeshes(std::vector<MeshAsset> meshes);

  TeachingSession session;
  TeachingSceneOptions sceneOptions;
  RayAnimation animation;
  // Drawn with the teaching scene in every view, set by whoever owns it (the headset's
  // controllers and their aim rays, a pointer): appended to the geometry in prepare().
  GeometryList extraGeometry;
  // Meshes that move, placed each frame by whoever owns them (the headset's controllers, plinth
  // and floor): each asset registered once (addPropMesh, uploaded by prepare(), again after a
  // context reset), its placements in extraMeshes, set anew every frame like extraGeometry
  // (drawn by the mesh pass with the scene's meshes: lit alike, the volume stopping at them;
  // not picked, as extraGeometry is not).
  int addPropMesh(std::shared_ptr<const MeshAsset> asset);
  std::vector<PropInstance> extraMeshes;
  // Textured quads in the world (the UI's panel in the headset), drawn over the scene in every
  // view, depth-tested against it.
  std::vector<WorldTexture> worldTextures;
  // > 0: the live raycast samples at this step (voxels) instead of the session's, so the picture
  // can be fine while the virtual screen's rays keep a coarse step to teach with; 0: the same.
  float pictureStepVoxels = 0.0f;
  // The help (every key and control) asked for by its key (F1); the panels show it.
  bool showHelp = false;

  // Pushes what changed to the GPU (volume, TF, settings) and rebuilds this frame's geometry
  // from the session's records and the animation. Call once per frame, before draw().
  void prepare(FrameRenderer& renderer);

  // The frame's input for the renderer (geometry, preview, background); teachingGeometry false:
  // the volume alone.
  FrameInput frameInput(bool teachingGeometry = true, float renderScale = 1.0f) const;

  // Draws `views` into `target` (cleared to the background first; anaglyph: views[0] in red,
  // views[1] in green and blue, both full size). prepare() must have run this frame.
  void draw(FrameRenderer& renderer, const std::vector<View>& views, const RenderTarget& target,
            const FrameInput& input, bool anaglyph = false);

  const GeometryList& geometry() const { return geometry_; }

  // What a ray (the mouse's, a controller's aim; unit direction) points at: the nearest sample,
  // ray, screen pixel, mesh or world texture (the headset's panel) — one query of one Embree
  // scene of the teaching geometry (scene_shapes.h, the one the CPU scene view renders), built
  // from the whole picture (not the animation's grown part, not extraGeometry: the pointers
  // themselves) and rebuilt when the rays (the virtual screen), the view options, the meshes or
  // the world textures change.
  ScenePick pick(glm::vec3 origin, glm::vec3 direction);
  // The query's scene, brought up to date (benchmarks, tests).
  const SceneShapes& pickShapes();

  // Drops this scene's GL objects and upload marks, so the next prepare() uploads everything
  // into a new renderer and context (after a GL context reset). Call with the old context current.
  void releaseGpuObjects();

 private:
  GeometryList geometry_;
  std::unique_ptr<WorldTexturePass> worldTexturePass_;  // made on the first world texture
  std::uint64_t uploadedVolume_ = 0, uploadedTf_ = 0;
  std::uint64_t raysVersion_ = ~0ull;
  std::shared_ptr<const std::vector<MeshAsset>> meshes_;  // shared with the session's BVH
  std::uint64_t meshesRevision_ = 1, uploadedMeshes_ = 0;
  std::vector<std::shared_ptr<const MeshAsset>> props_;  // by prop number
  // The pick query's scene and what it was built from.
  std::unique_ptr<SceneShapes> pickShapes_;
  std::vector<std::uint64_t> pickKey_;
  std::vector<std::uint64_t> pickKey();
};

}  // namespace vvrt::engine
