// geometry_line.vert — box edges and grids as lines (after geometry_common.vert).
//
// Lines may be placed projectively (a frustum is the cube's edges under an inverse
// view-projection): clip = P·V·(M·p) with no divide in between, which is the same projective
// point and keeps straight lines straight.
layout(location = 2) in mat4 iTransform;
layout(location = 6) in vec4 iColour;
void main() {
  vNormalEye = vec3(0.0, 0.0, 1.0);
  vColour = iColour;
  gl_Position = uProjection * (uView * (iTransform * vec4(aPosition, 1.0)));
}
