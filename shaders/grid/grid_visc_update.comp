#version 450
// ViscositySolver::solve, one CG step: alpha = rz / <p, Ap> (rz = visc_scalar, <p, Ap> =
// status[BUBBLES_VISC_PAP]; alpha = 0 when <p, Ap> is not positive, where the host stops),
// x += alpha p (double), r -= alpha Ap (float store); group partials of ||r||_inf
// (slot 0) and <r, D^-1 r> (slot 1) from the double r.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/grid.glsl"
#include "common/dispatch.glsl"
#include "grid/grid_visc_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuViscosity p; };
BUBBLES_BUFFER_RO(0, float, pv);
BUBBLES_BUFFER_RO(1, float, ap);
BUBBLES_BUFFER_RO(2, float, inv_diag);
BUBBLES_BUFFER(3, double, x);
BUBBLES_BUFFER(4, float, r);
BUBBLES_BUFFER_RO(5, double, status);
BUBBLES_BUFFER(6, double, partial);
BUBBLES_VISC_DEFINE_REDUCE2(partial)
void face(uint n, inout double mx, inout double sm) {
  const double pap = status[BUBBLES_VISC_PAP];
  const double alpha = pap > 0.0LF ? visc_scalar(p) / pap : 0.0LF;
  x[n] += alpha * double(pv[n]);
  const double rv = double(r[n]) - alpha * double(ap[n]);
  r[n] = float(rv);
  mx = visc_nan_max(mx, abs(rv));
  sm += rv * rv * double(inv_diag[n]);
}
BUBBLES_VISC_DEFINE_REDUCING_MAIN(face)
