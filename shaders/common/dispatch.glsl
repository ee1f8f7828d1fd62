// The flat indices of 1-D kernels dispatched as 2-D grids of BUBBLES_LOCAL_1D-thread
// workgroups (more than 65535 groups; sim/vulkan/scan.h dispatch_1d / groups_2d).
#ifndef BUBBLES_SHADERS_DISPATCH_GLSL
#define BUBBLES_SHADERS_DISPATCH_GLSL

/// Element index of this thread in a 1-D kernel dispatched as (gx, gy) workgroups.
uint dispatch_thread_index() { return (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * BUBBLES_LOCAL_1D + gl_LocalInvocationID.x; }
/// Workgroup index of this group in a 1-D kernel dispatched as (gx, gy) workgroups.
uint dispatch_group_index() { return gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x; }

#endif
