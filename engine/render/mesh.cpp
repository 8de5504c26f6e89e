// The unit primitives' vertices and indices, and their upload into GL buffers.
#include "vvrt/engine/render/mesh.h"

#include <glad/gl.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/gtc/constants.hpp>

#include "vvrt/engine/gl/gl_check.h"

namespace vvrt::engine {
namespace {

std::uint32_t u32(std::size_t i) { return static_cast<std::uint32_t>(i); }

void addVertex(MeshData& m, glm::vec3 p, glm::vec3 n) {
  m.positions.push_back(p);
  m.normals.push_back(n);
}

}  // namespace

MeshData makeCylinderMesh(int segments) {
  segments = std::max(3, segments);
  MeshData m;
  const auto ring = [&](int i) {
    const float a = glm::two_pi<float>() * float(i) / float(segments);
    return glm::vec2(std::cos(a), std::sin(a));
  };
  // Side: two rings with radial normals (smooth shading round the axis).
  for (int i = 0; i < segments; ++i) {
    const glm::vec2 c = ring(i);
    addVertex(m, glm::vec3(c, 0.0f), glm::vec3(c, 0.0f));
    addVertex(m, glm::vec3(c, 1.0f), glm::vec3(c, 0.0f));
  }
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t a0 = u32(2 * i), a1 = a0 + 1;
    const std::uint32_t b0 = u32(2 * ((i + 1) % segments)), b1 = b0 + 1;
    m.indices.insert(m.indices.end(), {a0, b0, b1, a0, b1, a1});
  }
  // Caps: a centre and a ring each, flat normals along ∓Z, so a ray seen end-on is closed (its
  // depth is right from the virtual camera's side too).
  for (int cap = 0; cap < 2; ++cap) {
    const float z = float(cap);
    const glm::vec3 n(0.0f, 0.0f, cap == 0 ? -1.0f : 1.0f);
    const std::uint32_t centre = u32(m.positions.size());
    addVertex(m, glm::vec3(0.0f, 0.0f, z), n);
    for (int i = 0; i < segments; ++i) addVertex(m, glm::vec3(ring(i), z), n);
    for (int i = 0; i < segments; ++i) {
      const std::uint32_t a = centre + 1 + u32(i), b = centre + 1 + u32((i + 1) % segments);
      if (cap == 0) {
        m.indices.insert(m.indices.end(), {centre, b, a});  // seen from −Z: counter-clockwise
      } else {
        m.indices.insert(m.indices.end(), {centre, a, b});
      }
    }
  }
  return m;
}

MeshData makeSphereMesh(int slices, int stacks) {
  slices = std::max(3, slices);
  stacks = std::max(2, stacks);
  MeshData m;
  // (stacks + 1) rings of (slices + 1) vertices, the seam duplicated; poles included as rings.
  for (int j = 0; j <= stacks; ++j) {
    const float theta = glm::pi<float>() * float(j) / float(stacks);  // from +Y down
    for (int i = 0; i <= slices; ++i) {
      const float phi = glm::two_pi<float>() * float(i) / float(slices);
      const glm::vec3 p(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
      addVertex(m, p, p);
    }
  }
  const int row = slices + 1;
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      const std::uint32_t a = u32(j * row + i), b = a + 1;
      const std::uint32_t c = u32((j + 1) * row + i), d = c + 1;
      if (j != 0) m.indices.insert(m.indices.end(), {a, c, b});  // skip the pole's slivers
      if (j != stacks - 1) m.indices.insert(m.indices.end(), {b, c, d});
    }
  }
  return m;
}

MeshData makeQuadMesh() {
  MeshData m;
  const glm::vec3 n(0.0f, 0.0f, 1.0f);
  addVertex(m, {-1.0f, -1.0f, 0.0f}, n);
  addVertex(m, {1.0f, -1.0f, 0.0f}, n);
  addVertex(m, {1.0f, 1.0f, 0.0f}, n);
  addVertex(m, {-1.0f, 1.0f, 0.0f}, n);
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

MeshData makeBoxMesh() {
  MeshData m;
  // Each face: its normal axis, two in-plane axes chosen so u × v = n (counter-clockwise).
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      glm::vec3 n(0.0f);
      n[axis] = side == 0 ? -1.0f : 1.0f;
      glm::vec3 u(0.0f), v(0.0f);
      u[(axis + 1) % 3] = 1.0f;
      v[(axis + 2) % 3] = 1.0f;
      if (side == 0) std::swap(u, v);
      const std::uint32_t base = u32(m.positions.size());
      addVertex(m, n - u - v, n);
      addVertex(m, n + u - v, n);
      addVertex(m, n + u + v, n);
      addVertex(m, n - u + v, n);
      m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  }
  return m;
}

MeshData makeBoxEdgesMesh() {
  MeshData m;
  m.topology = MeshTopology::Lines;
  for (int i = 0; i < 8; ++i) {
    addVertex(m, glm::vec3(i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f), glm::vec3(0.0f));
  }
  // Corners differing in one bit are joined: 4 edges along each of x (bit 1), y (2), z (4).
  for (std::uint32_t i = 0; i < 8; ++i) {
    for (std::uint32_t bit : {1u, 2u, 4u}) {
      if ((i & bit) == 0) m.indices.insert(m.indices.end(), {i, i | bit});
    }
  }
  return m;
}

MeshData makeGridMesh(int cells) {
  cells = std::max(1, cells);
  MeshData m;
  m.topology = MeshTopology::Lines;
  for (int i = 0; i <= cells; ++i) {
    const float s = -1.0f + 2.0f * float(i) / float(cells);
    const std::uint32_t base = u32(m.positions.size());
    addVertex(m, {s, 0.0f, -1.0f}, glm::vec3(0.0f));
    addVertex(m, {s, 0.0f, 1.0f}, glm::vec3(0.0f));
    addVertex(m, {-1.0f, 0.0f, s}, glm::vec3(0.0f));
    addVertex(m, {1.0f, 0.0f, s}, glm::vec3(0.0f));
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base + 3});
  }
  return m;
}

// ---- GL ---------------------------------------------------------------------------------------

Mesh::Mesh(const MeshData& data) : topology_(data.topology) {
  std::vector<float> interleaved;
  interleaved.reserve(data.positions.size() * 6);
  for (std::size_t i = 0; i < data.positions.size(); ++i) {
    const glm::vec3 n = i < data.normals.size() ? data.normals[i] : glm::vec3(0.0f);
    interleaved.insert(interleaved.end(),
                       {data.positions[i].x, data.positions[i].y, data.positions[i].z, n.x, n.y, n.z});
  }
  vertexArray_ = gl::makeVertexArray();
  vertexBuffer_ = gl::makeBuffer();
  indexBuffer_ = gl::makeBuffer();
  glBindVertexArray(vertexArray_.get());
  glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer_.get());
  VVRT_GL_CHECK(glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(interleaved.size() * sizeof(float)), interleaved.data(),
                             GL_STATIC_DRAW));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<const void*>(3 * sizeof(float)));
  // The element buffer binding is vertex-array state: it stays with this mesh.
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indexBuffer_.get());
  VVRT_GL_CHECK(glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(data.indices.size() * sizeof(std::uint32_t)),
                             data.indices.data(), GL_STATIC_DRAW));
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  indexCount_ = int(data.indices.size());
}

void Mesh::drawInstanced(int instances) const {
  if (!vertexArray_ || instances <= 0 || indexCount_ == 0) return;
  glBindVertexArray(vertexArray_.get());
  VVRT_GL_CHECK(glDrawElementsInstanced(topology_ == MeshTopology::Lines ? GL_LINES : GL_TRIANGLES, indexCount_,
                                        GL_UNSIGNED_INT, nullptr, instances));
}

}  // namespace vvrt::engine
