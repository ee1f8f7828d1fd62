#ifndef BUBBLES_SHADERS_LAYOUT_GRID_H
#define BUBBLES_SHADERS_LAYOUT_GRID_H
/// Host/device layout of the grid kernels (included by shaders/layout.h; same rules).
#ifdef __cplusplus
namespace bubbles::gpu {
#endif

#ifdef __cplusplus
}  // namespace bubbles::gpu
#endif
#endif
