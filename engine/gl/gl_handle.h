// One owned GL object name (a buffer, texture, framebuffer, vertex array or program): moved,
// never copied, deleted once when its owner goes, so the wrappers around GL objects need no
// hand-written move constructors, move assignments or release functions (the rule of zero).
// Name 0 is "none", as in GL. The deleters are defined in gl_handle.cpp, so this header needs no
// GL loader and the calls stay inside the engine. Destroy a handle before its context.
#pragma once

#include <utility>

namespace vvrt::gl {

void deleteBuffer(unsigned int name);
void deleteTexture(unsigned int name);
void deleteFramebuffer(unsigned int name);
void deleteVertexArray(unsigned int name);
void deleteProgram(unsigned int name);

template <void (*Delete)(unsigned int)>
class GlHandle {
 public:
  GlHandle() = default;
  explicit GlHandle(unsigned int name) : name_(name) {}
  ~GlHandle() { reset(); }
  GlHandle(GlHandle&& other) noexcept : name_(std::exchange(other.name_, 0u)) {}
  GlHandle& operator=(GlHandle&& other) noexcept {
    if (this != &other) reset(std::exchange(other.name_, 0u));
    return *this;
  }
  GlHandle(const GlHandle&) = delete;
  GlHandle& operator=(const GlHandle&) = delete;

  // Deletes the name held (if any) and takes `name` instead.
  void reset(unsigned int name = 0) {
    if (name_ != 0) Delete(name_);
    name_ = name;
  }
  unsigned int get() const { return name_; }
  explicit operator bool() const { return name_ != 0; }

 private:
  unsigned int name_ = 0;
};

using BufferHandle = GlHandle<deleteBuffer>;
using TextureHandle = GlHandle<deleteTexture>;
using FramebufferHandle = GlHandle<deleteFramebuffer>;
using VertexArrayHandle = GlHandle<deleteVertexArray>;
using ProgramHandle = GlHandle<deleteProgram>;

// New names (glGen*), each in its own handle.
BufferHandle makeBuffer();
TextureHandle makeTexture();
FramebufferHandle makeFramebuffer();
VertexArrayHandle makeVertexArray();

}  // namespace vvrt::gl
