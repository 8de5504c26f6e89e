// surface_shading.glsl — the colour G of an opaque mesh at a hit (RENDERING.md §10): §7's
// two-sided Blinn–Phong with the surface normal N, the direction L towards the light and V
// towards the eye (unit vectors, world space), white light; c' is not clamped.
//
// Compiled twice: as GLSL by the mesh pass (engine/shaders/mesh_surface.frag) and as C++ by the
// CPU tracer's mesh scene (surface_shading.h), so both paths light a mesh with one formula. The
// same rules as raycast_core.glsl: pure functions, no swizzles, operations in the written order.
vec3 shadeSurface(vec3 c, vec3 N, vec3 L, vec3 V, float ka, float kd, float ks, float shininess) {
  vec3 H = normalize(L + V);
  float diffuse = abs(dot(N, L));
  float specular = pow(abs(dot(N, H)), shininess);
  return c * (ka + kd * diffuse) + vec3(ks * specular);
}
