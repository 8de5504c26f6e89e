// geometry_cylinder_impostor.frag — the thick cylinders' ray-cylinder intersection.
//
// Fragment half: the eye ray o + t·d (o the quad point) against the cylinder of axis
// A + s·w, s in [0, L]. With m = o − A split into its part along w and across it (m⊥, d⊥), the
// ray's closest approach to the axis line is at t0 = −(m⊥·d⊥)/(d⊥·d⊥), at distance |m⊥ + t0 d⊥|
// (taken as a vector, so nothing large cancels); the side is hit at t0 − √((r² − dist²)/(d⊥·d⊥)).
// If that hit lies past an end, the ray may still enter through the cap there: the plane s = 0
// (or L) crossed within the radius. Normals: radial on the side, ∓w on the caps.
in vec3 vQuadEye;
flat in vec3 vStart;
flat in vec3 vAxis;
flat in vec3 vLengthRadii;
flat in vec4 vColour;
flat in float vHalfPixels;
uniform mat4 uProjection;
uniform int uPerspective;
uniform int uLit;
out vec4 fragColour;
void main() {
  vec3 o = vQuadEye;
  vec3 d = uPerspective != 0 ? normalize(o) : vec3(0.0, 0.0, -1.0);
  vec3 w = vAxis;
  float L = vLengthRadii.x;
  vec3 m = o - vStart;
  float mw = dot(m, w), dw = dot(d, w);
  vec3 mp = m - mw * w, dp = d - dw * w;
  float a = dot(dp, dp);
  float t0 = a > 1e-12 ? -dot(mp, dp) / a : 0.0;
  vec3 closest = mp + t0 * dp;
  float s0 = L > 0.0 ? clamp((mw + t0 * dw) / L, 0.0, 1.0) : 0.0;
  float r = mix(vLengthRadii.y, vLengthRadii.z, s0);
  float h2 = r * r - dot(closest, closest);
  if (h2 < 0.0) discard;
  float t = t0 - sqrt(h2 / max(a, 1e-12));
  float s = mw + t * dw;
  vec3 N = (mp + t * dp) / r;
  if (!(a > 1e-12 && s >= 0.0 && s <= L)) {
    if (abs(dw) < 1e-8) discard;
    bool first = dw > 0.0;
    float cap = first ? 0.0 : L;
    float rc = first ? vLengthRadii.y : vLengthRadii.z;
    t = (cap - mw) / dw;
    vec3 q = mp + t * dp;
    if (dot(q, q) > rc * rc) discard;
    N = first ? -w : w;
  }
  vec3 hitEye = o + t * d;
  vec4 clip = uProjection * vec4(hitEye, 1.0);
  if (clip.z < -clip.w || clip.z > clip.w) discard;  // outside the near and far planes, as a mesh is clipped
  gl_FragDepth = 0.5 * (gl_DepthRange.diff * (clip.z / clip.w) + gl_DepthRange.near + gl_DepthRange.far);
  vec3 c = uLit != 0 ? shade(vColour.rgb, normalize(N)) : vColour.rgb;
  // The outermost pixel of the silhouette in a contrasting colour: how far this point is from
  // the outline on screen, from how much the surface turns away from the eye.
  float facing = abs(dot(normalize(N), d));
  float fromEdge = (1.0 - sqrt(max(1.0 - facing * facing, 0.0))) * vHalfPixels;
  fragColour = vec4(withContrastRim(c, outlineRimWeight(fromEdge)), vColour.a);
}
