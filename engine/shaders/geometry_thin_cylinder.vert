// geometry_thin_cylinder.vert — thin cylinders as flat quads (after geometry_impostor_common.vert).
//
// Thin cylinders (both ends' radii at most THIN_PIXELS pixels: nearly every ray), drawn without
// a per-fragment depth: a quad between the two silhouette lines, its corners on the surface at
// E ± r·S (S across the axis and the line of sight), lengthened at each end by the cap's
// foreshortened radius r·|v·w|, and its depth the axis's moved r towards the eye: the surface's
// on the centre line, nearer than it by at most r towards the outline (where the mesh's facets
// were as near, within 8 % of r, at the centre, and at the axis's depth at the outline). The
// normal is analytic across the width (N = u·S + √(1 − u²)·F, u from −1 to 1, F the axis's side
// facing the eye), so the ray is shaded as the round cylinder it stands for. With no gl_FragDepth and no discard llvmpipe tests depth
// before shading, and a ray is one quad where the mesh was eight long facets per side.
layout(location = 2) in vec4 iStartRadius;
layout(location = 3) in vec4 iEndMinPixels;
layout(location = 4) in vec4 iColour;
uniform vec3 uLightEye;
uniform float uAmbient;
uniform float uDiffuse;
uniform int uLit;
out float vAcross;
// The shading across the width, per ray: colour · (ambient + diffuse · max(u·(S·L) + √(1 − u²)·(F·L), 0)),
// which is shade() of N = u·S + √(1 − u²)·F with the dot products taken once per ray.
flat out vec3 vAmbientColour;
flat out vec3 vDiffuseColour;
flat out vec2 vLightAcross;  // S·L, F·L
flat out float vWidthPixels;  // 2r in pixels at the nearer end (the rim's width is in pixels)
vec3 towardsEye(vec3 p) { return uPerspective != 0 ? -normalize(p) : vec3(0.0, 0.0, 1.0); }
vec3 across(vec3 w, vec3 v) {
  vec3 s = cross(w, v);
  float l = length(s);
  return l > 1e-6 ? s / l : normalize(cross(w, abs(w.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0)));
}
void main() {
  vec3 A = (uView * vec4(iStartRadius.xyz, 1.0)).xyz;
  vec3 B = (uView * vec4(iEndMinPixels.xyz, 1.0)).xyz;
  float rA = max(iStartRadius.w, iEndMinPixels.w * worldPerPixel(A));
  float rB = max(iStartRadius.w, iEndMinPixels.w * worldPerPixel(B));
  vAcross = aPosition.y;
  vColour = iColour;
  if (!thinnerThan(THIN_PIXELS, A, rA, B, rB)) {
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0);
    vAmbientColour = vDiffuseColour = vec3(0.0);
    vLightAcross = vec2(0.0);
    vWidthPixels = 0.0;
    return;
  }
  vWidthPixels = 2.0 * max(rA / worldPerPixel(A), rB / worldPerPixel(B));
  vec3 axis = B - A;
  float len = length(axis);
  vec3 w = len > 0.0 ? axis / len : vec3(0.0, 0.0, 1.0);
  vec3 side = across(w, towardsEye(0.5 * (A + B)));
  vec3 facing = cross(side, w);
  if (uLit != 0) {
    vAmbientColour = iColour.rgb * uAmbient;
    vDiffuseColour = iColour.rgb * uDiffuse;
    vLightAcross = vec2(dot(side, uLightEye), dot(facing, uLightEye));
  } else {
    vAmbientColour = iColour.rgb;
    vDiffuseColour = vec3(0.0);
    vLightAcross = vec2(0.0);
  }
  bool atB = aPosition.x > 0.0;
  vec3 E = atB ? B : A;
  float r = atB ? rB : rA;
  vec3 v = towardsEye(E);
  float cap = r * abs(dot(v, w));
  vec3 corner = E + across(w, v) * (aPosition.y * r) + w * (atB ? cap : -cap);
  gl_Position = uProjection * vec4(corner + towardsEye(corner) * r, 1.0);
}
