// Reinitialisation helpers shared by the levelset_reinit_* kernels (include after
// layout.h and common/grid.glsl). Each mirrors the function of the same name in
// sim/levelset/reinitialize.cpp operation for operation; `precise` keeps every multiply
// and add separately rounded, as the CPU build does.
#ifndef BUBBLES_SHADERS_LEVELSET_REINIT_GLSL
#define BUBBLES_SHADERS_LEVELSET_REINIT_GLSL

#define kLevelsetInf uintBitsToFloat(0x7f800000u)

/// std::min / std::max of the CPU code (the first argument wins ties).
float cpu_min(float a, float b) { return b < a ? b : a; }
float cpu_max(float a, float b) { return a < b ? b : a; }

/// The plane cell (i,j,k) of thread (tj, tk) of a hyperplane dispatch, or false when the
/// thread falls outside the grid (GpuReinitParams: i'+j'+k' == plane).
bool plane_cell(GpuReinitParams p, uvec2 gid, out ivec3 c) {
  if (gid.x >= uint(p.nj) || gid.y >= uint(p.nk)) return false;
  const int tj = p.j0 + int(gid.x), tk = p.k0 + int(gid.y);
  const int ti = p.plane - tj - tk;
  if (ti < 0 || ti >= p.grid.nx) return false;
  c = ivec3(p.dir_x > 0 ? ti : p.grid.nx - 1 - ti, p.dir_y > 0 ? tj : p.grid.ny - 1 - tj,
            p.dir_z > 0 ? tk : p.grid.nz - 1 - tk);
  return true;
}

/// godunov_eikonal_update (Zhao 2005, §2).
float godunov_eikonal_update(float a0, float a1, float a2, float h) {
  float t;
  if (a0 > a1) { t = a0; a0 = a1; a1 = t; }
  if (a1 > a2) { t = a1; a1 = a2; a2 = t; }
  if (a0 > a1) { t = a0; a0 = a1; a1 = t; }
  precise float x = a0 + h;
  if (x <= a1) return x;
  precise const float diff = a0 - a1;
  precise const float rad = 2.0 * h * h - diff * diff;
  precise const float x2 = 0.5 * (a0 + a1 + sqrt(cpu_max(0.0, rad)));
  if (x2 <= a2) return x2;
  precise const float s = a0 + a1 + a2;
  precise const float q = a0 * a0 + a1 * a1 + a2 * a2 - h * h;
  precise const float rad3 = s * s - 3.0 * q;
  precise const float x3 = (s + sqrt(cpu_max(0.0, rad3))) / 3.0;
  return x3;
}

#endif
