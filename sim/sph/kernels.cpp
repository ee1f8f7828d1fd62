// The kernels are inline in kernels.h (they sit in the innermost loops). This unit keeps
// the header self-contained: it must compile on its own.
#include "sim/sph/kernels.h"

namespace bubbles {
static_assert(sizeof(Vec3f) == 3 * sizeof(float), "Vec3f maps onto GLSL vec3 storage");
}  // namespace bubbles
