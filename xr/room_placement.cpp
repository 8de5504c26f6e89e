// The room: the scene upright and room-sized, the plinth and the floor (room_placement.h).
#include "vvrt/xr/room_placement.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/raycast/up_axis.h"

namespace vvrt::xr {

namespace {
glm::vec3 level(glm::vec3 v, glm::vec3 up, glm::vec3 fallback) {
  const glm::vec3 flat = v - glm::dot(v, up) * up;
  return glm::length(flat) > 1e-5f ? glm::normalize(flat) : fallback;
}
glm::vec3 centreOf(const ModelTransform& model) { return glm::vec3(model.matrix() * glm::vec4(0, 0, 0, 1)); }
}  // namespace

RoomAnchor defaultAnchor(const RoomLayout& layout, bool stage) {
  RoomAnchor a;
  a.centre = glm::vec3(0.0f, stage ? layout.standingHeight : -layout.seatedBelowHead, -layout.distance);
  return a;
}

RoomAnchor anchorAhead(const RoomLayout& layout, bool stage, glm::vec3 headPosition, glm::vec3 headForward) {
  RoomAnchor a;
  a.facing = level(headForward, glm::vec3(0, 1, 0), glm::vec3(0, 0, -1));
  a.centre = headPosition + layout.distance * a.facing;
  a.centre.y = stage ? layout.standingHeight : headPosition.y - layout.seatedBelowHead;
  return a;
}

float floorHeight(const RoomLayout& layout, bool stage) { return stage ? 0.0f : -layout.seatedHeadHeight; }

float standingHeight(const ModelTransform& model, glm::vec3 extent, glm::vec3 up) {
  // The box's half axes in the world; its extent along up is the sum of their projections.
  const glm::mat3 m(model.matrix());
  float h = 0.0f;
  for (int i = 0; i < 3; ++i) h += std::abs(glm::dot(m[i] * extent[i], up));
  return h;
}

void fitToHeight(Scene& scene, glm::vec3 extent, glm::vec3 up, float height) {
  const float now = standingHeight(scene.model, extent, up);
  if (!(height > 0.0f) || !(now > 0.0f)) return;
  const float k = height / now;
  const glm::vec3 c = centreOf(scene.model);
  const auto about = [&](glm::vec3 p) { return c + k * (p - c); };
  scene.model.scale *= k;
  VirtualScreen& vs = scene.virtualScreen;
  vs.camera.eye = about(vs.camera.eye);
  vs.camera.target = about(vs.camera.target);
  vs.screenDistance *= k;
  RenderSettings& r = scene.render;
  for (ClipPlane& p : r.clipPlanes) p.offset = glm::dot(p.normal, c) + k * (p.offset - glm::dot(p.normal, c));
  if (r.clipBox) {
    r.clipBox->min = about(r.clipBox->min);
    r.clipBox->max = about(r.clipBox->max);
  }
  if (r.pointLight) r.pointLight = about(*r.pointLight);
}

Camera standingOn(const Camera& camera, glm::vec3 pivot, glm::vec3 up) {
  const glm::vec3 u = glm::normalize(up), own = glm::normalize(camera.up);
  const float cosine = glm::dot(own, u);
  if (!(cosine < 1.0f - 1e-6f)) return camera;  // already upright (or an up that is no direction)
  glm::vec3 axis = glm::cross(own, u);
  if (glm::length(axis) < 1e-6f) {
    // Upside down: half a turn about its right axis (the view is never along its up).
    axis = glm::cross(camera.target - camera.eye, own);
    if (!(glm::length(axis) > 1e-12f)) return camera;
  }
  const glm::mat3 turn(glm::rotate(glm::mat4(1.0f), std::acos(std::clamp(cosine, -1.0f, 1.0f)), glm::normalize(axis)));
  Camera c = camera;
  c.eye = pivot + turn * (camera.eye - pivot);
  c.target = pivot + turn * (camera.target - pivot);
  c.up = u;
  return c;
}

void standVirtualCamera(Scene& scene, glm::vec3 up) {
  scene.virtualScreen.camera = standingOn(scene.virtualScreen.camera, centreOf(scene.model), up);
}

glm::vec3 roomFacing(const Scene& scene, glm::vec3 up) {
  return levelFacing(standingOn(scene.camera, centreOf(scene.model), up), up);
}

glm::vec3 levelFacing(const Camera& observer, glm::vec3 up) {
  // Looking straight down or up: any level direction (the frame's first axis) will do.
  return level(observer.target - observer.eye, up, upFrame(up)[2] * -1.0f);
}

glm::mat4 worldFromSpace(glm::vec3 centreWorld, glm::vec3 up, glm::vec3 facingWorld, const RoomAnchor& anchor) {
  // Two right-handed frames (right, up, back), one in each space; the rotation takes the
  // space's onto the world's, then the anchor's centre onto the volume's.
  const auto frame = [](glm::vec3 u, glm::vec3 facing) {
    const glm::vec3 back = -facing;
    return glm::mat3(glm::cross(u, back), u, back);
  };
  const glm::vec3 u = glm::normalize(up);
  const glm::mat3 world = frame(u, level(facingWorld, u, upFrame(u)[2] * -1.0f));
  const glm::mat3 space = frame(glm::vec3(0, 1, 0), level(anchor.facing, glm::vec3(0, 1, 0), glm::vec3(0, 0, -1)));
  const glm::mat3 rotation = world * glm::transpose(space);
  glm::mat4 m(rotation);
  m[3] = glm::vec4(centreWorld - rotation * anchor.centre, 1.0f);
  return m;
}

glm::mat4 placeInRoom(Scene& scene, glm::vec3 extent, glm::vec3 up, const RoomLayout& layout, bool stage, bool fit) {
  if (fit) {
    fitToHeight(scene, extent, up, layout.volumeHeight);
    standVirtualCamera(scene, up);
  }
  return worldFromSpace(centreOf(scene.model), up, roomFacing(scene, up), defaultAnchor(layout, stage));
}

void appendRoom(const glm::mat4& worldFromSpace, float floorY, const ModelTransform& model, glm::vec3 extent,
                const RoomLayout& layout, const RoomMeshes& meshes, std::vector<engine::PropInstance>& out) {
  // The space's axes in the world: x and z span the floor, y is up.
  const glm::vec3 x(worldFromSpace[0]), up(worldFromSpace[1]), z(worldFromSpace[2]);
  const glm::vec3 floorPoint(worldFromSpace * glm::vec4(0.0f, floorY, 0.0f, 1.0f));
  const glm::vec3 centre = centreOf(model);
  // The floor, centred under the volume (the file's y = 0 on the floor, its y on up).
  const glm::vec3 under = centre - glm::dot(centre - floorPoint, up) * up;
  if (meshes.floor >= 0)
    out.push_back({meshes.floor,
                   glm::mat4(glm::vec4(x, 0.0f), glm::vec4(up, 0.0f), glm::vec4(z, 0.0f), glm::vec4(under, 1.0f)),
                   std::nullopt});
  // The plinth: from the floor to the box's lowest point (a few mm below, so they do not fight).
  const float bottom = glm::dot(centre - under, up) - 0.5f * standingHeight(model, extent, up) - 0.003f;
  if (bottom <= 0.01f || meshes.plinth < 0) return;  // the box reaches the floor (or below): nothing to stand on
  const float footprint = std::min(extent.x, std::min(extent.y, extent.z)) * model.scale;
  const float side = std::min(layout.plinthSide, std::max(0.05f, footprint));
  // The file's footprint scaled to side × side and its height to `bottom`, its base centre (x, z
  // mid, lowest y) on the floor under the volume.
  const glm::vec3 size = glm::max(meshes.plinthMax - meshes.plinthMin, glm::vec3(1e-6f));
  const glm::vec3 s(side / size.x, bottom / size.y, side / size.z);
  const glm::vec3 base(0.5f * (meshes.plinthMin.x + meshes.plinthMax.x), meshes.plinthMin.y,
                       0.5f * (meshes.plinthMin.z + meshes.plinthMax.z));
  const glm::mat4 place(glm::vec4(x * s.x, 0.0f), glm::vec4(up * s.y, 0.0f), glm::vec4(z * s.z, 0.0f),
                        glm::vec4(under, 1.0f));
  out.push_back({meshes.plinth, place * glm::translate(glm::mat4(1.0f), -base), std::nullopt});
}

}  // namespace vvrt::xr
