#include "render/preview/osmesa_context.h"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <cstring>
#include <stdexcept>

namespace bubbles::render {

namespace {
OSMesaContext handle(void* p) { return static_cast<OSMesaContext>(p); }
}  // namespace

OsmesaContext::OsmesaContext() {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  context_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!context_)
    throw std::runtime_error("OSMesa: cannot create an RGBA, 24-bit depth, GL 3.3 compatibility context");
}

OsmesaContext::~OsmesaContext() { OSMesaDestroyContext(handle(context_)); }

void OsmesaContext::make_current(int width, int height) {
  if (width < 1 || height < 1) throw std::runtime_error("OSMesa: framebuffer size must be positive");
  if (width != width_ || height != height_) {
    buffer_.assign(std::size_t(width) * std::size_t(height) * 4, 0);
    width_ = width;
    height_ = height;
  }
  if (!OSMesaMakeCurrent(handle(context_), buffer_.data(), GL_UNSIGNED_BYTE, width, height))
    throw std::runtime_error("OSMesa: cannot make the context current on a " + std::to_string(width) + "x" +
                             std::to_string(height) + " buffer");
  if (description_.empty()) {
    const auto str = [](GLenum e) {
      const GLubyte* s = glGetString(e);
      return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    description_ = "OSMesa: " + str(GL_RENDERER) + ", GL " + str(GL_VERSION);
  }
}

std::vector<uint8_t> OsmesaContext::read_rgba() {
  glFinish();
  // OSMesa keeps row 0 at the bottom (OSMESA_Y_UP): flip to image order.
  std::vector<uint8_t> out(buffer_.size());
  const std::size_t row = std::size_t(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(out.data() + std::size_t(y) * row, buffer_.data() + std::size_t(height_ - 1 - y) * row, row);
  return out;
}

std::string OsmesaContext::describe() const { return description_.empty() ? "OSMesa" : description_; }

}  // namespace bubbles::render
