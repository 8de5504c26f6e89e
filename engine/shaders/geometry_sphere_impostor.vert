// geometry_sphere_impostor.vert — spheres as ray-cast impostors (after geometry_common.vert).
//
// Sphere impostor, vertex half: the unit quad's corner (aPosition.xy in [−1,1]²) placed in eye
// space on the plane that touches the sphere's near side, perpendicular to the eye→centre
// direction F. Every eye ray that meets the sphere crosses that plane inside the tangent cone
// (half-angle asin(r/D) for centre distance D), whose radius there is (D − r)·r/√(D² − r²); a
// square of that half-size holds the cone's section, so the quad covers the sphere's projection
// under any projection matrix with the eye at the origin (symmetric, off-axis, stereo).
// Orthographic: rays along −z, the quad faces +z at the sphere's front with half-size r.
layout(location = 2) in vec4 iCentreRadius;
layout(location = 4) in vec4 iColour;
out vec3 vQuadEye;           // the quad point in eye space (a point on this fragment's eye ray)
out vec3 vQuadFromCentre;    // the same point relative to the sphere's centre (small numbers)
flat out float vRadius;
void main() {
  vec3 C = (uView * vec4(iCentreRadius.xyz, 1.0)).xyz;
  float r = iCentreRadius.w;
  vec3 F = vec3(0.0, 0.0, -1.0);
  float halfSize = r;
  vec3 planeCentre = C + vec3(0.0, 0.0, r);
  if (uPerspective != 0) {
    float D = length(C);
    if (D <= r) {  // the eye inside the sphere: nothing to see from outside, drop it
      gl_Position = vec4(0.0, 0.0, 2.0, 1.0);
      vQuadEye = vQuadFromCentre = vec3(0.0);
      vRadius = 0.0;
      vColour = iColour;
      vNormalEye = vec3(0.0, 0.0, 1.0);
      return;
    }
    F = C / D;
    halfSize = (D - r) * r / sqrt((D - r) * (D + r));
    planeCentre = F * (D - r);
  }
  // A frame (R, U, −F), right-handed, so the quad winds counter-clockwise towards the eye.
  vec3 helper = abs(F.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  vec3 R = normalize(cross(F, helper));
  vec3 U = cross(R, F);
  vec3 offset = (R * aPosition.x + U * aPosition.y) * halfSize;
  vQuadEye = planeCentre + offset;
  vQuadFromCentre = -F * r + offset;  // planeCentre − C, without cancelling two large vectors
  vRadius = r;
  vColour = iColour;
  vNormalEye = -F;
  gl_Position = uProjection * vec4(vQuadEye, 1.0);
}
