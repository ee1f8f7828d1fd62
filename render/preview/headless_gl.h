#pragma once
/// A headless OpenGL context (issue 7, "Preview"): the one thing the preview knows about
/// how GL is provided. OSMesa is the implementation today (osmesa_context.h); an EGL
/// surfaceless context could replace it behind the same interface. The context gives a
/// legacy/compatibility profile of at least GL 3.3 with an RGBA8 colour buffer and a
/// 24-bit depth buffer; GL calls go straight to the GL API once make_current returned.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace bubbles::render {

class HeadlessGl {
 public:
  virtual ~HeadlessGl() = default;
  /// Makes the context current on this thread, drawing into a width x height (pixels)
  /// RGBA8 + 24-bit depth framebuffer (reallocated when the size changes; contents are
  /// undefined until cleared). Throws std::runtime_error if the context cannot do so.
  virtual void make_current(int width, int height) = 0;
  /// The framebuffer after drawing (waits for GL to finish): RGBA8, width*height*4 bytes,
  /// row 0 at the TOP (image order, as render/image writes PNGs).
  virtual std::vector<uint8_t> read_rgba() = 0;
  /// What draws ("OSMesa: llvmpipe (LLVM 15.0.6, 256 bits), GL 4.5 ..."), for logs.
  virtual std::string describe() const = 0;
};

/// The headless context of this build (OSMesa). Throws std::runtime_error naming the
/// reason when none can be created.
std::unique_ptr<HeadlessGl> make_headless_gl();

}  // namespace bubbles::render
