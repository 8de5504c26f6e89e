// One triangle covering the viewport (no vertex buffer: positions from gl_VertexID).
out vec2 screenUv;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  screenUv = p;
  gl_Position = vec4(p * 2.0f - 1.0f, 0.0f, 1.0f);
}
