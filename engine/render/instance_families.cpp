// The instance families' vertex formats (instance_families.h).
#include "vvrt/engine/render/instance_families.h"

#include <glad/gl.h>

namespace vvrt::engine::geometry {

void pointInstanceAttributes(Family family, unsigned int buffer, std::size_t first) {
  const GLsizei stride = GLsizei(kStride[std::size_t(family)]);
  const std::size_t base = first * kStride[std::size_t(family)];
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  const auto attribute = [&](GLuint location, std::size_t bytes) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(base + bytes));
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
    default:  // boxes, quads, box edges, grids: a mat4 and a colour
      for (GLuint column = 0; column < 4; ++column) {
        attribute(2 + column, offsetof(MeshInstance, transform) + column * sizeof(glm::vec4));
      }
      attribute(6, offsetof(MeshInstance, colour));
      break;
  }
}

}  // namespace vvrt::engine::geometry
