// mesh_surface.vert — glTF meshes (RENDERING.md §10): a scene's vertices are already in world
// space (mesh_asset.h places them; uModel is the identity), a prop's are placed by its
// instance's model matrix each frame (mesh_pass.h), normals by the matrix's inverse transpose.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
uniform mat4 uViewProjection;
uniform mat4 uModel;
uniform mat3 uNormalMatrix;
out vec3 vWorld;
out vec3 vNormal;
out vec2 vUv;
void main() {
  vWorld = (uModel * vec4(aPosition, 1.0)).xyz;
  vNormal = uNormalMatrix * aNormal;
  vUv = aUv;
  gl_Position = uViewProjection * vec4(vWorld, 1.0);
}
