// geometry_cylinder_mesh.vert — cylinders as 8-sided meshes (after geometry_common.vert).
//
// The mesh path (the fallback, and the reference the impostors are tested against): the unit
// 8-sided cylinder (z from 0 to 1, radius 1) laid along start→end in an orthonormal frame
// (u, v, w) with u × v = w, so the winding stays counter-clockwise outside.
layout(location = 2) in vec4 iStartRadius;
layout(location = 3) in vec4 iEndMinPixels;
layout(location = 4) in vec4 iColour;
void main() {
  vec3 a = iStartRadius.xyz;
  vec3 axis = iEndMinPixels.xyz - a;
  float len = length(axis);
  vec3 w = len > 0.0 ? axis / len : vec3(0.0, 0.0, 1.0);
  vec3 helper = abs(w.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
  vec3 u = normalize(cross(helper, w));
  vec3 v = cross(w, u);
  vec3 centre = a + axis * aPosition.z;
  float r = max(iStartRadius.w, iEndMinPixels.w * worldPerPixel(centre));
  vec3 world = centre + (u * aPosition.x + v * aPosition.y) * r;
  emit(world, u * aNormal.x + v * aNormal.y + w * aNormal.z, iColour);
}
