// geometry_thin_cylinder.frag — the thin cylinders' shading across their width (the light's dot
// products come per ray from the vertex stage).
in float vAcross;
flat in vec3 vAmbientColour;
flat in vec3 vDiffuseColour;
flat in vec2 vLightAcross;
flat in vec4 vColour;
out vec4 fragColour;
void main() {
  float u = clamp(vAcross, -1.0, 1.0);
  float lambert = max(u * vLightAcross.x + sqrt(max(1.0 - u * u, 0.0)) * vLightAcross.y, 0.0);
  fragColour = vec4(vAmbientColour + vDiffuseColour * lambert, vColour.a);
}
