#version 450
// Reads every field of a GpuLayoutProbe push constant back into a uint buffer (bit
// patterns), so tests/vulkan can check GLSL's offsets against C++'s field by field.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = 1) in;
layout(push_constant) uniform Push { GpuLayoutProbe p; };
BUBBLES_BUFFER_WO(0, uint, out_words);
void main() {
  out_words[0] = uint(p.grid.nx);
  out_words[1] = uint(p.grid.ny);
  out_words[2] = uint(p.grid.nz);
  out_words[3] = floatBitsToUint(p.grid.dx);
  out_words[4] = floatBitsToUint(p.grid.ox);
  out_words[5] = floatBitsToUint(p.grid.oy);
  out_words[6] = floatBitsToUint(p.grid.oz);
  out_words[7] = uint(p.grid.pad0);
  out_words[8] = p.u;
  out_words[9] = uint(p.i);
  out_words[10] = floatBitsToUint(p.f);
  out_words[11] = p.pad0;
}
