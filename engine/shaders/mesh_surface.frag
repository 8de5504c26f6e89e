// mesh_surface.frag — the colour G of a glTF mesh (RENDERING.md §10): base colour factor ×
// base colour texture (bilinear, level 0), lit by surface_shading.glsl (included before this
// file) with the interpolated normal and the same light as the volume: the eye (a headlight,
// L = V) or the scene's point light. Both faces are lit (two-sided: |N·L|).
in vec3 vWorld;
in vec3 vNormal;
in vec2 vUv;
uniform vec3 uEye;
uniform bool uPointLight;
uniform vec3 uLightPosition;
uniform vec4 uLight;  // ka, kd, ks, shininess
uniform vec4 uBaseColour;
uniform bool uHasTexture;
uniform sampler2D uBaseTexture;
out vec4 fragColour;
void main() {
  float len = length(vNormal);
  vec3 N = len > 0.0 ? vNormal / len : vec3(0.0, 0.0, 1.0);
  vec3 V = normalize(uEye - vWorld);
  vec3 L = uPointLight ? normalize(uLightPosition - vWorld) : V;
  vec4 base = uBaseColour;
  if (uHasTexture) base *= texture(uBaseTexture, vUv);
  fragColour = vec4(shadeSurface(base.rgb, N, L, V, uLight.x, uLight.y, uLight.z, uLight.w), 1.0);
}
