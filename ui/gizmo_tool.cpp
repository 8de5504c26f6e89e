#include "vvrt/ui/gizmo_tool.h"

#include <algorithm>
#include <cmath>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/engine/scene/gizmo_geometry.h"
#include "vvrt/engine/session/live_scene.h"

namespace vvrt::ui {

using engine::GizmoDelta;
using engine::GizmoFrame;
using engine::GizmoMode;
using engine::GizmoRay;

const char* toString(GizmoTarget target) {
  switch (target) {
    case GizmoTarget::Volume: return "volume";
    case GizmoTarget::VirtualCamera: return "virtual camera";
    case GizmoTarget::Mesh: return "mesh";
    case GizmoTarget::ClipPlane: return "clip plane";
    case GizmoTarget::ClipBox: return "clip box";
  }
  return "?";
}

const std::vector<GizmoKey>& gizmoKeyTable() {
  // Letters the window's own table (engine/desktop/desktop_keys.cpp) and the headset's (M, X, C)
  // leave free; a test checks that no key is bound twice.
  static const std::vector<GizmoKey> table = {
      {GLFW_KEY_G, false, "G", "gizmo: move (drag an arrow); again: gizmo off"},
      {GLFW_KEY_T, false, "T", "gizmo: turn (drag a ring); again: gizmo off"},
      {GLFW_KEY_Z, false, "Z", "gizmo: scale (drag a cube; the clip box per axis); again: gizmo off"},
      {GLFW_KEY_V, false, "V", "gizmo: next target (volume, virtual camera, each mesh, clip plane, clip box)"},
      {GLFW_KEY_Z, true, "Ctrl+Z", "undo the last gizmo drag"},
  };
  return table;
}

namespace {

float planeOffsetScale(const ClipPlane& p) { return std::max(1e-12f, glm::length(p.normal)); }

// Two unit vectors completing n to a right-handed frame (t1, t2, n).
void planeBasis(glm::vec3 n, glm::vec3& t1, glm::vec3& t2) {
  t1 = glm::normalize(glm::cross(std::abs(n.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0), n));
  t2 = glm::cross(n, t1);
}

glm::vec3 boxCentre(const ClipBox& b) { return 0.5f * (b.min + b.max); }

glm::vec3 meshCentre(const MeshAsset& m) {
  const glm::vec3 lo = m.boundsMin(), hi = m.boundsMax();
  return glm::all(glm::lessThanEqual(lo, hi)) ? 0.5f * (lo + hi) : glm::vec3(0.0f);
}

// The rotation by `angle` about the unit world `axis`.
glm::mat3 axisRotation(glm::vec3 axis, float angle) { return glm::mat3(glm::rotate(glm::mat4(1.0f), angle, axis)); }

}  // namespace

void GizmoTool::setMode(GizmoMode mode) {
  if (drag_.active()) return;  // not in the middle of a drag
  mode_ = mode;
  hovered_ = {};
}

void GizmoTool::setTarget(GizmoTarget target, int meshIndex) {
  if (drag_.active()) return;
  target_ = target;
  meshIndex_ = std::max(0, meshIndex);
  hovered_ = {};
}

bool GizmoTool::targetExists(const engine::LiveScene& live) const {
  const RenderSettings& r = live.session.scene().render;
  switch (target_) {
    case GizmoTarget::Volume:
    case GizmoTarget::VirtualCamera: return true;
    case GizmoTarget::Mesh: return meshIndex_ < int(live.meshes().size());
    case GizmoTarget::ClipPlane: return !r.clipPlanes.empty();
    case GizmoTarget::ClipBox: return r.clipBox.has_value();
  }
  return false;
}

void GizmoTool::nextTarget(const engine::LiveScene& live) {
  if (drag_.active()) return;
  // The order of the toolbar: volume, camera, each mesh, plane, box; skipping what is not there.
  for (int tries = 0; tries < 8 + int(live.meshes().size()); ++tries) {
    switch (target_) {
      case GizmoTarget::Volume: target_ = GizmoTarget::VirtualCamera; break;
      case GizmoTarget::VirtualCamera:
        target_ = GizmoTarget::Mesh;
        meshIndex_ = 0;
        break;
      case GizmoTarget::Mesh:
        if (++meshIndex_ >= int(live.meshes().size())) target_ = GizmoTarget::ClipPlane;
        break;
      case GizmoTarget::ClipPlane: target_ = GizmoTarget::ClipBox; break;
      case GizmoTarget::ClipBox: target_ = GizmoTarget::Volume; break;
    }
    if (targetExists(live)) break;
  }
  hovered_ = {};
}

std::string GizmoTool::targetName() const {
  if (target_ == GizmoTarget::Mesh) return "mesh " + std::to_string(meshIndex_ + 1);
  return toString(target_);
}

std::optional<GizmoFrame> GizmoTool::frame(const engine::LiveScene& live, const engine::View& view) const {
  if (mode_ == GizmoMode::Off || !targetExists(live)) return std::nullopt;
  const Scene& scene = live.session.scene();
  GizmoFrame f;
  switch (target_) {
    case GizmoTarget::Volume: f.origin = scene.model.translation; break;
    case GizmoTarget::VirtualCamera: f.origin = scene.virtualScreen.camera.eye; break;
    case GizmoTarget::Mesh: f.origin = meshCentre(live.meshes()[std::size_t(meshIndex_)]); break;
    case GizmoTarget::ClipPlane: {
      // On the plane, where it passes nearest the volume's centre; the normal is axis 2.
      const ClipPlane& p = scene.render.clipPlanes.front();
      const float len = planeOffsetScale(p);
      const glm::vec3 n = p.normal / len;
      const glm::vec3 c = scene.model.translation;
      f.origin = c + (p.offset / len - glm::dot(n, c)) * n;
      glm::vec3 t1, t2;
      planeBasis(n, t1, t2);
      f.axes = glm::mat3(t1, t2, n);
      f.move = {false, false, true};
      f.turn = {true, true, false};  // about its own normal a plane does not change
      f.scale = {false, false, false};
      break;
    }
    case GizmoTarget::ClipBox:
      f.origin = boxCentre(*scene.render.clipBox);
      f.axes = scene.render.clipBox->rotation();
      break;
  }
  f.size = kArrowPixels * engine::gizmoWorldPerPixel(view.view, view.projection, float(view.viewport.w), f.origin);
  return f;
}

void GizmoTool::hover(const engine::LiveScene& live, const engine::View& view, const GizmoRay& ray) {
  if (drag_.active()) return;
  const std::optional<GizmoFrame> f = frame(live, view);
  hovered_ = f ? engine::pickGizmo(*f, mode_, ray, kPickPixels * f->size / kArrowPixels) : engine::GizmoHandle{};
}

bool GizmoTool::press(engine::LiveScene& live, const engine::View& view, const GizmoRay& ray) {
  hover(live, view, ray);
  const std::optional<GizmoFrame> f = frame(live, view);
  if (!f || !hovered_.valid() || !drag_.begin(*f, hovered_, ray)) return false;
  dragFrame_ = *f;
  start_ = snapshot(live);
  return true;
}

void GizmoTool::drag(engine::LiveScene& live, const GizmoRay& ray) {
  if (!drag_.active()) return;
  apply(live, drag_.update(ray));
}

void GizmoTool::release() {
  if (!drag_.active()) return;
  drag_.end();
  undo_.push_back(std::move(start_));
  if (undo_.size() > kUndoDepth) undo_.pop_front();
  ++dragsDone_;
}

bool GizmoTool::undo(engine::LiveScene& live) {
  if (drag_.active() || undo_.empty()) return false;
  restore(live, undo_.back());
  undo_.pop_back();
  return true;
}

GizmoTool::Snapshot GizmoTool::snapshot(const engine::LiveScene& live) const {
  const Scene& scene = live.session.scene();
  Snapshot s;
  s.target = target_;
  s.meshIndex = meshIndex_;
  s.model = scene.model;
  s.screen = scene.virtualScreen;
  s.clipPlanes = scene.render.clipPlanes;
  s.clipBox = scene.render.clipBox;
  if (target_ == GizmoTarget::Mesh && meshIndex_ < int(live.meshes().size())) {
    s.mesh = live.meshes()[std::size_t(meshIndex_)];
    if (meshIndex_ < int(scene.meshes.size())) s.placement = scene.meshes[std::size_t(meshIndex_)];
  }
  return s;
}

void GizmoTool::restore(engine::LiveScene& live, const Snapshot& s) const {
  switch (s.target) {
    case GizmoTarget::Volume: live.session.setModel(s.model); break;
    case GizmoTarget::VirtualCamera: live.session.setVirtualScreen(s.screen); break;
    case GizmoTarget::ClipPlane:
    case GizmoTarget::ClipBox: {
      RenderSettings r = live.session.scene().render;  // the rest as it is now
      r.clipPlanes = s.clipPlanes;
      r.clipBox = s.clipBox;
      live.session.setRenderSettings(r);
      break;
    }
    case GizmoTarget::Mesh:
      if (s.mesh && s.meshIndex < int(live.meshes().size())) {
        std::vector<MeshAsset> meshes = live.meshes();
        meshes[std::size_t(s.meshIndex)] = *s.mesh;
        live.setMeshes(std::move(meshes));
        if (s.placement) live.session.setMeshPlacement(std::size_t(s.meshIndex), *s.placement);
      }
      break;
  }
}

void GizmoTool::apply(engine::LiveScene& live, const GizmoDelta& d) {
  // Every update starts again from the drag's start (start_), so a long drag does not drift.
  const GizmoMode mode = drag_.handle().mode;
  const glm::vec3 centre = dragFrame_.origin;
  const glm::mat3 turn = axisRotation(d.axis, d.angle);
  switch (start_.target) {
    case GizmoTarget::Volume: {
      ModelTransform m = start_.model;
      if (mode == GizmoMode::Move) m.translation += d.translation;
      if (mode == GizmoMode::Turn)
        m.rotationDegrees = engine::eulerDegreesXYZ(turn * engine::rotationXYZ(m.rotationDegrees));
      if (mode == GizmoMode::Scale) m.scale = std::max(1e-3f, m.scale * d.scale);  // uniform (ModelTransform)
      live.session.setModel(m);
      break;
    }
    case GizmoTarget::VirtualCamera: {
      VirtualScreen vs = start_.screen;
      Camera& c = vs.camera;
      if (mode == GizmoMode::Move) {
        c.eye += d.translation;
        c.target += d.translation;
      }
      if (mode == GizmoMode::Turn) {  // about the eye
        c.target = c.eye + turn * (c.target - c.eye);
        c.up = turn * c.up;
      }
      // A camera has no size: scaling it scales its drawn screen (its distance), not its rays.
      if (mode == GizmoMode::Scale) vs.screenDistance = std::max(1e-3f, vs.screenDistance * d.scale);
      live.session.setVirtualScreen(vs);
      break;
    }
    case GizmoTarget::ClipPlane: {
      RenderSettings r = live.session.scene().render;
      if (r.clipPlanes.empty() || start_.clipPlanes.empty()) break;
      const ClipPlane p0 = start_.clipPlanes.front();
      const float len = planeOffsetScale(p0);
      glm::vec3 n = p0.normal / len;
      glm::vec3 point = centre;  // on the plane
      if (mode == GizmoMode::Move) point += d.translation;
      if (mode == GizmoMode::Turn) n = glm::normalize(turn * n);
      r.clipPlanes.front() = ClipPlane{n, glm::dot(n, point)};
      live.session.setRenderSettings(r);
      break;
    }
    case GizmoTarget::ClipBox: {
      RenderSettings r = live.session.scene().render;
      if (!r.clipBox || !start_.clipBox) break;
      ClipBox b = *start_.clipBox;
      glm::vec3 c = boxCentre(b), half = 0.5f * (b.max - b.min);
      if (mode == GizmoMode::Move) c += d.translation;
      if (mode == GizmoMode::Turn) b.rotationDegrees = engine::eulerDegreesXYZ(turn * b.rotation());
      if (mode == GizmoMode::Scale && d.frameAxis >= 0)  // resize along the box's own axis, about its centre
        half[d.frameAxis] = std::max(1e-3f, half[d.frameAxis] * d.scale);
      b.min = c - half;
      b.max = c + half;
      r.clipBox = b;
      live.session.setRenderSettings(r);
      break;
    }
    case GizmoTarget::Mesh: {
      if (!start_.mesh || start_.meshIndex >= int(live.meshes().size())) break;
      // The change as a transform of world space (about the mesh's centre), applied to the mesh
      // as it was placed at the start, and folded into its placement (world = T·R·S·file).
      ModelTransform delta;
      if (mode == GizmoMode::Move) delta.translation = d.translation;
      if (mode == GizmoMode::Turn) {
        delta.rotationDegrees = engine::eulerDegreesXYZ(turn);
        delta.translation = centre - turn * centre;
      }
      if (mode == GizmoMode::Scale) {
        delta.scale = d.scale;
        delta.translation = centre - d.scale * centre;
      }
      std::vector<MeshAsset> meshes = live.meshes();
      meshes[std::size_t(start_.meshIndex)] = placeMesh(*start_.mesh, delta, std::nullopt);
      live.setMeshes(std::move(meshes));
      if (start_.placement) {
        MeshPlacement p = *start_.placement;
        const glm::mat3 deltaR = engine::rotationXYZ(delta.rotationDegrees);
        p.transform.translation = delta.translation + delta.scale * (deltaR * p.transform.translation);
        p.transform.rotationDegrees =
            engine::eulerDegreesXYZ(deltaR * engine::rotationXYZ(p.transform.rotationDegrees));
        p.transform.scale *= delta.scale;
        live.session.setMeshPlacement(std::size_t(start_.meshIndex), p);
      }
      break;
    }
  }
}

bool GizmoTool::geometry(const engine::LiveScene& live, const engine::View& view, engine::GeometryList& out) const {
  const std::optional<GizmoFrame> f = frame(live, view);
  if (!f) return false;
  engine::GizmoDrawing d;
  d.frame = *f;
  d.mode = mode_;
  d.hovered = hovered_;
  d.active = drag_.handle();
  const RenderSettings& r = live.session.scene().render;
  if (target_ == GizmoTarget::ClipBox && r.clipBox) {
    const glm::vec3 half = 0.5f * (r.clipBox->max - r.clipBox->min);
    glm::mat4 m(glm::mat3(f->axes) * glm::mat3(glm::scale(glm::mat4(1.0f), half)));
    m[3] = glm::vec4(f->origin, 1.0f);
    d.outlines.push_back(m);
  }
  if (target_ == GizmoTarget::ClipPlane) {
    // A square on the plane as wide as the volume's diagonal, nearly flat along the normal.
    const float half = 0.5f * glm::length(live.session.volume().worldExtent()) * live.session.scene().model.scale;
    glm::mat4 m(1.0f);
    m[0] = glm::vec4(half * f->axes[0], 0.0f);
    m[1] = glm::vec4(half * f->axes[1], 0.0f);
    m[2] = glm::vec4(1e-4f * half * f->axes[2], 0.0f);
    m[3] = glm::vec4(f->origin, 1.0f);
    d.outlines.push_back(m);
  }
  const float perPixel = f->size / kArrowPixels;
  return engine::appendGizmo(d, perPixel, out) > 0;
}

}  // namespace vvrt::ui
