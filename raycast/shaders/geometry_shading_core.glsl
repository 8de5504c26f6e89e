// geometry_shading_core.glsl — the teaching geometry's shading (docs/geometry-shading.md): the
// colour of a ray, a sample, a screen pixel, a box, a line where a pixel's ray meets it. Lambert
// with an ambient term (not §7's Blinn–Phong: these are the scene's furniture, not its data),
// and the contrasting rim that keeps a dark ray visible on a dark background.
//
// Compiled twice: as GLSL by the geometry pass (engine/shaders/geometry_shading.glsl prepends
// its uniforms) and as C++ by the CPU scene view (vvrt/raycast/geometry_shading.h), so both
// paths shade the teaching scene with one formula. The rules of raycast_core.glsl: pure
// functions, no swizzles, float literals with an f (valid GLSL 3.30 and C++).

// Ambient plus one-sided Lambert: N unit, L unit towards the light.
vec3 shadeLambert(vec3 colour, vec3 N, vec3 L, float ambient, float diffuse) {
  return colour * (ambient + diffuse * max(dot(N, L), 0.0f));
}

// The rim colour for `colour`: light on dark, dark on light. weight 0 keeps the colour, 1 is the
// rim's; `on` is 1 (rim drawn) or 0 (plain shading).
vec3 withRim(vec3 colour, float weight, float on) {
  float luminance = dot(colour, vec3(0.30f, 0.59f, 0.11f));
  vec3 rim = luminance < 0.45f ? vec3(0.86f, 0.88f, 0.92f) : vec3(0.04f, 0.04f, 0.06f);
  return mix(colour, rim, clamp(weight, 0.0f, 1.0f) * on);
}

// The rim's weight a pixel's distance from an outline (in pixels) gives: the outermost pixel.
float outlineRimWeight(float pixelsFromEdge) {
  return 1.0f - smoothstep(0.5f, 1.25f, pixelsFromEdge);
}

// A sphere's rim from where the pixel's ray passes: q = (distance from the centre / radius)²,
// the outer ring where the surface turns away from the eye.
float sphereRimWeight(float q) {
  return smoothstep(0.61f, 0.85f, q);
}

// A band's rim (a thin ray: u from −1 to 1 across it, widthPixels its width on screen): its
// outermost pixel on each side, or, under 3 pixels wide, a uniform tint.
float bandRimWeight(float u, float widthPixels) {
  float fromEdge = (1.0f - abs(u)) * 0.5f * widthPixels;
  return widthPixels >= 3.0f ? outlineRimWeight(fromEdge) : 0.4f;
}

// A screen pixel's quad: its outermost pixel, from the pixel's distance to the nearer edge
// (pixelsToEdge) and the quad's size on screen (acrossPixels); under 4 pixels, a uniform tint.
float quadRimWeight(float pixelsToEdge, float acrossPixels) {
  return acrossPixels >= 4.0f ? outlineRimWeight(pixelsToEdge) : 0.4f;
}

// A thin ray's Lambert across its width (no per-pixel normal: N = u·S + √(1 − u²)·F, S across
// the axis and the line of sight, F towards the eye), with S·L and F·L given once per ray.
vec3 shadeBand(vec3 colour, float u, float sDotL, float fDotL, float ambient, float diffuse) {
  float lambert = max(u * sDotL + sqrt(max(1.0f - u * u, 0.0f)) * fDotL, 0.0f);
  return colour * ambient + colour * diffuse * lambert;
}
