// The disturbance RNG of bubble_forces.cpp (SplitMix64 key, Pcg32 stream) in 64-bit
// integers (needs GL_ARB_gpu_shader_int64 and fp64).
#ifndef BUBBLES_SHADERS_SPH_BUBBLE_RNG_GLSL
#define BUBBLES_SHADERS_SPH_BUBBLE_RNG_GLSL
// ---- disturbance RNG (bubble_forces.cpp / sim/core/rng.h), 64-bit integers -------------
uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15UL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9UL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebUL;
  return z ^ (z >> 31);
}
struct Pcg32State {
  uint64_t state, inc;
};
uint pcg32_next(inout Pcg32State r) {
  const uint64_t old = r.state;
  r.state = old * 6364136223846793005UL + r.inc;
  const uint xorshifted = uint(((old >> 18) ^ old) >> 27);
  const uint rot = uint(old >> 59);
  return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}
Pcg32State pcg32_seeded(uint64_t seed, uint64_t stream) {
  Pcg32State r;
  r.state = 0UL;
  r.inc = (stream << 1) | 1UL;
  pcg32_next(r);
  r.state += seed;
  pcg32_next(r);
  return r;
}
float symmetric_uniform(inout Pcg32State r) {
  const uint k = pcg32_next(r) >> 8;
  precise double v = (double(k) + 0.5LF) * (1.0LF / 8388608.0LF) - 1.0LF;
  return float(v);
}
/// disturbance_force(seed, id, step, accel, m_eff) (N).
vec3 disturbance_force(uint64_t seed, uint64_t id, uint64_t step, float accel, float m_eff) {
  const uint64_t key = mix64(mix64(mix64(seed) ^ id) ^ step);
  Pcg32State r = pcg32_seeded(key, id);
  precise float a = accel * m_eff;
  const float x = symmetric_uniform(r);
  const float y = symmetric_uniform(r);
  const float z = symmetric_uniform(r);
  precise vec3 f = vec3(x * a, y * a, z * a);
  return f;
}

#endif
