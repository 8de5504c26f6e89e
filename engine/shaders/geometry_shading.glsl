// geometry_shading.glsl — the lit families' shade() and the rim, prepended to every geometry
// fragment stage after raycast/shaders/geometry_shading_core.glsl (the formulas, shared with
// the CPU scene view: docs/geometry-shading.md); this file holds only their uniforms.
//
// GeometryShading's ambient + Lambert, in eye space (the view matrix is rigid, so its 3×3 part
// maps normals). N is unit length.
uniform vec3 uLightEye;
uniform float uAmbient;
uniform float uDiffuse;
vec3 shade(vec3 colour, vec3 N) {
  return shadeLambert(colour, N, uLightEye, uAmbient, uDiffuse);
}
// A contrasting rim: a dark ray or sample gets a light edge and a light one a dark edge, so each
// shows against a dark or a light background and against the volume whatever its own colour (a
// ray takes its pixel's colour, often near black). weight: 0 inside, 1 on the rim.
uniform float uContrastRim;  // 1: on, 0: off (GeometryShading::contrastRim)
vec3 withContrastRim(vec3 colour, float weight) {
  return withRim(colour, weight, uContrastRim);
}
