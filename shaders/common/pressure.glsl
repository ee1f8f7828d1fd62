// Helpers of the pressure kernels (shaders/pressure/): padded cell indices (PaddedLayout
// in sim/grid/multigrid.h, one ghost layer per side, x fastest) and the ghost-fluid
// weights of pressure_projection.h.
#ifndef BUBBLES_PRESSURE_GLSL
#define BUBBLES_PRESSURE_GLSL

/// Element index of padded cell (i,j,k), -1 <= i <= nx (PaddedLayout::index).
uint padded_index(int i, int j, int k, int nx, int ny) {
  return uint(i + 1) + uint(nx + 2) * (uint(j + 1) + uint(ny + 2) * uint(k + 1));
}
/// Strides of j and k in a padded array of interior size nx x ny.
uint padded_sy(int nx) { return uint(nx + 2); }
uint padded_sz(int nx, int ny) { return uint(nx + 2) * uint(ny + 2); }

/// kGhostFluidThetaMin and kOpenWallTheta (pressure_projection.h).
const float kThetaMin = 1e-3;
const float kOpenTheta = 0.5;

/// ghost_fluid_theta(phi_water, phi_air) of pressure_projection.h.
float ghost_fluid_theta(float phi_w, float phi_a) {
  precise float t = phi_w / (phi_w - phi_a);
  return t < kThetaMin ? kThetaMin : (t > 1.0 ? 1.0 : t);
}

/// face_weight of pressure_projection.cpp: 1/theta of the face from a water cell (phi_w)
/// to a neighbour of kind k (phi_n read only for air).
float face_weight(uint k, float phi_w, float phi_n) {
  if (k == BUBBLES_PRESSURE_WATER) return 1.0;
  if (k == BUBBLES_PRESSURE_AIR) {
    precise float w = 1.0 / ghost_fluid_theta(phi_w, phi_n);
    return w;
  }
  if (k == BUBBLES_PRESSURE_OPEN) return 1.0 / kOpenTheta;
  if (k == BUBBLES_PRESSURE_PINNED) return 1.0;
  return 0.0;
}

/// Linear id of this workgroup in a 3-D dispatch (partials of the reductions).
uint workgroup_linear() {
  return gl_WorkGroupID.x + gl_NumWorkGroups.x * (gl_WorkGroupID.y + gl_NumWorkGroups.y * gl_WorkGroupID.z);
}
#endif
