#ifndef BUBBLES_SHADERS_LAYOUT_SPH_H
#define BUBBLES_SHADERS_LAYOUT_SPH_H
/// Host/device layout of the sph kernels (included by shaders/layout.h; same rules).
#ifdef __cplusplus
namespace bubbles::gpu {
#endif

#ifdef __cplusplus
}  // namespace bubbles::gpu
#endif
#endif
