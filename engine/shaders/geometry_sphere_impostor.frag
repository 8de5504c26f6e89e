// geometry_sphere_impostor.frag — the sphere impostors' ray-sphere intersection.
//
// Sphere impostor, fragment half: the eye ray through this fragment, o + t·d with o the quad
// point, against |p − C| = r. Solved from the ray's closest approach to the centre (not the
// textbook quadratic, whose b² − c cancels to nothing for a 10⁻³ sphere three units away):
// closest = (o − C) − ((o − C)·d) d, h² = r² − |closest|², hit at t = −(o − C)·d − h, normal
// (closest − h d)/r. The depth is the hit's, through the same projection and depth range as
// the rasterised geometry, so the volume pass composites against the true surface.
in vec3 vQuadEye;
in vec3 vQuadFromCentre;
flat in float vRadius;
in vec4 vColour;
uniform mat4 uProjection;
uniform int uPerspective;
uniform int uLit;
out vec4 fragColour;
void main() {
  vec3 d = uPerspective != 0 ? normalize(vQuadEye) : vec3(0.0, 0.0, -1.0);
  float along = dot(vQuadFromCentre, d);
  vec3 closest = vQuadFromCentre - along * d;
  float h2 = vRadius * vRadius - dot(closest, closest);
  if (h2 < 0.0) discard;
  float h = sqrt(h2);
  vec3 hitEye = vQuadEye + (-along - h) * d;
  vec4 clip = uProjection * vec4(hitEye, 1.0);
  if (clip.z < -clip.w) discard;  // before the near plane: clipped, as a mesh would be
  gl_FragDepth = 0.5 * (gl_DepthRange.diff * (clip.z / clip.w) + gl_DepthRange.near + gl_DepthRange.far);
  vec3 N = (closest - h * d) / vRadius;
  vec3 c = uLit != 0 ? shade(vColour.rgb, normalize(N)) : vColour.rgb;
  // The outer ring (where the surface turns away from the eye) in a contrasting colour.
  // (Squared: 0.78² and 0.92² of the radius, without a square root per fragment.)
  fragColour = vec4(withContrastRim(c, sphereRimWeight(1.0 - h2 / (vRadius * vRadius))), vColour.a);
}
