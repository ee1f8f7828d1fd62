#ifndef BUBBLES_SHADERS_LAYOUT_H
#define BUBBLES_SHADERS_LAYOUT_H
/// The one layout header shared by the compute shaders (GLSL) and the C++ that drives them
/// (STYLE: one definition of every struct, binding and constant that crosses the host/device
/// boundary). Included by every .comp file and by sim/vulkan/ and the kernel wrappers.
///
/// Rules that keep GLSL's std430 layout and C++'s layout identical:
///   - push-constant and storage structs hold only 4-byte scalars (int, uint, float),
///     arrays of them and structs of them: std430 then packs them exactly as C++ does (no vec3 padding);
///   - every struct has a BUBBLES_*_BYTES constant (the assert macros take no trailing
///     semicolon: GLSL refuses an empty declaration); C++ static_asserts sizeof against it,
///     and tests/vulkan's layout probe reads every field back from a shader;
///   - storage buffers bind at 0..N-1 in the order the kernel's wrapper passes them
///     (BUBBLES_BUFFER below), one descriptor set, so the host needs only the count.
///
/// Family headers (one per kernel family, each owned by that family) are included at the end.

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
namespace bubbles::gpu {
using uint = std::uint32_t;
#define BUBBLES_GPU_ASSERT_SIZE(T, bytes) static_assert(sizeof(T) == (bytes), #T " size differs from its GLSL layout");
#define BUBBLES_GPU_ASSERT_OFFSET(T, field, bytes) \
  static_assert(offsetof(T, field) == (bytes), #T "::" #field " offset differs from its GLSL layout");
#else
#define BUBBLES_GPU_ASSERT_SIZE(T, bytes)
#define BUBBLES_GPU_ASSERT_OFFSET(T, field, bytes)
/// Storage buffer `name` of element type `Type` at binding `b` (read-write / read-only).
#define BUBBLES_BUFFER(b, Type, name) layout(std430, binding = b) buffer Buffer##b { Type name[]; }
#define BUBBLES_BUFFER_RO(b, Type, name) layout(std430, binding = b) readonly buffer Buffer##b { Type name[]; }
#define BUBBLES_BUFFER_WO(b, Type, name) layout(std430, binding = b) writeonly buffer Buffer##b { Type name[]; }
#endif

/// Threads per workgroup of 1-D kernels (elementwise, particles, reductions).
#define BUBBLES_LOCAL_1D 256
/// Workgroup shape of 3-D grid kernels (x fastest, matching Array3's layout).
#define BUBBLES_LOCAL_3D_X 8
#define BUBBLES_LOCAL_3D_Y 8
#define BUBBLES_LOCAL_3D_Z 4
/// Elements one workgroup of a two-pass reduction sums (a multiple of BUBBLES_LOCAL_1D).
#define BUBBLES_REDUCE_CHUNK 4096
/// Most storage buffers one kernel binds (descriptor set 0, bindings 0..N-1).
#define BUBBLES_MAX_BUFFERS 16
/// Push-constant bytes every kernel may use (the Vulkan minimum guarantee).
#define BUBBLES_MAX_PUSH_BYTES 128

/// A cell grid as shaders see it: res cells per axis, cell size dx (m), world origin
/// of cell (0,0,0)'s lower corner (m). Cell centre (i,j,k) = origin + (i+0.5, j+0.5, k+0.5) dx.
/// Same meaning as GridDesc (sim/grid/mac_grid.h).
struct GpuGrid {
  int nx, ny, nz;
  float dx;
  float ox, oy, oz;
  int pad0;
};
#define BUBBLES_GPU_GRID_BYTES 32
BUBBLES_GPU_ASSERT_SIZE(GpuGrid, BUBBLES_GPU_GRID_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuGrid, dx, 12)
BUBBLES_GPU_ASSERT_OFFSET(GpuGrid, oz, 24)

/// Domain walls for shaders, in the order -x, +x, -y, +y, -z, +z; values are WallType
/// (0 Closed, 1 Open, 2 NoSlip; sim/grid/mac_grid.h).
struct GpuWalls {
  int type[6];
};
#define BUBBLES_GPU_WALLS_BYTES 24
BUBBLES_GPU_ASSERT_SIZE(GpuWalls, BUBBLES_GPU_WALLS_BYTES)
#define BUBBLES_WALL_CLOSED 0
#define BUBBLES_WALL_OPEN 1
#define BUBBLES_WALL_NOSLIP 2

/// Elementwise kernels over n elements (the CG vector operations): y = a x + b y etc.
struct GpuVectorOp {
  uint n;      ///< element count
  float a, b;  ///< scalars of the operation
  uint pad0;
};
#define BUBBLES_GPU_VECTOR_OP_BYTES 16
BUBBLES_GPU_ASSERT_SIZE(GpuVectorOp, BUBBLES_GPU_VECTOR_OP_BYTES)

/// The exclusive prefix scan (sim/vulkan/scan.h, shaders/common/scan_*.comp): n elements.
/// Each thread scans BUBBLES_SCAN_PER_THREAD consecutive elements, so one workgroup of
/// BUBBLES_LOCAL_1D threads scans BUBBLES_SCAN_BLOCK.
struct GpuScanOp {
  uint n;
  uint pad0, pad1, pad2;
};
#define BUBBLES_GPU_SCAN_OP_BYTES 16
BUBBLES_GPU_ASSERT_SIZE(GpuScanOp, BUBBLES_GPU_SCAN_OP_BYTES)
#define BUBBLES_SCAN_PER_THREAD 4
#define BUBBLES_SCAN_BLOCK 1024

/// Layout probe (tests/vulkan): a struct with a nested GpuGrid, read back field by field.
struct GpuLayoutProbe {
  GpuGrid grid;
  uint u;
  int i;
  float f;
  uint pad0;
};
#define BUBBLES_GPU_LAYOUT_PROBE_BYTES 48
BUBBLES_GPU_ASSERT_SIZE(GpuLayoutProbe, BUBBLES_GPU_LAYOUT_PROBE_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuLayoutProbe, u, 32)
BUBBLES_GPU_ASSERT_OFFSET(GpuLayoutProbe, f, 40)

#ifdef __cplusplus
}  // namespace bubbles::gpu
#endif

#include "layout/grid.h"
#include "layout/pressure.h"
#include "layout/levelset.h"
#include "layout/sph.h"
#include "layout/sph_bubble.h"
#include "layout/viscosity.h"

#endif
