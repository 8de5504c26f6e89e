// geometry_common.vert — the rasterised families' inputs and emit(), prepended to their vertex
// stages (geometry_{mesh,line,sphere_mesh,cylinder_mesh}.vert).
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uView;
uniform mat4 uProjection;
// World size of one pixel at eye distance 1 (perspective) or anywhere (orthographic).
uniform float uPixelScale;
uniform int uPerspective;
out vec3 vNormalEye;
out vec4 vColour;
out vec2 vQuadUV;  // the unit mesh's x, y: across a [−1,1]² quad (geometry_mesh.frag's rim)
float worldPerPixel(vec3 world) {
  float distance = max(-(uView * vec4(world, 1.0)).z, 0.0);
  return uPerspective != 0 ? uPixelScale * distance : uPixelScale;
}
void emit(vec3 world, vec3 normal, vec4 colour) {
  vNormalEye = mat3(uView) * normal;
  vColour = colour;
  vQuadUV = aPosition.xy;
  gl_Position = uProjection * (uView * vec4(world, 1.0));
}
