#include "vvrt/engine/session/live_scene.h"

#include <glad/gl.h>

#include <algorithm>

namespace vvrt::engine {

LiveScene::LiveScene(const Scene& scene, std::shared_ptr<const Volume> volume)
    : session(scene, std::move(volume)),
      meshes_(std::make_shared<const std::vector<MeshAsset>>(loadSceneMeshes(scene.meshes))) {
  session.setMeshes(meshes_);
}

void LiveScene::setMeshes(std::vector<MeshAsset> meshes) {
  meshes_ = std::make_shared<const std::vector<MeshAsset>>(std::move(meshes));
  session.setMeshes(meshes_);
  ++meshesRevision_;
}

int LiveScene::addPropMesh(std::shared_ptr<const MeshAsset> asset) {
  props_.push_back(std::move(asset));
  return int(props_.size()) - 1;
}

void LiveScene::prepare(FrameRenderer& renderer) {
  VolumePass& vp = renderer.volume();
  if (uploadedVolume_ != session.volumeRevision()) {
    vp.setVolume(session.volume());
    uploadedVolume_ = session.volumeRevision();
    uploadedTf_ = 0;
  }
  if (uploadedTf_ != session.tfRevision()) {
    vp.setTransferFunction(session.scene().transferFunction);
    uploadedTf_ = session.tfRevision();
  }
  RenderSettings picture = session.scene().render;
  if (pictureStepVoxels > 0.0f) picture.stepVoxels = pictureStepVoxels;
  vp.setSettings(picture, session.scene().model);
  if (uploadedMeshes_ != meshesRevision_) {
    renderer.meshes().upload(*meshes_);
    uploadedMeshes_ = meshesRevision_;
  }
  renderer.meshes().setLighting(session.scene().render);  // the volume's light and coefficients (§10)
  // The props a fresh renderer lacks (all of them after a context reset), then this frame's places.
  MeshPass& mp = renderer.meshes();
  if (mp.propCount() > int(props_.size())) mp.clearProps();
  while (mp.propCount() < int(props_.size())) mp.addProp(*props_[std::size_t(mp.propCount())]);
  mp.setInstances(extraMeshes);
  const std::vector<RayRecord>& rays = session.records();
  const TeachingSceneInput input{session.scene(), session.volume().worldExtent(), rays, session.up(),
                                 session.volume().dims()};
  if (raysVersion_ != session.traceCount()) {
    animation.setRayLengths(teachingRayLengths(input, sceneOptions));
    raysVersion_ = session.traceCount();
  }
  buildTeachingScene(input, sceneOptions, &animation, geometry_);
  auto append = [](auto& to, const auto& from) { to.insert(to.end(), from.begin(), from.end()); };
  append(geometry_.cylinders, extraGeometry.cylinders);
  append(geometry_.spheres, extraGeometry.spheres);
  append(geometry_.boxes, extraGeometry.boxes);
  append(geometry_.quads, extraGeometry.quads);
  append(geometry_.boxEdges, extraGeometry.boxEdges);
  append(geometry_.grids, extraGeometry.grids);
  append(geometry_.hazeCylinders, extraGeometry.hazeCylinders);
}

std::vector<std::uint64_t> LiveScene::pickKey() {
  const TeachingSceneOptions& o = sceneOptions;
  std::vector<std::uint64_t> key = {
      session.traceCount(),
      meshesRevision_,
      o.selectedPixel ? std::uint64_t(std::uint32_t(o.selectedPixel->x)) << 32 | std::uint32_t(o.selectedPixel->y)
                      : ~0ull,
      std::uint64_t(std::int64_t(o.selectedSubRay)),
      std::uint64_t(o.showPreview) | std::uint64_t(o.hideMissedRays) << 1 | std::uint64_t(o.showSamples) << 2 |
          std::uint64_t(o.showScreen) << 3 | std::uint64_t(o.showVirtualCamera) << 4 |
          std::uint64_t(o.cutRayAtTermination) << 5,
      std::uint64_t(o.selectedSampleRadius * 1e6f)};
  for (const WorldTexture& w : worldTextures) {
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) key.push_back(std::uint64_t(std::int64_t(w.transform[c][r] * 1e5f)));
    }
  }
  return key;
}

const SceneShapes& LiveScene::pickShapes() {
  // records() first: it may re-trace, which moves traceCount.
  const std::vector<RayRecord>& rays = session.records();
  std::vector<std::uint64_t> key = pickKey();
  if (!pickShapes_ || key != pickKey_) {
    if (!pickShapes_) pickShapes_ = std::make_unique<SceneShapes>();
    const TeachingSceneInput input{session.scene(), session.volume().worldExtent(), rays, session.up(),
                                   session.volume().dims()};
    const GeometryList list = buildTeachingScene(input, sceneOptions, nullptr);
    std::vector<PickablePanel> panels;
    for (const WorldTexture& w : worldTextures) panels.push_back({w.transform});
    // The rays' pixel floors from the virtual camera's side (picking widens rays to
    // rayPickRadius anyway); the screen's quads picked gap and all, as one plane.
    const Camera& c = session.scene().camera;
    SceneShapesOptions options;
    options.rayPickRadius = 0.012f * session.scene().model.scale;
    options.quadPickScale = 1.0f / std::max(1e-3f, 1.0f - sceneOptions.pixelGap);
    options.build = ShapeBuild::Fast;  // rebuilt on every new screen, asked a few rays a frame
    pickShapes_->build(list, meshes_.get(), pinholeView(c.eye, c.target, c.up, c.fovDegrees, session.scene().imageSize),
                       panels, options);
    pickKey_ = std::move(key);
  }
  return *pickShapes_;
}

ScenePick LiveScene::pick(glm::vec3 origin, glm::vec3 direction) {
  return pickShapes().pick(origin, direction, session.scene().virtualScreen.width);
}

void LiveScene::releaseGpuObjects() {
  worldTexturePass_.reset();
  uploadedVolume_ = 0;
  uploadedTf_ = 0;
  uploadedMeshes_ = 0;
}

FrameInput LiveScene::frameInput(bool teachingGeometry, float renderScale) const {
  FrameInput in;
  in.renderScale = renderScale;
  in.geometry = teachingGeometry ? &geometry_ : nullptr;
  in.showPreview = sceneOptions.showPreview;
  in.background = session.scene().render.background;
  return in;
}

void LiveScene::draw(FrameRenderer& renderer, const std::vector<View>& views, const RenderTarget& target,
                     const FrameInput& in, bool anaglyph) {
  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  glViewport(0, 0, target.size.x, target.size.y);
  glClearColor(in.background.x, in.background.y, in.background.z, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (anaglyph && views.size() >= 2) {
    // Red from the left eye, green and blue from the right (red–cyan glasses).
    glColorMask(GL_TRUE, GL_FALSE, GL_FALSE, GL_TRUE);
    renderer.render({views[0]}, target, in);
    glClear(GL_DEPTH_BUFFER_BIT);
    glColorMask(GL_FALSE, GL_TRUE, GL_TRUE, GL_TRUE);
    renderer.render({views[1]}, target, in);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  } else {
    renderer.render(views, target, in);
  }
  if (!worldTextures.empty()) {
    gl::GpuPassScope gpu(&renderer.gpuTimer(), int(FramePass::WorldTextures));
    if (!worldTexturePass_) worldTexturePass_ = std::make_unique<WorldTexturePass>();
    glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
    for (const View& v : views) worldTexturePass_->draw(worldTextures, v);
  }
}

}  // namespace vvrt::engine
