// geometry_shading.glsl — the lit families' shade(), prepended to every geometry fragment stage.
//
// GeometryShading's ambient + Lambert, in eye space (the view matrix is rigid, so its 3×3 part
// maps normals). N is unit length.
uniform vec3 uLightEye;
uniform float uAmbient;
uniform float uDiffuse;
vec3 shade(vec3 colour, vec3 N) {
  return colour * (uAmbient + uDiffuse * max(dot(N, uLightEye), 0.0));
}
