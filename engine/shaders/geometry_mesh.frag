// geometry_mesh.frag — the rasterised families' fragment stage (meshes, lines, the mesh fallbacks).
//
// Shared by the rasterised families. Back faces (the grey box's far side, a quad from behind)
// are lit as front faces.
in vec3 vNormalEye;
in vec4 vColour;
uniform int uLit;
out vec4 fragColour;
void main() {
  vec3 c = vColour.rgb;
  if (uLit != 0) {
    vec3 N = normalize(vNormalEye);
    if (!gl_FrontFacing) N = -N;
    c = shade(c, N);
  }
  fragColour = vec4(c, vColour.a);
}
