#version 450
// The viscosity operator applied to the float CG direction (grid_visc_apply.glsl).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#define VISC_T float
#include "grid/grid_visc_apply.glsl"
