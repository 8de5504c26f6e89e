// geometry_thin_cylinder.frag — the thin cylinders' shading across their width (the light's dot
// products come per ray from the vertex stage), with a contrasting rim (geometry_shading.glsl).
in float vAcross;
flat in vec3 vAmbientColour;
flat in vec3 vDiffuseColour;
flat in vec2 vLightAcross;
flat in vec4 vColour;
flat in float vWidthPixels;  // the ray's width on screen
out vec4 fragColour;
void main() {
  float u = clamp(vAcross, -1.0, 1.0);
  float lambert = max(u * vLightAcross.x + sqrt(max(1.0 - u * u, 0.0)) * vLightAcross.y, 0.0);
  vec3 c = vAmbientColour + vDiffuseColour * lambert;
  // The outermost pixel on each side is the rim; a ray too thin for a rim and a core (under
  // 3 pixels) is tinted towards the rim colour instead, so it still shows its own.
  fragColour = vec4(withContrastRim(c, bandRimWeight(u, vWidthPixels)), vColour.a);
}
