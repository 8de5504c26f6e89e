// geometry_impostor_common.vert — what the two cylinder impostor vertex stages share
// (geometry_cylinder_impostor.vert, geometry_thin_cylinder.vert come after it).
//
// Cylinder impostors. The mesh (geometry_cylinder_mesh.vert) is 32 long thin triangles per ray,
// and llvmpipe pays for each of them along the whole ray's length (a 1-pixel-wide facet still
// walks every 4×4 block it crosses), so a 48×48 screen spent 20M fragment invocations on 4k rays. The impostor is one
// screen-aligned quad that bounds the ray's projection; the fragment shader intersects the eye
// ray with the true surface (side and flat caps) and writes that hit's depth and normal.
//
// The shape is the mesh's: the radius at each end is max(radius, minPixels · world size of a
// pixel there) and varies linearly between the ends (a cone frustum when the pixel floor is in
// force). The fragment shader takes the radius at the eye ray's closest approach to the axis and
// intersects the cylinder of that radius, which differs from the frustum by far less than a
// pixel (rays are thin, their ends' radii close).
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
