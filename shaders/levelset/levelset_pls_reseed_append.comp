#version 450
// Reseeding, pass 4: the placed new particles (ok[j] = 1) appended after the kept ones,
// in slot order (ParticleLevelSet::add_particles pushes them in that order): slot j goes
// to kept + scan[j], scan = exclusive scan of ok.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/dispatch.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuPlsReseedParams p; };
BUBBLES_BUFFER_RO(0, float, nx_);
BUBBLES_BUFFER_RO(1, float, ny_);
BUBBLES_BUFFER_RO(2, float, nz_);
BUBBLES_BUFFER_RO(3, float, nr_);
BUBBLES_BUFFER_RO(4, int, ns_);
BUBBLES_BUFFER_RO(5, uint, ok);
BUBBLES_BUFFER_RO(6, uint, scan);
BUBBLES_BUFFER_WO(7, float, dx_);
BUBBLES_BUFFER_WO(8, float, dy_);
BUBBLES_BUFFER_WO(9, float, dz_);
BUBBLES_BUFFER_WO(10, float, dr_);
BUBBLES_BUFFER_WO(11, int, ds_);
void main() {
  const uint j = dispatch_thread_index();
  if (j >= p.total || ok[j] == 0u) return;
  const uint w = p.kept + scan[j];
  dx_[w] = nx_[j]; dy_[w] = ny_[j]; dz_[w] = nz_[j]; dr_[w] = nr_[j]; ds_[w] = ns_[j];
}
