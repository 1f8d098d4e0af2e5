#pragma once
// The one place that creates an OpenGL context: off-screen OSMesa (llvmpipe) today. An
// EGL-surfaceless sibling would implement the same class (OSMesa was removed from Mesa 25.1).
// All drawing goes to framebuffer objects, so the context's own surface is a tiny dummy.
#include <memory>
#include <string>

#include "core/status.hpp"

namespace softik::render {

class GlContext {
 public:
  // Creates a GL >= 3.3 core context and makes it current on the calling thread. Before creating
  // it, pins llvmpipe's rasteriser thread count (LP_NUM_THREADS, default "2" unless the user set
  // it) so frames are reproducible. Runtime error (exit code 3) when no context can be made.
  static Result<std::unique_ptr<GlContext>> create();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on the calling thread (it may only be current on one thread).
  Status make_current();
  // "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6".
  const std::string& description() const { return description_; }
  // Largest MSAA sample count of a renderbuffer (GL_MAX_SAMPLES).
  int max_samples() const { return max_samples_; }
  // Largest renderbuffer edge in pixels (GL_MAX_RENDERBUFFER_SIZE).
  int max_size() const { return max_size_; }

 private:
  GlContext() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string description_;
  int max_samples_ = 1;
  int max_size_ = 0;
};

// Returns the first pending GL error as text ("GL_INVALID_OPERATION") after `where`, or success;
// drains the error queue. Called once per frame.
Status check_gl_errors(const char* where);

}  // namespace softik::render
