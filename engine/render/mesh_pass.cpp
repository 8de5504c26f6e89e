#include "vvrt/engine/render/mesh_pass.h"

#include <glad/gl.h>

#include <glm/gtc/type_ptr.hpp>

#include "vvrt/engine/gl/gl_check.h"

namespace vvrt::embedded {
extern const std::string_view surfaceShading;
extern const std::string_view meshSurfaceVertex;
extern const std::string_view meshSurfaceFragment;
}  // namespace vvrt::embedded

namespace vvrt::engine {

namespace {
GLint glWrap(TextureWrap w) {
  switch (w) {
    case TextureWrap::ClampToEdge: return GL_CLAMP_TO_EDGE;
    case TextureWrap::MirroredRepeat: return GL_MIRRORED_REPEAT;
    case TextureWrap::Repeat: break;
  }
  return GL_REPEAT;
}
}  // namespace

MeshPass::MeshPass() {
  const std::string version = "#version 330 core";
  program_.build(gl::ShaderStageSource{version, {std::string(embedded::meshSurfaceVertex)}},
                 gl::ShaderStageSource{
                     version, {std::string(embedded::surfaceShading), std::string(embedded::meshSurfaceFragment)}});
}

MeshPass::~MeshPass() = default;

void MeshPass::upload(const std::vector<MeshAsset>& meshes) {
  scene_ = Set();
  triangles_ = 0;
  for (const MeshAsset& mesh : meshes) {
    uploadInto(mesh, scene_);
    triangles_ += mesh.triangleCount();
  }
}

int MeshPass::addProp(const MeshAsset& asset) {
  props_.emplace_back();
  uploadInto(asset, props_.back());
  return int(props_.size()) - 1;
}

void MeshPass::clearProps() {
  props_.clear();
  instances_.clear();
}

void MeshPass::uploadInto(const MeshAsset& mesh, Set& set) {
  const int textureBase = int(set.textures.size());
  for (const MeshTexture& t : mesh.textures) {
    unsigned int tex = 0;
    glGenTextures(1, &tex);
    set.textures.emplace_back(tex);
    if (t.rgba.empty()) continue;
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // Row 0 first: glTF's v = 0 is the image's first row, and so is GL's t = 0. Level 0 only,
    // bilinear, values as stored (RGBA8, not sRGB: §10).
    VVRT_GL_CHECK(
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, t.width, t.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, t.rgba.data()));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, glWrap(t.wrapS));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, glWrap(t.wrapT));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  for (const MeshPart& p : mesh.parts) {
    if (p.triangleCount() == 0) continue;
    // Interleaved position, normal, uv (8 floats a vertex).
    std::vector<float> data;
    data.reserve(p.positions.size() * 8);
    for (std::size_t i = 0; i < p.positions.size(); ++i) {
      const glm::vec2 uv = p.uvs.empty() ? glm::vec2(0.0f) : p.uvs[i];
      data.insert(data.end(), {p.positions[i].x, p.positions[i].y, p.positions[i].z, p.normals[i].x, p.normals[i].y,
                               p.normals[i].z, uv.x, uv.y});
    }
    Part part;
    unsigned int names[2] = {0, 0}, vao = 0;
    glGenBuffers(2, names);
    glGenVertexArrays(1, &vao);
    part.vertices.reset(names[0]);
    part.indices.reset(names[1]);
    part.vertexArray.reset(vao);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, names[0]);
    VVRT_GL_CHECK(glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW));
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, names[1]);
    VVRT_GL_CHECK(glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(p.indices.size() * sizeof(std::uint32_t)),
                               p.indices.data(), GL_STATIC_DRAW));
    const GLsizei stride = 8 * sizeof(float);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(6 * sizeof(float)));
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    part.indexCount = int(p.indices.size());
    part.baseColour = p.baseColour;
    part.texture = p.texture >= 0 && !p.uvs.empty() && !mesh.textures[std::size_t(p.texture)].rgba.empty()
                       ? textureBase + p.texture
                       : -1;
    set.parts.push_back(std::move(part));
  }
}

void MeshPass::setLighting(const RenderSettings& settings) { lighting_ = settings; }

void MeshPass::draw(const View& view) {
  if (empty() || !program_.use()) return;
  glViewport(view.viewport.x, view.viewport.y, view.viewport.z, view.viewport.w);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);  // both faces are surfaces (§10: front or back)
  program_.setUniform("uViewProjection", view.projection * view.view);
  program_.setUniform("uEye", glm::vec3(glm::inverse(view.view)[3]));
  program_.setUniform("uPointLight", lighting_.pointLight ? 1 : 0);
  program_.setUniform("uLightPosition", lighting_.pointLight.value_or(glm::vec3(0.0f)));
  program_.setUniform("uLight",
                      glm::vec4(lighting_.ambient, lighting_.diffuse, lighting_.specular, lighting_.shininess));
  program_.setUniform("uBaseTexture", 0);
  glActiveTexture(GL_TEXTURE0);
  drawSet(scene_, glm::mat4(1.0f), std::nullopt);
  for (const PropInstance& i : instances_) {
    if (i.prop >= 0 && i.prop < int(props_.size())) drawSet(props_[std::size_t(i.prop)], i.model, i.colour);
  }
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
}

void MeshPass::drawSet(const Set& set, const glm::mat4& model, const std::optional<glm::vec4>& colour) {
  // The model moves the file's vertices (identity for the scene's, placed on the CPU already);
  // normals go by its inverse transpose, as placeMesh moves them.
  program_.setUniform("uModel", model);
  program_.setUniform("uNormalMatrix", glm::transpose(glm::inverse(glm::mat3(model))));
  for (const Part& p : set.parts) {
    const bool textured = p.texture >= 0 && !colour;
    program_.setUniform("uBaseColour", colour.value_or(p.baseColour));
    program_.setUniform("uHasTexture", textured ? 1 : 0);
    glBindTexture(GL_TEXTURE_2D, textured ? set.textures[std::size_t(p.texture)].get() : 0);
    glBindVertexArray(p.vertexArray.get());
    glDrawElements(GL_TRIANGLES, p.indexCount, GL_UNSIGNED_INT, nullptr);
  }
}

}  // namespace vvrt::engine
