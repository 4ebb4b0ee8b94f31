#include "sim/offscreen_gl_context.hpp"

#include <GL/osmesa.h>

#include <cstdlib>
#include <stdexcept>

namespace frogger {

OffscreenGlContext::OffscreenGlContext(int width, int height) {
  // RGBA colour, 24-bit depth, 8-bit stencil, no accumulation buffer.
  OSMesaContext context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (context == nullptr) throw std::runtime_error("render: OSMesa could not create an OpenGL context");
  buffer_ = static_cast<unsigned char*>(std::calloc(static_cast<size_t>(width) * static_cast<size_t>(height), 4));
  if (buffer_ == nullptr || !OSMesaMakeCurrent(context, buffer_, GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(context);
    std::free(buffer_);
    throw std::runtime_error("render: OSMesa could not make its OpenGL context current");
  }
  context_ = context;
}

OffscreenGlContext::~OffscreenGlContext() {
  OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
  std::free(buffer_);
}

}  // namespace frogger
