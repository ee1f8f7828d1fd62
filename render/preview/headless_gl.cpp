#include "render/preview/headless_gl.h"

#include "render/preview/osmesa_context.h"

namespace bubbles::render {

// The one dispatch point for the headless GL backend (STYLE 7).
std::unique_ptr<HeadlessGl> make_headless_gl() { return std::make_unique<OsmesaContext>(); }

}  // namespace bubbles::render
