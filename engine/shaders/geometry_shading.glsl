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
// A contrasting rim: a dark ray or sample gets a light edge and a light one a dark edge, so each
// shows against a dark or a light background and against the volume whatever its own colour (a
// ray takes its pixel's colour, often near black). weight: 0 inside, 1 on the rim.
uniform float uContrastRim;  // 1: on, 0: off (GeometryShading::contrastRim)
vec3 withContrastRim(vec3 colour, float weight) {
  float luminance = dot(colour, vec3(0.30, 0.59, 0.11));
  vec3 rim = luminance < 0.45 ? vec3(0.86, 0.88, 0.92) : vec3(0.04, 0.04, 0.06);
  return mix(colour, rim, clamp(weight, 0.0, 1.0) * uContrastRim);
}
