// geometry_mesh.vert — boxes and quads (after geometry_common.vert).
//
// Boxes and quads: affine placements (rotation, non-uniform scale, translation). Their normals
// are axis-aligned in the unit mesh, so M·n keeps the right direction under any axis scaling.
layout(location = 2) in mat4 iTransform;
layout(location = 6) in vec4 iColour;
void main() {
  vec4 world = iTransform * vec4(aPosition, 1.0);
  vec3 n = mat3(iTransform) * aNormal;
  emit(world.xyz / world.w, length(n) > 0.0 ? normalize(n) : vec3(0.0, 0.0, 1.0), iColour);
}
