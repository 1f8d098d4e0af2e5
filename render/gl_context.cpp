// OSMesa context (the only file that knows the GL context comes from OSMesa).
#include "render/gl_context.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <GL/osmesa.h>

#include <malloc.h>

#include <cstdlib>
#include <mutex>
#include <vector>

namespace softik::render {

struct GlContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> dummy = std::vector<unsigned char>(16 * 16 * 4);
  ~Impl() {
    if (ctx) OSMesaDestroyContext(ctx);
  }
};

Result<std::unique_ptr<GlContext>> GlContext::create() {
  // Pin llvmpipe's thread count once per process, before the first context reads it.
  static std::once_flag pin_threads;
  std::call_once(pin_threads, [] {
    setenv("LP_NUM_THREADS", "2", /*overwrite=*/0);
    // llvmpipe allocates and frees megabytes per frame (binned scene data, vertex shader
    // outputs). With glibc's defaults the freed top of the heap is returned to the kernel after
    // every frame and faulted back in (zeroed) by the next one: 13-18% of a heavy frame was
    // exc_page_fault from JIT code. Keep freed memory (and serve blocks up to 32 MB, frame
    // images included, from the heap) instead.
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
  });

  // A core-profile context: 4.5 first, then 3.3.
  std::unique_ptr<GlContext> out(new GlContext());
  out->impl_ = std::make_unique<Impl>();
  for (int minor_major : {45, 33}) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           minor_major / 10,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           minor_major % 10,
                           0};
    out->impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (out->impl_->ctx) break;
  }
  if (!out->impl_->ctx)
    return runtime_error(
        "cannot create an OpenGL 3.3 core context with OSMesa (is libosmesa6 "
        "installed and is Mesa's llvmpipe available?)");
  if (Status s = out->make_current(); !s.ok()) return s.error();

  // What we got.
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  out->description_ = std::string(renderer ? renderer : "?") + ", " + (version ? version : "?");
  glGetIntegerv(GL_MAX_SAMPLES, &out->max_samples_);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &out->max_size_);
  if (Status s = check_gl_errors("context creation"); !s.ok()) return s.error();
  return out;
}

GlContext::~GlContext() = default;

Status GlContext::make_current() {
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->dummy.data(), GL_UNSIGNED_BYTE, 16, 16))
    return runtime_error("OSMesaMakeCurrent failed");
  return Status::success();
}

Status check_gl_errors(const char* where) {
  GLenum first = GL_NO_ERROR;
  for (int i = 0; i < 16; ++i) {
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR) break;
    if (first == GL_NO_ERROR) first = e;
  }
  if (first == GL_NO_ERROR) return Status::success();
  const char* name = "GL error";
  switch (first) {
    case GL_INVALID_ENUM:
      name = "GL_INVALID_ENUM";
      break;
    case GL_INVALID_VALUE:
      name = "GL_INVALID_VALUE";
      break;
    case GL_INVALID_OPERATION:
      name = "GL_INVALID_OPERATION";
      break;
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      name = "GL_INVALID_FRAMEBUFFER_OPERATION";
      break;
    case GL_OUT_OF_MEMORY:
      name = "GL_OUT_OF_MEMORY";
      break;
    default:
      break;
  }
  return runtime_error(std::string("OpenGL error ") + name + " during " + where);
}

}  // namespace softik::render
