#pragma once
/// HeadlessGl over Mesa's off-screen renderer (OSMesa, software llvmpipe): a compatibility
/// profile GL 3.3+ context drawing into a CPU buffer. Only osmesa_context.cpp includes
/// GL/osmesa.h.
#include "render/preview/headless_gl.h"

namespace bubbles::render {

class OsmesaContext final : public HeadlessGl {
 public:
  /// Creates the context (RGBA, 24-bit depth, no stencil/accum, compat profile 3.3).
  /// Throws std::runtime_error if OSMesa cannot create one.
  OsmesaContext();
  ~OsmesaContext() override;
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void make_current(int width, int height) override;
  std::vector<uint8_t> read_rgba() override;
  std::string describe() const override;

 private:
  void* context_ = nullptr;       ///< OSMesaContext (opaque here)
  std::vector<uint8_t> buffer_;   ///< the colour buffer OSMesa draws into, rows bottom-up
  int width_ = 0, height_ = 0;    ///< pixels
  std::string description_;
};

}  // namespace bubbles::render
