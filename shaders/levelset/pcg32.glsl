// Pcg32 (sim/core/rng.h, PCG-XSH-RR 64/32, O'Neill 2014) in 32-bit integer arithmetic:
// 64-bit values are uvec2(lo, hi), multiplied with umulExtended, so no shaderInt64 is
// needed. pcg_advance jumps the generator ahead (Brown 1994, "Random number generation
// with arbitrary strides"), so a thread can start at any draw of a keyed stream; every
// operation is exact, so the device draws the CPU's numbers bit for bit.
#ifndef BUBBLES_SHADERS_PCG32_GLSL
#define BUBBLES_SHADERS_PCG32_GLSL

/// 6364136223846793005, Pcg32's multiplier.
const uvec2 kPcgMult = uvec2(0x4c957f2du, 0x5851f42du);

uvec2 u64_add(uvec2 a, uvec2 b) {
  uint carry;
  const uint lo = uaddCarry(a.x, b.x, carry);
  return uvec2(lo, a.y + b.y + carry);
}
/// a * b modulo 2^64.
uvec2 u64_mul(uvec2 a, uvec2 b) {
  uint hi, lo;
  umulExtended(a.x, b.x, hi, lo);
  return uvec2(lo, hi + a.x * b.y + a.y * b.x);
}

/// A Pcg32 generator: state and increment (Pcg32::state(), increment()).
struct Pcg32 {
  uvec2 state;
  uvec2 inc;
};

/// Pcg32::next_u32.
uint pcg_next(inout Pcg32 g) {
  const uvec2 old = g.state;
  g.state = u64_add(u64_mul(old, kPcgMult), g.inc);
  // ((old >> 18) ^ old) >> 27, low 32 bits.
  const uvec2 sh = uvec2((old.x >> 18) | (old.y << 14), old.y >> 18);
  const uvec2 v = sh ^ old;
  const uint xorshifted = (v.x >> 27) | (v.y << 5);
  const uint rot = old.y >> 27;
  return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

/// Pcg32(seed, stream) (Pcg32::seed_with).
Pcg32 pcg_seeded(uvec2 seed, uvec2 stream) {
  Pcg32 g;
  g.state = uvec2(0u);
  g.inc = uvec2((stream.x << 1) | 1u, (stream.y << 1) | (stream.x >> 31));
  pcg_next(g);
  g.state = u64_add(g.state, seed);
  pcg_next(g);
  return g;
}

/// Advances g by `delta` draws (as if pcg_next had been called delta times).
void pcg_advance(inout Pcg32 g, uint delta) {
  uvec2 cur_mult = kPcgMult, cur_plus = g.inc;
  uvec2 acc_mult = uvec2(1u, 0u), acc_plus = uvec2(0u);
  while (delta > 0u) {
    if ((delta & 1u) != 0u) {
      acc_mult = u64_mul(acc_mult, cur_mult);
      acc_plus = u64_add(u64_mul(acc_plus, cur_mult), cur_plus);
    }
    cur_plus = u64_mul(u64_add(cur_mult, uvec2(1u, 0u)), cur_plus);
    cur_mult = u64_mul(cur_mult, cur_mult);
    delta >>= 1;
  }
  g.state = u64_add(u64_mul(acc_mult, g.state), acc_plus);
}

/// Pcg32::uniform(): float in [0, 1) from the top 24 bits.
float pcg_uniform(inout Pcg32 g) {
  precise const float u = float(pcg_next(g) >> 8) * (1.0 / 16777216.0);
  return u;
}
/// Pcg32::uniform(a, b): a + (b - a) u.
float pcg_uniform(inout Pcg32 g, float a, float b) {
  const float u = pcg_uniform(g);
  precise const float r = a + (b - a) * u;
  return r;
}

#endif
