// geometry_cylinder_impostor.vert — thick cylinders as ray-cast impostors (after
// geometry_impostor_common.vert).
//
// Vertex half: the axis in eye space, cut to the near plane (clip z ≥ −w) for the quad only; its
// ends in pixels; the quad is the ends' segment widened by the larger end's half-width and
// lengthened by each end's, where an end's half-width bounds the projected disc of its radius
// (r · pixels per unit at its depth, stretched by 1/cos of its angle off the view axis as an
// off-axis sphere's outline is) plus one pixel. Each corner keeps its end's clip w (so the eye
// point it carries interpolates onto the pixel's eye ray) and gets clip z = 0, so the quad is
// never cut by the near or far plane; the fragment shader clips the true hit instead.
layout(location = 2) in vec4 iStartRadius;
layout(location = 3) in vec4 iEndMinPixels;
layout(location = 4) in vec4 iColour;
uniform int uThickOnly;  // leave the thin ones to the thin program (geometry_thin_cylinder.vert)
out vec3 vQuadEye;
flat out vec3 vStart;
flat out vec3 vAxis;
flat out vec3 vLengthRadii;
flat out float vHalfPixels;  // the larger end's radius on screen (the rim's width is in pixels)
void main() {
  vec3 A = (uView * vec4(iStartRadius.xyz, 1.0)).xyz;
  vec3 B = (uView * vec4(iEndMinPixels.xyz, 1.0)).xyz;
  vec3 axis = B - A;
  float len = length(axis);
  vStart = A;
  vAxis = len > 0.0 ? axis / len : vec3(0.0, 0.0, 1.0);
  float rA = max(iStartRadius.w, iEndMinPixels.w * worldPerPixel(A));
  float rB = max(iStartRadius.w, iEndMinPixels.w * worldPerPixel(B));
  vLengthRadii = vec3(len, rA, rB);
  vColour = iColour;
  vec4 cA = uProjection * vec4(A, 1.0);
  vec4 cB = uProjection * vec4(B, 1.0);
  float dA = cA.z + cA.w, dB = cB.z + cB.w;
  vec3 qA = A, qB = B;
  float wA = rA, wB = rB;
  // Wholly before the near plane, or thin enough for the thin program (which draws up to
  // THIN_PIXELS; this one from a hair below, so that none falls between the two).
  if ((dA < 0.0 && dB < 0.0) || (uThickOnly != 0 && thinnerThan(THIN_PIXELS * 0.99, A, rA, B, rB))) {
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0);
    vQuadEye = vec3(0.0);
    vHalfPixels = 0.0;
    return;
  }
  if (dA < 0.0) {
    float f = dA / (dA - dB);
    cA = mix(cA, cB, f); qA = mix(A, B, f); wA = mix(rA, rB, f);
  } else if (dB < 0.0) {
    float f = dB / (dB - dA);
    cB = mix(cB, cA, f); qB = mix(B, A, f); wB = mix(rB, rA, f);
  }
  vec2 halfViewport = 0.5 * uViewportSize;
  vec2 pA = cA.xy / cA.w * halfViewport, pB = cB.xy / cB.w * halfViewport;
  float pixelsPerUnit = uProjection[1][1] * halfViewport.y;
  float stretchA = 1.0, stretchB = 1.0;
  if (uPerspective != 0) {
    stretchA = sqrt(1.0 + dot(qA.xy, qA.xy) / (qA.z * qA.z));
    stretchB = sqrt(1.0 + dot(qB.xy, qB.xy) / (qB.z * qB.z));
  }
  vHalfPixels = max(wA * pixelsPerUnit / cA.w, wB * pixelsPerUnit / cB.w);
  float hA = wA * pixelsPerUnit / cA.w * stretchA * 1.02 + 1.0;
  float hB = wB * pixelsPerUnit / cB.w * stretchB * 1.02 + 1.0;
  vec2 along = pB - pA;
  float pixels = length(along);
  along = pixels > 1e-6 ? along / pixels : vec2(1.0, 0.0);
  vec2 side = vec2(-along.y, along.x);
  bool atB = aPosition.x > 0.0;
  vec4 c = atB ? cB : cA;
  vec2 offset = along * (atB ? hB : -hA) + side * (aPosition.y * max(hA, hB));
  c.xy += offset / halfViewport * c.w;
  vec4 e = uInverseProjection * c;
  vQuadEye = e.xyz / e.w;
  gl_Position = vec4(c.xy, 0.0, c.w);
}
