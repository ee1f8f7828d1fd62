#version 450
// Start of a grid step for every bubble (BubbleSystem::advance): own impulse of the step
// = 0 and begin_trail_step (self_induced.h: the deposits held so far count as given in
// earlier grid steps).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "layout/sph_bubble.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubbleScan op; };
BUBBLES_BUFFER(0, float, scratch);
BUBBLES_BUFFER(1, GpuOwnTrail, trails);
void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n >= op.n) return;
  for (int a = 0; a < 3; ++a) scratch[n * BUBBLES_SCRATCH_FLOATS + BUBBLES_SCRATCH_OWN + a] = 0.0;
  trails[n].current_from = trails[n].count;
}
