// The geometry pass: one program per primitive family (cylinders, spheres, matrix-placed meshes,
// lines), one instanced draw per family and pass, a per-view back-to-front sort of the few
// transparent instances. GLSL 3.30 so it runs on the 3.3 fallback context as well.
//
// Spheres are ray-cast impostors: one quad per instance that covers the sphere's projection, a
// fragment shader that intersects the eye ray with the sphere, discards misses and writes the
// hit's depth and normal. Sample spheres are most of the teaching scene (10^5 of them), and a
// 12×8 mesh costs 168 triangles each where the impostor costs 2 and is exactly round.
//
// What keeps 10^5 samples interactive on llvmpipe (docs/performance.md has the figures):
//   - cylinders are one quad each too: the ray-cast impostor for thick ones, and for the thin
//     ones (nearly every ray: 1–4 pixels wide) a quad with analytic shading across its width and
//     no per-fragment depth, so that llvmpipe tests depth before shading;
//   - the opaque spheres that nearer spheres hide are found on the CPU per view and left out
//     (conservatively: the picture does not change), and the visible set is kept while the view
//     and the spheres stay;
//   - spheres are drawn before the rays, so what they hide of the rays is never shaded;
//   - an unchanged family is not uploaded again (the teaching scene is rebuilt every frame).
#include "vvrt/engine/render/geometry_pass.h"

#include <glad/gl.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

#include "vvrt/engine/gl/gl_check.h"
#include "vvrt/engine/gl/gl_log.h"
#include "vvrt/engine/gl/shader.h"
#include "vvrt/engine/render/mesh.h"

namespace vvrt::engine {

void GeometryList::clear() {
  cylinders.clear();
  spheres.clear();
  boxes.clear();
  quads.clear();
  boxEdges.clear();
  grids.clear();
}

std::size_t GeometryList::instanceCount() const {
  return cylinders.size() + spheres.size() + boxes.size() + quads.size() + boxEdges.size() + grids.size();
}

namespace {

// ---- shaders ----------------------------------------------------------------------------------

// GeometryShading's ambient + Lambert, in eye space (the view matrix is rigid, so its 3×3 part
// maps normals). N is unit length.
constexpr const char* kShading = R"(
uniform vec3 uLightEye;
uniform float uAmbient;
uniform float uDiffuse;
vec3 shade(vec3 colour, vec3 N) {
  return colour * (uAmbient + uDiffuse * max(dot(N, uLightEye), 0.0));
}
)";

// Shared by the rasterised families. Back faces (the grey box's far side, a quad from behind)
// are lit as front faces.
constexpr const char* kFragment = R"(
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
)";

constexpr const char* kCommonVertex = R"(
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uView;
uniform mat4 uProjection;
// World size of one pixel at eye distance 1 (perspective) or anywhere (orthographic).
uniform float uPixelScale;
uniform int uPerspective;
out vec3 vNormalEye;
out vec4 vColour;
float worldPerPixel(vec3 world) {
  float distance = max(-(uView * vec4(world, 1.0)).z, 0.0);
  return uPerspective != 0 ? uPixelScale * distance : uPixelScale;
}
void emit(vec3 world, vec3 normal, vec4 colour) {
  vNormalEye = mat3(uView) * normal;
  vColour = colour;
  gl_Position = uProjection * (uView * vec4(world, 1.0));
}
)";

// The mesh path (the fallback, and the reference the impostors are tested against): the unit
// 8-sided cylinder (z from 0 to 1, radius 1) laid along start→end in an orthonormal frame
// (u, v, w) with u × v = w, so the winding stays counter-clockwise outside.
constexpr const char* kCylinderMeshVertex = R"(
layout(location = 2) in vec4 iStartRadius;
layout(location = 3) in vec4 iEndMinPixels;
layout(location = 4) in vec4 iColour;
void main() {
  vec3 a = iStartRadius.xyz;
  vec3 axis = iEndMinPixels.xyz - a;
  float len = length(axis);
  vec3 w = len > 0.0 ? axis / len : vec3(0.0, 0.0, 1.0);
  vec3 helper = abs(w.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
  vec3 u = normalize(cross(helper, w));
  vec3 v = cross(w, u);
  vec3 centre = a + axis * aPosition.z;
  float r = max(iStartRadius.w, iEndMinPixels.w * worldPerPixel(centre));
  vec3 world = centre + (u * aPosition.x + v * aPosition.y) * r;
  emit(world, u * aNormal.x + v * aNormal.y + w * aNormal.z, iColour);
}
)";

// Cylinder impostors. The mesh above is 32 long thin triangles per ray, and llvmpipe pays for
// each of them along the whole ray's length (a 1-pixel-wide facet still walks every 4×4 block it
// crosses), so a 48×48 screen spent 20M fragment invocations on 4k rays. The impostor is one
// screen-aligned quad that bounds the ray's projection; the fragment shader intersects the eye
// ray with the true surface (side and flat caps) and writes that hit's depth and normal.
//
// The shape is the mesh's: the radius at each end is max(radius, minPixels · world size of a
// pixel there) and varies linearly between the ends (a cone frustum when the pixel floor is in
// force). The fragment shader takes the radius at the eye ray's closest approach to the axis and
// intersects the cylinder of that radius, which differs from the frustum by far less than a
// pixel (rays are thin, their ends' radii close).
constexpr const char* kImpostorCommonVertex = R"(
layout(location = 0) in vec3 aPosition;
uniform mat4 uView;
uniform mat4 uProjection;
uniform mat4 uInverseProjection;
uniform vec2 uViewportSize;
uniform float uPixelScale;
uniform int uPerspective;
flat out vec4 vColour;
float worldPerPixel(vec3 eye) {
  return uPerspective != 0 ? uPixelScale * max(-eye.z, 0.0) : uPixelScale;
}
// Both ends' radii at most `pixels` pixels (and both ends in front of the eye).
bool thinnerThan(float pixels, vec3 A, float rA, vec3 B, float rB) {
  return rA <= pixels * worldPerPixel(A) && rB <= pixels * worldPerPixel(B);
}
)";

// Vertex half: the axis in eye space, cut to the near plane (clip z ≥ −w) for the quad only; its
// ends in pixels; the quad is the ends' segment widened by the larger end's half-width and
// lengthened by each end's, where an end's half-width bounds the projected disc of its radius
// (r · pixels per unit at its depth, stretched by 1/cos of its angle off the view axis as an
// off-axis sphere's outline is) plus one pixel. Each corner keeps its end's clip w (so the eye
// point it carries interpolates onto the pixel's eye ray) and gets clip z = 0, so the quad is
// never cut by the near or far plane; the fragment shader clips the true hit instead.
constexpr const char* kCylinderImpostorVertex = R"(
layout(location = 2) in vec4 iStartRadius;
layout(location = 3) in vec4 iEndMinPixels;
layout(location = 4) in vec4 iColour;
uniform int uThickOnly;  // leave the thin ones to the thin program (see kThinCylinderVertex)
out vec3 vQuadEye;
flat out vec3 vStart;
flat out vec3 vAxis;
flat out vec3 vLengthRadii;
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
  // kThinPixels; this one from a hair below, so that none falls between the two).
  if ((dA < 0.0 && dB < 0.0) || (uThickOnly != 0 && thinnerThan(THIN_PIXELS * 0.99, A, rA, B, rB))) {
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0);
    vQuadEye = vec3(0.0);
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
)";

// Fragment half: the eye ray o + t·d (o the quad point) against the cylinder of axis
// A + s·w, s in [0, L]. With m = o − A split into its part along w and across it (m⊥, d⊥), the
// ray's closest approach to the axis line is at t0 = −(m⊥·d⊥)/(d⊥·d⊥), at distance |m⊥ + t0 d⊥|
// (taken as a vector, so nothing large cancels); the side is hit at t0 − √((r² − dist²)/(d⊥·d⊥)).
// If that hit lies past an end, the ray may still enter through the cap there: the plane s = 0
// (or L) crossed within the radius. Normals: radial on the side, ∓w on the caps.
constexpr const char* kCylinderImpostorFragment = R"(
in vec3 vQuadEye;
flat in vec3 vStart;
flat in vec3 vAxis;
flat in vec3 vLengthRadii;
flat in vec4 vColour;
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
  fragColour = vec4(uLit != 0 ? shade(vColour.rgb, normalize(N)) : vColour.rgb, vColour.a);
}
)";

// Thin cylinders (both ends' radii at most THIN_PIXELS pixels: nearly every ray), drawn without
// a per-fragment depth: a quad between the two silhouette lines, its corners on the surface at
// E ± r·S (S across the axis and the line of sight), lengthened at each end by the cap's
// foreshortened radius r·|v·w|, and its depth the axis's moved r towards the eye: the surface's
// on the centre line, nearer than it by at most r towards the outline (where the mesh's facets
// were as near, within 8 % of r, at the centre, and at the axis's depth at the outline). The normal is analytic across the width
// (N = u·S + √(1 − u²)·F, u from −1 to 1, F the axis's side facing the eye), so the ray is shaded as
// the round cylinder it stands for. With no gl_FragDepth and no discard llvmpipe tests depth
// before shading, and a ray is one quad where the mesh was eight long facets per side.
constexpr const char* kThinCylinderVertex = R"(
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
    return;
  }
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
)";

constexpr const char* kThinCylinderFragment = R"(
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
)";

// The unit sphere mesh scaled and moved (the fallback when impostors are switched off).
constexpr const char* kSphereMeshVertex = R"(
layout(location = 2) in vec4 iCentreRadius;
layout(location = 4) in vec4 iColour;
void main() {
  emit(iCentreRadius.xyz + aPosition * iCentreRadius.w, aNormal, iColour);
}
)";

// Sphere impostor, vertex half: the unit quad's corner (aPosition.xy in [−1,1]²) placed in eye
// space on the plane that touches the sphere's near side, perpendicular to the eye→centre
// direction F. Every eye ray that meets the sphere crosses that plane inside the tangent cone
// (half-angle asin(r/D) for centre distance D), whose radius there is (D − r)·r/√(D² − r²); a
// square of that half-size holds the cone's section, so the quad covers the sphere's projection
// under any projection matrix with the eye at the origin (symmetric, off-axis, stereo).
// Orthographic: rays along −z, the quad faces +z at the sphere's front with half-size r.
constexpr const char* kSphereImpostorVertex = R"(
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
)";

// Sphere impostor, fragment half: the eye ray through this fragment, o + t·d with o the quad
// point, against |p − C| = r. Solved from the ray's closest approach to the centre (not the
// textbook quadratic, whose b² − c cancels to nothing for a 10⁻³ sphere three units away):
// closest = (o − C) − ((o − C)·d) d, h² = r² − |closest|², hit at t = −(o − C)·d − h, normal
// (closest − h d)/r. The depth is the hit's, through the same projection and depth range as
// the rasterised geometry, so the volume pass composites against the true surface.
constexpr const char* kSphereImpostorFragment = R"(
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
  fragColour = vec4(uLit != 0 ? shade(vColour.rgb, normalize(N)) : vColour.rgb, vColour.a);
}
)";

// Boxes and quads: affine placements (rotation, non-uniform scale, translation). Their normals
// are axis-aligned in the unit mesh, so M·n keeps the right direction under any axis scaling.
constexpr const char* kMeshVertex = R"(
layout(location = 2) in mat4 iTransform;
layout(location = 6) in vec4 iColour;
void main() {
  vec4 world = iTransform * vec4(aPosition, 1.0);
  vec3 n = mat3(iTransform) * aNormal;
  emit(world.xyz / world.w, length(n) > 0.0 ? normalize(n) : vec3(0.0, 0.0, 1.0), iColour);
}
)";

// Lines may be placed projectively (a frustum is the cube's edges under an inverse
// view-projection): clip = P·V·(M·p) with no divide in between, which is the same projective
// point and keeps straight lines straight.
constexpr const char* kLineVertex = R"(
layout(location = 2) in mat4 iTransform;
layout(location = 6) in vec4 iColour;
void main() {
  vNormalEye = vec3(0.0, 0.0, 1.0);
  vColour = iColour;
  gl_Position = uProjection * (uView * (iTransform * vec4(aPosition, 1.0)));
}
)";

// ---- families ---------------------------------------------------------------------------------

enum Family { kCylinders, kSpheres, kBoxes, kQuads, kBoxEdges, kGrids, kFamilyCount };
enum Program {
  kCylinderProgram,
  kSphereProgram,
  kMeshProgram,
  kLineProgram,
  kSphereMeshProgram,
  kCylinderMeshProgram,
  kThinCylinderProgram,
  kProgramCount
};

constexpr std::array<Program, kFamilyCount> kProgramOf = {kCylinderProgram, kSphereProgram, kMeshProgram,
                                                          kMeshProgram,     kLineProgram,   kLineProgram};
constexpr std::array<std::size_t, kFamilyCount> kStride = {sizeof(CylinderInstance), sizeof(SphereInstance),
                                                           sizeof(MeshInstance),     sizeof(MeshInstance),
                                                           sizeof(MeshInstance),     sizeof(MeshInstance)};
constexpr std::array<bool, kFamilyCount> kLit = {true, true, true, false, false, false};

static_assert(sizeof(CylinderInstance) == 48 && sizeof(SphereInstance) == 32 && sizeof(MeshInstance) == 80,
              "instance structs must be tightly packed floats (their layout is the vertex format)");

// Cylinders whose ends' radii are at most this many pixels take the thin program (no per-fragment
// depth; see kThinCylinderVertex), the rest the ray-cast impostor.
constexpr float kThinCylinderPixels = 2.0f;

const void* offset(std::size_t bytes) { return reinterpret_cast<const void*>(bytes); }

// Points the instance attributes of `family` at `buffer`, starting at instance `first`
// (an attribute offset stands in for GL 4.2's base instance).
void pointInstanceAttributes(Family family, GLuint buffer, std::size_t first) {
  const GLsizei stride = GLsizei(kStride[std::size_t(family)]);
  const std::size_t base = first * kStride[std::size_t(family)];
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  const auto attribute = [&](GLuint location, std::size_t bytes) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, 4, GL_FLOAT, GL_FALSE, stride, offset(base + bytes));
    glVertexAttribDivisor(location, 1);
  };
  switch (family) {
    case kCylinders:
      attribute(2, offsetof(CylinderInstance, start));
      attribute(3, offsetof(CylinderInstance, end));
      attribute(4, offsetof(CylinderInstance, colour));
      break;
    case kSpheres:
      attribute(2, offsetof(SphereInstance, centre));
      attribute(4, offsetof(SphereInstance, colour));
      break;
    default:
      for (GLuint column = 0; column < 4; ++column) {
        attribute(2 + column, offsetof(MeshInstance, transform) + column * sizeof(glm::vec4));
      }
      attribute(6, offsetof(MeshInstance, colour));
      break;
  }
}

// The family's vectors in the list, as bytes (all instance structs are plain floats).
struct FamilyData {
  const void* data = nullptr;
  std::size_t count = 0;
};

glm::vec3 centreOf(const CylinderInstance& c) { return 0.5f * (c.start + c.end); }
glm::vec3 centreOf(const SphereInstance& s) { return s.centre; }
glm::vec3 centreOf(const MeshInstance& m) {
  const glm::vec4 c = m.transform[3];
  return c.w != 0.0f ? glm::vec3(c) / c.w : glm::vec3(c);
}
float opacityOf(const CylinderInstance& c) { return c.colour.w; }
float opacityOf(const SphereInstance& s) { return s.colour.w; }
float opacityOf(const MeshInstance& m) { return m.colour.w; }


// ---- hidden sample spheres ----------------------------------------------------------------------

// Sphere impostors write their depth, so llvmpipe shades every fragment of every quad before the
// depth test: 10^5 samples overlapping ray behind ray are tens of millions of fragments. Most of
// them are hidden behind nearer samples, and those are found on the CPU per view: front to back
// (roughly: the order only decides how many are found), each sphere is tested against a grid of
// 4×4-pixel cells holding, per cell, a distance beyond which everything in the cell is hidden;
// a sphere that can show writes what its own disc hides into the cells inside it.
//
// Both bounds are conservative, so a culled sphere could not have changed a pixel: a sphere at
// distance D from the eye (perspective; orthographic: its depth, rays parallel) with radius r
//   - covers no pixel centre outside its projected centre ± (r·f·(1 + |x|/z)/(z − r) + 1) pixels
//     (f pixels per unit on the image plane, x its eye-space offset, z its depth), and no ray
//     reaches it before D − r;
//   - hides, in a cell whose pixel centres are all within δ pixels of its projected centre, all
//     beyond D − √(r² − ρ²) on every ray there, ρ = D·δ/f (two rays δ pixels apart on the image
//     plane differ by at most δ/f radians, so the ray passes within ρ of the centre).
// A sphere is culled when every cell its bounding box touches hides from nearer than its D − r,
// less a margin of 2 % of r and a few depth-buffer steps (so equal depths never decide). Spheres
// near the near or far plane, and off-screen ones' absence, are handled apart: the former are
// always drawn and hide nothing, the latter are dropped.
constexpr int kCullCell = 2;
// Tiles of kTileCells² cells hold their cells' largest value: most hidden spheres are found on
// them alone.
constexpr int kTileCells = 4;
// Below this many opaque spheres the pass draws them all (the culling costs ~50 ns a sphere).
constexpr std::size_t kCullFrom = 2048;

struct SphereCulling {
  std::vector<float> cells, tiles;
  std::vector<std::uint8_t> keep;
  struct Candidate {
    float distance, x, y, extentX, extentY;
    std::uint32_t index;
  };
  std::vector<Candidate> candidates, sorted;
  std::vector<std::uint32_t> bucketStart;
};

// Appends to `out`, in their original order, the spheres of `in` that can show in `view`.
void cullHiddenSpheres(const std::vector<SphereInstance>& in, const View& view, SphereCulling& s,
                       std::vector<SphereInstance>& out) {
  const int W = std::max(view.viewport.z, 1), H = std::max(view.viewport.w, 1);
  const glm::mat4& P = view.projection;
  const bool perspective = P[2][3] != 0.0f;
  const float fx = 0.5f * float(W) * std::abs(P[0][0]), fy = 0.5f * float(H) * std::abs(P[1][1]);
  const float f = std::min(fx, fy);
  // Near and far planes and the depth buffer's step (24 bits; NDC step 2^-23) from the projection.
  float nearPlane = 0, farPlane = 0, step = 0;
  if (perspective) {
    nearPlane = P[3][2] / (P[2][2] - 1.0f);
    farPlane = P[3][2] / (P[2][2] + 1.0f);
    step = std::ldexp(1.0f, -23) / std::abs(P[3][2]);  // × depth²
  } else {
    nearPlane = (1.0f + P[3][2]) / P[2][2];
    farPlane = (P[3][2] - 1.0f) / P[2][2];
    step = std::ldexp(1.0f, -23) / std::abs(P[2][2]);
  }
  const bool usable = std::isfinite(nearPlane) && std::isfinite(farPlane) && farPlane > nearPlane && f > 0.0f &&
                      (!perspective || nearPlane > 0.0f);
  if (!usable) {
    out.insert(out.end(), in.begin(), in.end());
    return;
  }
  // 1. Project: always-drawn, dropped (off-screen) or a candidate.
  s.keep.assign(in.size(), 1);
  s.candidates.clear();
  float nearest = INFINITY, farthest = 0.0f;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const SphereInstance& sp = in[i];
    const glm::vec4 C = view.view * glm::vec4(sp.centre, 1.0f);
    const float depth = -C.z, r = sp.radius;
    if (!(r > 0.0f) || !(depth - r > 1.01f * nearPlane) || !(depth + r < 0.99f * farPlane)) continue;
    const glm::vec4 clip = P * C;
    const float x = (clip.x / clip.w * 0.5f + 0.5f) * float(W), y = (clip.y / clip.w * 0.5f + 0.5f) * float(H);
    float ex = fx * r + 1.0f, ey = fy * r + 1.0f, distance = depth;
    if (perspective) {
      ex = fx * r * (1.0f + std::abs(C.x) / depth) / (depth - r) + 1.0f;
      ey = fy * r * (1.0f + std::abs(C.y) / depth) / (depth - r) + 1.0f;
      distance = glm::length(glm::vec3(C));
    }
    if (!(x + ex >= 0.0f && x - ex <= float(W) && y + ey >= 0.0f && y - ey <= float(H))) {
      s.keep[i] = 0;  // off-screen (NaN positions are kept)
      if (std::isnan(x) || std::isnan(y)) s.keep[i] = 1;
      continue;
    }
    s.candidates.push_back({distance, x, y, ex, ey, std::uint32_t(i)});
    nearest = std::min(nearest, distance);
    farthest = std::max(farthest, distance);
  }
  // 2. Roughly front to back: a counting sort on distance.
  const std::size_t n = s.candidates.size();
  const std::size_t buckets = std::clamp<std::size_t>(n / 4, 1, 4096);
  const float scale = farthest > nearest ? float(buckets - 1) / (farthest - nearest) : 0.0f;
  const auto bucketOf = [&](float d) { return std::min(buckets - 1, std::size_t((d - nearest) * scale)); };
  s.bucketStart.assign(buckets + 1, 0);
  for (const auto& c : s.candidates) ++s.bucketStart[bucketOf(c.distance) + 1];
  for (std::size_t b = 0; b < buckets; ++b) s.bucketStart[b + 1] += s.bucketStart[b];
  s.sorted.resize(n);
  for (const auto& c : s.candidates) s.sorted[s.bucketStart[bucketOf(c.distance)]++] = c;
  // 3. Test, then let the visible ones hide.
  const int cw = (W + kCullCell - 1) / kCullCell, ch = (H + kCullCell - 1) / kCullCell;
  const int tw = (cw + kTileCells - 1) / kTileCells, th = (ch + kTileCells - 1) / kTileCells;
  s.cells.assign(std::size_t(cw) * std::size_t(ch), INFINITY);
  s.tiles.assign(std::size_t(tw) * std::size_t(th), INFINITY);
  const auto cellRange = [](float lo, float hi, int count, int& a, int& b) {
    a = std::max(0, int(std::floor(lo / float(kCullCell))));
    b = std::min(count - 1, int(std::floor(hi / float(kCullCell))));
  };
  for (const auto& c : s.sorted) {
    const float r = in[c.index].radius;
    const float depthStep = perspective ? step * c.distance * c.distance : step;
    const float front = c.distance - r - (0.02f * r + 4.0f * depthStep);
    int x0, x1, y0, y1;
    cellRange(c.x - c.extentX, c.x + c.extentX, cw, x0, x1);
    cellRange(c.y - c.extentY, c.y + c.extentY, ch, y0, y1);
    if (!(x0 <= x1 && y0 <= y1)) continue;  // no pixel of the viewport (kept)
    bool tilesHide = true;
    for (int ty = y0 / kTileCells; ty <= y1 / kTileCells && tilesHide; ++ty) {
      const float* row = &s.tiles[std::size_t(ty) * std::size_t(tw)];
      for (int tx = x0 / kTileCells; tx <= x1 / kTileCells; ++tx) {
        if (!(row[tx] < front)) {
          tilesHide = false;
          break;
        }
      }
    }
    if (tilesHide) {
      s.keep[c.index] = 0;
      continue;
    }
    bool hidden = true;
    for (int cy = y0; cy <= y1 && hidden; ++cy) {
      const float* row = &s.cells[std::size_t(cy) * std::size_t(cw)];
      for (int cx = x0; cx <= x1; ++cx) {
        if (!(row[cx] < front)) {
          hidden = false;
          break;
        }
      }
    }
    if (hidden) {
      s.keep[c.index] = 0;
      continue;
    }
    const float inner = perspective ? f * r / c.distance : f * r;  // pixels
    const float toRho2 = perspective ? (c.distance / f) * (c.distance / f) : 1.0f / (f * f);
    const float sphereFront = c.distance - r;  // no cell can get below this from this sphere
    cellRange(c.x - inner, c.x + inner, cw, x0, x1);
    cellRange(c.y - inner, c.y + inner, ch, y0, y1);
    bool lowered = false;
    for (int cy = y0; cy <= y1; ++cy) {
      const float py0 = float(cy * kCullCell) + 0.5f, py1 = float(std::min((cy + 1) * kCullCell, H)) - 0.5f;
      const float dy = std::max(std::abs(py0 - c.y), std::abs(py1 - c.y));
      float* row = &s.cells[std::size_t(cy) * std::size_t(cw)];
      for (int cx = x0; cx <= x1; ++cx) {
        if (row[cx] <= sphereFront) continue;  // already hidden from nearer than this sphere could
        const float px0 = float(cx * kCullCell) + 0.5f, px1 = float(std::min((cx + 1) * kCullCell, W)) - 0.5f;
        const float dx = std::max(std::abs(px0 - c.x), std::abs(px1 - c.x));
        const float rho2 = (dx * dx + dy * dy) * toRho2;
        if (rho2 >= r * r) continue;
        const float hides = c.distance - std::sqrt(r * r - rho2);
        if (hides < row[cx]) {
          row[cx] = hides;
          lowered = true;
        }
      }
    }
    // The tiles those cells lie in: their largest cell again.
    if (!lowered || x0 > x1 || y0 > y1) continue;
    for (int ty = y0 / kTileCells; ty <= y1 / kTileCells; ++ty) {
      for (int tx = x0 / kTileCells; tx <= x1 / kTileCells; ++tx) {
        float largest = 0.0f;
        const int cx1 = std::min(cw, (tx + 1) * kTileCells), cy1 = std::min(ch, (ty + 1) * kTileCells);
        for (int cy = ty * kTileCells; cy < cy1; ++cy) {
          const float* row = &s.cells[std::size_t(cy) * std::size_t(cw)];
          for (int cx = tx * kTileCells; cx < cx1; ++cx) largest = std::max(largest, row[cx]);
        }
        s.tiles[std::size_t(ty) * std::size_t(tw) + std::size_t(tx)] = largest;
      }
    }
  }
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (s.keep[i]) out.push_back(in[i]);
  }
}

}  // namespace

struct GeometryPass::Impl {
  std::array<gl::ShaderProgram, kProgramCount> programs{
      gl::ShaderProgram("geometry-cylinders"), gl::ShaderProgram("geometry-sphere-impostors"),
      gl::ShaderProgram("geometry-meshes"), gl::ShaderProgram("geometry-lines"),
      gl::ShaderProgram("geometry-sphere-meshes"), gl::ShaderProgram("geometry-cylinder-meshes"),
      gl::ShaderProgram("geometry-thin-cylinders")};
  std::array<Mesh, kFamilyCount> meshes;  // spheres: the impostor quad
  Mesh sphereMesh;                        // the mesh path's UV sphere
  Mesh cylinderMesh;                      // the mesh path's 8-sided cylinder
  SphereDrawing sphereDrawing = SphereDrawing::Impostor;
  CylinderDrawing cylinderDrawing = CylinderDrawing::Impostor;
  std::array<GLuint, kFamilyCount> opaqueBuffers{};
  std::array<GLuint, kFamilyCount> transparentBuffers{};
  // Opaque instances are uploaded; transparent ones stay here for each view's sort.
  std::array<std::size_t, kFamilyCount> opaqueCounts{};
  std::vector<CylinderInstance> transparentCylinders;
  std::vector<SphereInstance> transparentSpheres;
  std::array<std::vector<MeshInstance>, kFamilyCount> transparentMeshes;  // boxes, quads, lines
  // Reused per view: the transparent draw order.
  struct Item {
    float distance2;
    Family family;
    std::uint32_t index;
  };
  std::vector<Item> items;

  // What each opaque buffer holds, to skip re-uploading an unchanged family (the teaching scene
  // is rebuilt every frame, and mostly the same).
  std::array<std::vector<unsigned char>, kFamilyCount> uploadedOpaque;
  std::array<bool, kFamilyCount> opaqueUploaded{};
  bool cullSpheres = true;
  SphereCulling culling;
  std::vector<SphereInstance> visibleSpheres;
  // The spheres last culled from, and a generation that changes with them; per view (two, for
  // stereo) the visible set found, in its own buffer, reused while view and spheres stay.
  std::vector<SphereInstance> culledFrom;
  std::uint64_t sphereGeneration = 1;
  struct CullSlot {
    glm::mat4 view{0.0f}, projection{0.0f};
    glm::ivec4 viewport{0};
    std::uint64_t generation = 0;
    GLuint buffer = 0;
    std::size_t visible = 0;
    std::uint64_t lastUse = 0;
  };
  std::array<CullSlot, 2> cullSlots;
  std::uint64_t cullUses = 0;

  // The slot holding `view`'s visible spheres, culled now if it has none for this generation.
  CullSlot& culledFor(const View& view, GeometryPassStats& stats) {
    ++cullUses;
    for (CullSlot& slot : cullSlots) {
      if (slot.generation == sphereGeneration && slot.viewport == view.viewport && slot.view == view.view &&
          slot.projection == view.projection) {
        slot.lastUse = cullUses;
        stats.culledSpheres = opaqueCounts[kSpheres] - slot.visible;
        return slot;
      }
    }
    CullSlot& slot = cullSlots[0].lastUse <= cullSlots[1].lastUse ? cullSlots[0] : cullSlots[1];
    visibleSpheres.clear();
    const auto start = std::chrono::steady_clock::now();
    cullHiddenSpheres(opaqueSpheres, view, culling, visibleSpheres);
    stats.cullMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    upload(slot.buffer, visibleSpheres.data(), visibleSpheres.size() * sizeof(SphereInstance));
    slot.view = view.view;
    slot.projection = view.projection;
    slot.viewport = view.viewport;
    slot.generation = sphereGeneration;
    slot.visible = visibleSpheres.size();
    slot.lastUse = cullUses;
    stats.culledSpheres = opaqueCounts[kSpheres] - slot.visible;
    return slot;
  }

  // Spheres are culled per view (and uploaded then) when there are many opaque impostors.
  bool cullingApplies() const { return cullSpheres && impostors() && opaqueCounts[kSpheres] >= kCullFrom; }

  void uploadOpaque(Family family, const void* data, std::size_t bytes) {
    std::vector<unsigned char>& last = uploadedOpaque[family];
    if (opaqueUploaded[family] && last.size() == bytes && (bytes == 0 || std::memcmp(last.data(), data, bytes) == 0)) {
      return;
    }
    upload(opaqueBuffers[family], data, bytes);
    const auto* begin = static_cast<const unsigned char*>(data);
    last.assign(begin, begin + bytes);
    opaqueUploaded[family] = true;
  }

  template <class T>
  void split(Family family, const std::vector<T>& all, std::vector<T>& transparent, std::vector<T>& opaque) {
    transparent.clear();
    opaque.clear();
    for (const T& t : all) (opacityOf(t) < 1.0f ? transparent : opaque).push_back(t);
    opaqueCounts[family] = opaque.size();
    if constexpr (std::is_same_v<T, SphereInstance>) {
      if (cullingApplies()) {  // culled and uploaded per view, in drawOpaque
        if (culledFrom.size() != opaque.size() ||
            std::memcmp(culledFrom.data(), opaque.data(), opaque.size() * sizeof(SphereInstance)) != 0) {
          culledFrom.assign(opaque.begin(), opaque.end());
          ++sphereGeneration;
        }
        return;
      }
    }
    uploadOpaque(family, opaque.data(), opaque.size() * sizeof(T));
  }

  static void upload(GLuint buffer, const void* data, std::size_t bytes) {
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    // Orphan, then fill: the driver need not wait for last frame's draws from this buffer.
    VVRT_GL_CHECK(glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), nullptr, GL_STREAM_DRAW));
    if (bytes > 0) glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), data);
  }

  // Spheres as impostors unless switched off or their program failed to build.
  bool impostors() const {
    return sphereDrawing == SphereDrawing::Impostor && programs[kSphereProgram].state() == gl::ProgramState::Ready;
  }
  // Cylinders likewise.
  bool cylinderImpostors() const {
    return cylinderDrawing == CylinderDrawing::Impostor &&
           programs[kCylinderProgram].state() == gl::ProgramState::Ready &&
           programs[kThinCylinderProgram].state() == gl::ProgramState::Ready;
  }
  Program programIdFor(Family f) const {
    if (f == kSpheres && !impostors()) return kSphereMeshProgram;
    if (f == kCylinders && !cylinderImpostors()) return kCylinderMeshProgram;
    return kProgramOf[f];
  }
  gl::ShaderProgram& programFor(Family f) { return programs[programIdFor(f)]; }
  const Mesh& meshFor(Family f) const {
    if (f == kSpheres && !impostors()) return sphereMesh;
    if (f == kCylinders && !cylinderImpostors()) return cylinderMesh;
    return meshes[f];
  }
  // Closed meshes hide their back faces; quads, lines and impostors (a quad facing the eye) are
  // drawn from both sides.
  bool cullBackFaces(Family f) const {
    return f == kBoxes || (f == kSpheres && !impostors()) || (f == kCylinders && !cylinderImpostors());
  }

  // Scratch for the opaque halves (kept to reuse their capacity).
  std::vector<CylinderInstance> opaqueCylinders;
  std::vector<SphereInstance> opaqueSpheres;
  std::vector<MeshInstance> opaqueMeshes;
};

GeometryPass::GeometryPass() : impl_(std::make_unique<Impl>()) {
  const std::string version = "#version 330 core";
  const std::string thinPixelsDefine = "#define THIN_PIXELS " + std::to_string(kThinCylinderPixels) + "\n";
  const std::array<const char*, kProgramCount> vertexBodies = {kCylinderImpostorVertex, kSphereImpostorVertex,
                                                               kMeshVertex,             kLineVertex,
                                                               kSphereMeshVertex,       kCylinderMeshVertex,
                                                               kThinCylinderVertex};
  for (int p = 0; p < kProgramCount; ++p) {
    const char* fragment = p == kSphereProgram          ? kSphereImpostorFragment
                           : p == kCylinderProgram      ? kCylinderImpostorFragment
                           : p == kThinCylinderProgram  ? kThinCylinderFragment
                                                        : kFragment;
    const bool cylinderImpostor = p == kCylinderProgram || p == kThinCylinderProgram;
    const char* common = cylinderImpostor ? kImpostorCommonVertex : kCommonVertex;
    impl_->programs[std::size_t(p)].build(
        gl::ShaderStageSource{version, {thinPixelsDefine, common, vertexBodies[std::size_t(p)]}},
        gl::ShaderStageSource{version, {kShading, fragment}});
  }
  // Cylinder impostors are quads; the mesh fallback has 8 sides (rays are a few pixels wide:
  // they look as round as 16 there, at half the triangles).
  impl_->meshes[kCylinders] = Mesh(makeQuadMesh());
  impl_->cylinderMesh = Mesh(makeCylinderMesh(8));
  impl_->meshes[kSpheres] = Mesh(makeQuadMesh());
  impl_->sphereMesh = Mesh(makeSphereMesh(12, 8));
  impl_->meshes[kBoxes] = Mesh(makeBoxMesh());
  impl_->meshes[kQuads] = Mesh(makeQuadMesh());
  impl_->meshes[kBoxEdges] = Mesh(makeBoxEdgesMesh());
  impl_->meshes[kGrids] = Mesh(makeGridMesh(GeometryList::kGridCells));
  glGenBuffers(kFamilyCount, impl_->opaqueBuffers.data());
  glGenBuffers(kFamilyCount, impl_->transparentBuffers.data());
  for (Impl::CullSlot& slot : impl_->cullSlots) glGenBuffers(1, &slot.buffer);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

GeometryPass::~GeometryPass() {
  if (!impl_) return;
  glDeleteBuffers(kFamilyCount, impl_->opaqueBuffers.data());
  glDeleteBuffers(kFamilyCount, impl_->transparentBuffers.data());
  for (Impl::CullSlot& slot : impl_->cullSlots) glDeleteBuffers(1, &slot.buffer);
}

bool GeometryPass::ready() const {
  return std::all_of(impl_->programs.begin(), impl_->programs.end(),
                     [](const gl::ShaderProgram& p) { return p.state() == gl::ProgramState::Ready; });
}

void GeometryPass::setSphereDrawing(SphereDrawing drawing) { impl_->sphereDrawing = drawing; }
void GeometryPass::setSphereCulling(bool on) { impl_->cullSpheres = on; }
bool GeometryPass::sphereCulling() const { return impl_->cullSpheres; }
SphereDrawing GeometryPass::sphereDrawing() const { return impl_->sphereDrawing; }
void GeometryPass::setCylinderDrawing(CylinderDrawing drawing) { impl_->cylinderDrawing = drawing; }
CylinderDrawing GeometryPass::cylinderDrawing() const { return impl_->cylinderDrawing; }

void GeometryPass::upload(const GeometryList& list) {
  Impl& m = *impl_;
  m.split(kCylinders, list.cylinders, m.transparentCylinders, m.opaqueCylinders);
  m.split(kSpheres, list.spheres, m.transparentSpheres, m.opaqueSpheres);
  m.split(kBoxes, list.boxes, m.transparentMeshes[kBoxes], m.opaqueMeshes);
  m.split(kQuads, list.quads, m.transparentMeshes[kQuads], m.opaqueMeshes);
  m.split(kBoxEdges, list.boxEdges, m.transparentMeshes[kBoxEdges], m.opaqueMeshes);
  m.split(kGrids, list.grids, m.transparentMeshes[kGrids], m.opaqueMeshes);
  // Translucent lines are the background layer: uploaded now, drawn first in drawOpaque.
  for (Family f : {kBoxEdges, kGrids}) {
    Impl::upload(m.transparentBuffers[f], m.transparentMeshes[f].data(),
                 m.transparentMeshes[f].size() * sizeof(MeshInstance));
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  stats_ = {};
  for (std::size_t count : m.opaqueCounts) stats_.opaqueInstances += count;
  stats_.transparentInstances = m.transparentCylinders.size() + m.transparentSpheres.size();
  for (const auto& v : m.transparentMeshes) stats_.transparentInstances += v.size();
}

namespace {

// Per-view uniforms of one program; returns false when the program is unusable. Each program
// gets only the uniforms it reads (the others are compiled out, and setting them would warn):
// the pixel size for the cylinders' radius floor, uPerspective for them and the impostors, the
// inverse projection and viewport size for the cylinder impostors' screen-space quads.
bool useProgram(gl::ShaderProgram& program, Program id, const View& view, const GeometryShading& shading, bool lit,
                bool thickOnly = false) {
  if (!program.use()) return false;
  const bool pixelSized = id == kCylinderProgram || id == kCylinderMeshProgram || id == kThinCylinderProgram;
  const bool readsPerspective = pixelSized || id == kSphereProgram;
  program.setUniform("uView", view.view);
  program.setUniform("uProjection", view.projection);
  if (pixelSized) {
    const float height = float(std::max(view.viewport.w, 1));
    program.setUniform("uPixelScale", 2.0f / (std::abs(view.projection[1][1]) * height));
  }
  if (readsPerspective) program.setUniform("uPerspective", view.projection[2][3] != 0.0f ? 1 : 0);
  if (id == kCylinderProgram) {
    program.setUniform("uInverseProjection", glm::inverse(view.projection));
    program.setUniform("uViewportSize", glm::vec2(std::max(view.viewport.z, 1), std::max(view.viewport.w, 1)));
    program.setUniform("uThickOnly", thickOnly ? 1 : 0);
  }
  program.setUniform("uLit", lit ? 1 : 0);
  if (lit) {
    program.setUniform("uLightEye", glm::normalize(shading.lightDirectionEye));
    program.setUniform("uAmbient", shading.ambient);
    program.setUniform("uDiffuse", shading.diffuse);
  }
  return true;
}

void setCulling(bool cullBack) {
  if (cullBack) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
  } else {
    glDisable(GL_CULL_FACE);
  }
}

void restoreDefaults() {
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glUseProgram(0);
}

}  // namespace

void GeometryPass::drawOpaque(const View& view) {
  Impl& m = *impl_;
  stats_.drawCalls = 0;
  glViewport(view.viewport.x, view.viewport.y, view.viewport.z, view.viewport.w);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);

  // 1. Background lines (the floor grid): blended over the clear colour, no depth, so they never
  // hide an object or cut the volume's rays.
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  for (Family f : {kGrids, kBoxEdges}) {
    const std::size_t n = m.transparentMeshes[f].size();
    if (n == 0 || !useProgram(m.programs[kLineProgram], kLineProgram, view, shading_, false)) continue;
    glBindVertexArray(m.meshes[f].vertexArray());
    pointInstanceAttributes(f, m.transparentBuffers[f], 0);
    m.meshes[f].drawInstanced(int(n));
    ++stats_.drawCalls;
  }

  // 2. Opaque instances, depth written: this is the depth the volume pass composites against.
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  // Spheres first: the thin rays test depth before shading, so whatever the samples hide of them
  // costs no shading.
  stats_.culledSpheres = 0;
  stats_.cullMs = 0;
  for (Family f : {kSpheres, kBoxes, kQuads, kCylinders, kBoxEdges, kGrids}) {
    std::size_t n = m.opaqueCounts[f];
    GLuint buffer = m.opaqueBuffers[f];
    if (f == kSpheres && n > 0 && m.cullingApplies()) {
      const Impl::CullSlot& slot = m.culledFor(view, stats_);
      buffer = slot.buffer;
      n = slot.visible;
    }
    // Cylinder impostors: two programs over the same instances, the ray-cast one for the thick
    // cylinders and the thin one for the rest (each drops the other's in its vertex shader).
    const bool twoCylinderPrograms = f == kCylinders && m.cylinderImpostors();
    if (n == 0 || !useProgram(m.programFor(f), m.programIdFor(f), view, shading_, kLit[f], twoCylinderPrograms)) {
      continue;
    }
    setCulling(m.cullBackFaces(f));
    glBindVertexArray(m.meshFor(f).vertexArray());
    pointInstanceAttributes(f, buffer, 0);
    if (twoCylinderPrograms) {
      m.meshFor(f).drawInstanced(int(n));
      if (useProgram(m.programs[kThinCylinderProgram], kThinCylinderProgram, view, shading_, kLit[f])) {
        m.meshFor(f).drawInstanced(int(n));
        ++stats_.drawCalls;
      }
    } else {
      m.meshFor(f).drawInstanced(int(n));
    }
    ++stats_.drawCalls;
  }
  restoreDefaults();
}

void GeometryPass::drawTransparent(const View& view) {
  Impl& m = *impl_;
  // 1. Order: every transparent instance by its centre's distance from the eye, far first.
  const glm::vec3 eye = view.eyePosition();
  m.items.clear();
  const auto add = [&](Family f, std::size_t i, glm::vec3 centre) {
    const glm::vec3 d = centre - eye;
    m.items.push_back({glm::dot(d, d), f, std::uint32_t(i)});
  };
  for (std::size_t i = 0; i < m.transparentCylinders.size(); ++i) add(kCylinders, i, centreOf(m.transparentCylinders[i]));
  for (std::size_t i = 0; i < m.transparentSpheres.size(); ++i) add(kSpheres, i, centreOf(m.transparentSpheres[i]));
  for (Family f : {kBoxes, kQuads}) {
    for (std::size_t i = 0; i < m.transparentMeshes[f].size(); ++i) add(f, i, centreOf(m.transparentMeshes[f][i]));
  }
  if (m.items.empty()) return;
  std::stable_sort(m.items.begin(), m.items.end(),
                   [](const Impl::Item& a, const Impl::Item& b) { return a.distance2 > b.distance2; });

  // 2. Each family's instances uploaded in that order, so a run of consecutive items of one
  // family is a contiguous range of its buffer.
  std::array<std::size_t, kFamilyCount> position{};
  std::vector<std::uint32_t> slot(m.items.size());
  {
    std::vector<CylinderInstance> cylinders;
    std::vector<SphereInstance> spheres;
    std::array<std::vector<MeshInstance>, kFamilyCount> meshes;
    for (std::size_t k = 0; k < m.items.size(); ++k) {
      const Impl::Item& item = m.items[k];
      slot[k] = std::uint32_t(position[item.family]++);
      switch (item.family) {
        case kCylinders: cylinders.push_back(m.transparentCylinders[item.index]); break;
        case kSpheres: spheres.push_back(m.transparentSpheres[item.index]); break;
        default: meshes[item.family].push_back(m.transparentMeshes[item.family][item.index]); break;
      }
    }
    Impl::upload(m.transparentBuffers[kCylinders], cylinders.data(), cylinders.size() * sizeof(CylinderInstance));
    Impl::upload(m.transparentBuffers[kSpheres], spheres.data(), spheres.size() * sizeof(SphereInstance));
    for (Family f : {kBoxes, kQuads}) {
      Impl::upload(m.transparentBuffers[f], meshes[f].data(), meshes[f].size() * sizeof(MeshInstance));
    }
  }

  // 3. Draw the runs: blended, depth tested against the opaque pass, not written (the grey box
  // must not hide the rays inside it, nor the screen the rays behind it).
  glViewport(view.viewport.x, view.viewport.y, view.viewport.z, view.viewport.w);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  for (std::size_t k = 0; k < m.items.size();) {
    const Family f = m.items[k].family;
    std::size_t end = k + 1;
    while (end < m.items.size() && m.items[end].family == f) ++end;
    if (useProgram(m.programFor(f), m.programIdFor(f), view, shading_, kLit[f])) {
      glBindVertexArray(m.meshFor(f).vertexArray());
      pointInstanceAttributes(f, m.transparentBuffers[f], slot[k]);
      const int count = int(end - k);
      if (f == kBoxes) {
        // A box seen through itself: its far faces first, then its near ones.
        glEnable(GL_CULL_FACE);
        glCullFace(GL_FRONT);
        m.meshes[f].drawInstanced(count);
        glCullFace(GL_BACK);
        m.meshes[f].drawInstanced(count);
        stats_.drawCalls += 2;
      } else {
        setCulling(m.cullBackFaces(f));
        m.meshFor(f).drawInstanced(count);
        ++stats_.drawCalls;
      }
    }
    k = end;
  }
  restoreDefaults();
}

void GeometryPass::draw(const GeometryList& list, const View& view) {
  upload(list);
  drawOpaque(view);
  drawTransparent(view);
}

}  // namespace vvrt::engine
