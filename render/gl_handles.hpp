#pragma once
// RAII for GL object names: each owns one name and deletes it when destroyed or reset, so no path
// (early return, failed setup) leaks one. The context must be current when they die (FrameRenderer
// makes it current before its members go). Include after the GL headers.
#include <utility>

namespace softik::render {

// One name of a kind deleted by Delete(1, &name) (buffers, vertex arrays, framebuffers,
// renderbuffers).
template <void (*Delete)(GLsizei, const GLuint*)>
class GlName {
 public:
  GlName() = default;
  explicit GlName(GLuint id) : id_(id) {}
  GlName(GlName&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  GlName& operator=(GlName&& o) noexcept {
    if (this != &o) reset(std::exchange(o.id_, 0));
    return *this;
  }
  GlName(const GlName&) = delete;
  GlName& operator=(const GlName&) = delete;
  ~GlName() { reset(); }
  GLuint get() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset(GLuint id = 0) {
    if (id_) Delete(1, &id_);
    id_ = id;
  }

 private:
  GLuint id_ = 0;
};

// A program (deleted by glDeleteProgram).
class GlProgram {
 public:
  GlProgram() = default;
  explicit GlProgram(GLuint id) : id_(id) {}
  GlProgram(GlProgram&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  GlProgram& operator=(GlProgram&& o) noexcept {
    if (this != &o) {
      if (id_) glDeleteProgram(id_);
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;
  ~GlProgram() {
    if (id_) glDeleteProgram(id_);
  }
  GLuint get() const { return id_; }

 private:
  GLuint id_ = 0;
};

inline GLuint gen_buffer() {
  GLuint id = 0;
  glGenBuffers(1, &id);
  return id;
}
inline GLuint gen_vertex_array() {
  GLuint id = 0;
  glGenVertexArrays(1, &id);
  return id;
}
inline GLuint gen_framebuffer() {
  GLuint id = 0;
  glGenFramebuffers(1, &id);
  return id;
}
inline GLuint gen_renderbuffer() {
  GLuint id = 0;
  glGenRenderbuffers(1, &id);
  return id;
}

using GlBuffer = GlName<glDeleteBuffers>;
using GlVertexArray = GlName<glDeleteVertexArrays>;
using GlFramebuffer = GlName<glDeleteFramebuffers>;
using GlRenderbuffer = GlName<glDeleteRenderbuffers>;

}  // namespace softik::render
