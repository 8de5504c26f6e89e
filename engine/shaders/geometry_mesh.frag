// geometry_mesh.frag — the rasterised families' fragment stage (meshes, lines, the mesh fallbacks).
//
// Shared by the rasterised families. Back faces (the grey box's far side, a quad from behind)
// are lit as front faces.
in vec3 vNormalEye;
in vec4 vColour;
in vec2 vQuadUV;
uniform int uLit;
uniform int uQuadRim;  // 1: the virtual screen's pixel quads, which get a contrasting rim
out vec4 fragColour;
void main() {
  vec3 c = vColour.rgb;
  if (uLit != 0) {
    vec3 N = normalize(vNormalEye);
    if (!gl_FrontFacing) N = -N;
    c = shade(c, N);
  }
  if (uQuadRim != 0) {
    // The outermost pixel of each quad in the rim colour (geometry_shading.glsl), so a pixel in
    // the background's colour (a near-black pixel on the dark background) still shows its square;
    // a quad under 4 pixels across is tinted instead.
    vec2 perPixel = max(fwidth(vQuadUV), vec2(1e-6));
    vec2 toEdge = (1.0 - abs(vQuadUV)) / perPixel;
    float across = 2.0 / max(perPixel.x, perPixel.y);
    c = withContrastRim(c, quadRimWeight(min(toEdge.x, toEdge.y), across));
  }
  fragColour = vec4(c, vColour.a);
}
