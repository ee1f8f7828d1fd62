#include "sim/vulkan/sph/sph_bubble_bench.h"

#include <cmath>
#include <memory>
#include <string>

#include "sim/core/parallel.h"
#include "sim/core/rng.h"
#include "sim/sph/bubble_forces.h"
#include "sim/sph/grid_transfer.h"
#include "sim/vulkan/sph/sph_bubble_substep.h"

namespace bubbles::gpu {
namespace {

GridDesc bench_grid() {
  GridDesc g;
  g.res = {128, 128, 128};
  g.dx = 0.01f;
  g.origin = {0.0f, 0.0f, 0.0f};
  return g;
}

MacVelocity bench_velocity(const GridDesc& g) {
  MacVelocity u(g);
  const float c = 0.64f;
  for (int a = 0; a < 3; ++a) {
    const Vec3i n = g.face_res(a);
    parallel_for_3d(n, [&](int i, int j, int k) {
      const Vec3f p = g.face_center(a, i, j, k);
      float v = 0;
      if (a == 0) v = -0.5f * (p.z - c) + 0.05f * std::sin(5.0f * p.y);
      if (a == 1) v = 0.05f * std::cos(5.0f * p.x) * std::sin(5.0f * p.z) + 0.02f;
      if (a == 2) v = 0.5f * (p.x - c) + 0.04f * std::cos(5.0f * p.y);
      u[a](i, j, k) = v;
    });
  }
  return u;
}

BubbleParticles bench_bubbles(size_t n) {
  BubbleParticles p;
  p.reserve(n);
  Pcg32 rng(99, 3);
  for (size_t k = 0; k < n; ++k) {
    const Vec3f x{rng.uniform(0.32f, 0.96f), rng.uniform(0.32f, 0.96f), rng.uniform(0.32f, 0.96f)};
    const Vec3f v{rng.uniform(-0.2f, 0.2f), rng.uniform(-0.1f, 0.4f), rng.uniform(-0.2f, 0.2f)};
    const float r = rng.uniform(0.001f, 0.003f);
    p.add(x, v, r, mass_for_radius(r, 1.2f));
  }
  return p;
}

}  // namespace

std::vector<KernelTiming> bench_sph_bubble_kernels(Context* ctx, const KernelBenchOptions& opts) {
  std::vector<KernelTiming> out;
  std::vector<size_t> counts{100000};
  if (opts.large) counts.push_back(1000000);
  const GridDesc g = bench_grid();
  const MacVelocity u = bench_velocity(g);
  const double faces_bytes = double(g.face_res(0).volume() + g.face_res(1).volume() + g.face_res(2).volume());
  const double cells = double(g.res.volume());
  BubbleSystemSettings set;  // physical preset, feedback + self-induced correction on
  const Array3f phi_water(g.res, -1.0f);
  for (size_t count : counts) {
    const int repeats = count >= 1000000 ? 1 : opts.repeats;  // large size: one timed call
    const std::string size = std::to_string(count) + " bubbles";
    const double n = double(count);
    auto add = [&](const char* kernel, double seconds, double bytes) {
      out.push_back(KernelTiming{"sph", kernel, size, seconds, bytes, repeats});
    };
    BubbleParticles p = bench_bubbles(count);
    // Bytes: positions 12 B in, 12 B out per vector result; the feedback adds 2 x 12 B
    // out and the stencils' double impulses; vorticity reads 3 face arrays, writes 3 cell
    // arrays; integrate reads x, v, r, f, u, du, 1/M, omega, own, constants (48 B), ids,
    // counts and the trail (212 B), writes v, f, J, own and the trail; the gather reads
    // positions and impulses and reads + writes every face double; compaction reads and
    // writes every per-bubble record (388 B device, 52 B CPU).
    const double b_vel = n * 24.0, b_vel_fb = n * 48.0, b_vort_sample = n * 24.0;
    const double b_vort = faces_bytes * 4.0 + cells * 12.0;
    const double b_int_dev = n * (40.0 + 72.0 + 48.0 + 8.0 + 212.0 + 24.0 + 24.0 + 212.0), b_int_cpu = n * 64.0;
    const double b_gather = n * 24.0 + faces_bytes * 16.0;
    const double b_compact_dev = n * 2.0 * 388.0, b_compact_cpu = n * 2.0 * 52.0;
    if (ctx == nullptr) {
      std::vector<Vec3f> u_at, w_at, imp(count);
      std::array<Array3f, 3> omega;
      compute_vorticity(g, u, omega);
      add("bubble_interpolate_velocity", median_seconds(repeats, [&] { interpolate_velocity(g, u, p, u_at); }), b_vel);
      add("bubble_interpolate_vorticity", median_seconds(repeats, [&] { interpolate_vorticity(g, omega, p, w_at); }),
          b_vort_sample);
      add("bubble_compute_vorticity", median_seconds(repeats, [&] { compute_vorticity(g, u, omega); }), b_vort);
      BubbleCouplingInputs in;
      in.u = u_at;
      in.omega = w_at;
      add("bubble_substep_integrate",
          median_seconds(repeats, [&] { add_bubble_coupling_forces(p, in, set.preset, ForceWrite::kOverwrite); }),
          b_int_cpu);
      for (size_t k = 0; k < count; ++k) imp[k] = p.force(k) * 1e-3f;
      SolidBoundary solid;
      ReactionAccumulator acc(g, &solid);
      add("bubble_reaction_gather", median_seconds(repeats, [&] { acc.add_impulses(p, imp, 1.0f); }), b_gather);
      std::vector<uint8_t> flag(count);
      add("bubble_pop_compact", median_seconds(repeats, [&] {
            parallel_for(int64_t(p.size()), [&](int64_t i) {
              flag[size_t(i)] = sample_cell(g, phi_water, p.position(size_t(i))) > 0.0f ? 1 : 0;
            });
            p.remove_if(flag);
          }),
          b_compact_cpu);
      continue;
    }
    Context& c = *ctx;
    DeviceBubbleSubstep sub(c, g, set);
    SolidBoundary solid;
    sub.configure_reactions(&solid);
    DeviceBubbles b;
    sub.upload_bubbles(b, p);
    DeviceMac du(c, g);
    du.upload(u);
    DeviceVorticity w(c, g);
    DeviceField phi(c, g.res);
    phi.upload(phi_water);
    Buffer others(c, size_t(b.capacity) * sizeof(uint32_t));
    Stream s(c);
    s.fill(others, 1u);
    sub.begin_grid_step(s, b.count);
    s.submit();
    add("bubble_interpolate_velocity", median_seconds(repeats, [&] {
          sub.interpolate_velocity(s, du, b);
          s.submit();
        }),
        b_vel_fb);
    add("bubble_compute_vorticity", median_seconds(repeats, [&] {
          sub.compute_vorticity(s, du, w);
          s.submit();
        }),
        b_vort);
    add("bubble_interpolate_vorticity", median_seconds(repeats, [&] {
          sub.interpolate_vorticity(s, w, b);
          s.submit();
        }),
        b_vort_sample);
    add("bubble_substep_integrate", median_seconds(repeats, [&] {
          sub.integrate(s, b, 1e-3f, 0, &others);
          s.submit();
        }),
        b_int_dev);
    add("bubble_reaction_gather", median_seconds(repeats, [&] {
          sub.add_reaction_impulses(s, b, 1.0f);
          s.submit();
        }),
        b_gather);
    add("bubble_pop_compact", median_seconds(repeats, [&] {
          sub.flag_popped(s, b, phi);
          sub.remove_flagged(s, b);
        }),
        b_compact_dev);
  }
  return out;
}

}  // namespace bubbles::gpu
