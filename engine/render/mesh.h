// Unit primitives for the teaching scene's geometry, on the CPU (MeshData, testable without GL)
// and as GL buffers (Mesh: a vertex array with positions at attribute 0 and normals at 1 and an
// index buffer). Instance attributes (2 and up) are the geometry pass's business: it points them
// at its own instance buffers on this mesh's vertex array. GL 3.3 calls only.
//
// Conventions: counter-clockwise front faces, outward normals, every shape centred or anchored
// so that one affine (or, for lines, projective) transform places it:
//   cylinder  along +Z from z = 0 to z = 1, radius 1, with end caps
//   sphere    radius 1 at the origin (UV sphere)
//   quad      [−1, 1]² in the XY plane, facing +Z (also the sphere impostors' billboard)
//   box       [−1, 1]³, 24 vertices so each face has its own normal
//   box edges [−1, 1]³, the 12 edges as lines (an inverse view-projection makes it a frustum)
//   grid      [−1, 1]² in the XZ plane (y = 0), `cells` cells each way, as lines
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/engine/gl/gl_handle.h"

namespace vvrt::engine {

enum class MeshTopology { Triangles, Lines };

struct MeshData {
  MeshTopology topology = MeshTopology::Triangles;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // one per position (lines: zero)
  std::vector<std::uint32_t> indices;
};

MeshData makeCylinderMesh(int segments = 16);
MeshData makeSphereMesh(int slices = 12, int stacks = 8);
MeshData makeQuadMesh();
MeshData makeBoxMesh();
MeshData makeBoxEdgesMesh();
MeshData makeGridMesh(int cells = 40);

// A MeshData uploaded once: vertex array + vertex buffer (interleaved position, normal) + index
// buffer. Needs a current context; destroy it before its context.
class Mesh {
 public:
  Mesh() = default;
  explicit Mesh(const MeshData& data);

  // Draws `instances` instances with this mesh's vertex array bound (it stays bound, so the
  // caller may have re-pointed instance attributes on it just before).
  void drawInstanced(int instances) const;

  unsigned int vertexArray() const { return vertexArray_.get(); }

 private:
  gl::BufferHandle vertexBuffer_;
  gl::BufferHandle indexBuffer_;
  gl::VertexArrayHandle vertexArray_;  // last, so it goes before the buffers it points at
  int indexCount_ = 0;
  MeshTopology topology_ = MeshTopology::Triangles;
};

}  // namespace vvrt::engine
