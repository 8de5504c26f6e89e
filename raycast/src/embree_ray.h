#pragma once
// One Embree ray query's set-up, shared by the meshes' BVH (mesh_scene.cpp) and the teaching
// scene's (shape_scene.cpp): a ray from origin along direction over [tnear, tfar], hitting the
// geometries whose mask shares a bit with mask, no hit recorded yet.
#include <embree3/rtcore.h>
#include <glm/vec3.hpp>

namespace vvrt::detail {

inline RTCRayHit embreeRayHit(glm::vec3 origin, glm::vec3 direction, float tnear, float tfar, unsigned mask) {
  RTCRayHit rh{};
  rh.ray.org_x = origin.x;
  rh.ray.org_y = origin.y;
  rh.ray.org_z = origin.z;
  rh.ray.dir_x = direction.x;
  rh.ray.dir_y = direction.y;
  rh.ray.dir_z = direction.z;
  rh.ray.tnear = tnear;
  rh.ray.tfar = tfar;
  rh.ray.mask = mask;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

}  // namespace vvrt::detail
