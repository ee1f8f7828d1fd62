#include "sim/vulkan/levelset/levelset_bench.h"

#include <cmath>
#include <memory>
#include <string>

#include "sim/levelset/level_set.h"
#include "sim/levelset/particle_level_set.h"
#include "sim/levelset/reinitialize.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/levelset/device_particle_level_set.h"
#include "sim/vulkan/levelset/device_reinitializer.h"

namespace bubbles::gpu {
namespace {

constexpr int kBandCells = 6;
constexpr int kParticlesPerCell = 8;
constexpr float kDt = 0.002f;  // s: under a cell per step at the swirl's speeds

std::string size_name(Vec3i r) { return std::to_string(r.x) + "x" + std::to_string(r.y) + "x" + std::to_string(r.z); }

/// Pool plus drop (m), signed distance.
float water_sdf(const GridDesc& g, Vec3f p) {
  const Vec3f e = g.extent();
  const Vec3f c = g.origin + Vec3f(0.5f * e.x, 0.65f * e.y, 0.5f * e.z);
  return std::min(p.y - g.origin.y - 0.35f * e.y, length(p - c) - 0.15f * e.y);
}

MacVelocity swirl(const GridDesc& g) {
  MacVelocity v(g);
  const Vec3f c = g.origin + g.extent() * 0.5f;
  for (int a = 0; a < 3; ++a) {
    const Vec3i r = g.face_res(a);
    parallel_for_3d(r, [&](int i, int j, int k) {
      const Vec3f p = g.face_center(a, i, j, k) - c;
      const float u[3] = {-2.0f * p.z, 0.5f * std::sin(6.0f * p.x), 2.0f * p.x};
      v[a](i, j, k) = u[a];
    });
  }
  return v;
}

}  // namespace

std::vector<KernelTiming> bench_levelset_kernels(Context* ctx, const KernelBenchOptions& opts) {
  std::vector<KernelTiming> out;
  std::vector<Vec3i> sizes = {{128, 128, 128}};
  if (opts.large) sizes.push_back({256, 128, 128});
  for (const Vec3i res : sizes) {
    GridDesc g;
    g.res = res;
    g.dx = 1.0f / 128.0f;
    const double cells = double(res.x) * res.y * res.z;
    Array3f sdf, phi0;
    level_set_from_sdf(g, sdf, [&](Vec3f p) { return water_sdf(g, p); });
    level_set_from_sdf(g, phi0, [&](Vec3f p) { return 1.3f * water_sdf(g, p); });
    // Escapes for correct(): the interface shifted by a wave of amplitude 0.6 dx.
    Array3f phi_shift;
    level_set_from_sdf(g, phi_shift, [&](Vec3f p) { return water_sdf(g, p) + 0.6f * g.dx * std::sin(40.0f * p.x); });
    ParticleLevelSet pls(g, kParticlesPerCell, 1);
    pls.seed(sdf);
    const MacVelocity vel = swirl(g);
    const double np = double(pls.size());
    const std::string psize = size_name(res) + ", " + std::to_string(pls.size()) + " particles";
    // Bytes: reinitialize reads phi, writes d and frozen, then 5 * 2^3 plane sweeps each
    // read phi, frozen, d and write d, then reads d and writes phi: (12 + 40*16 + 8) per cell.
    const double reinit_bytes = cells * (12.0 + 40.0 * 16.0 + 8.0);
    // advect: positions read + written, the inside flag, the velocity arrays once.
    const double advect_bytes = np * (12.0 + 12.0 + 4.0) + 3.0 * cells * 4.0;
    // correct: particles read (x, y, z, r, s) and keyed, phi read + written.
    const double correct_bytes = np * (20.0 + 4.0) + cells * 8.0;
    // reseed: particles read for s*phi and keyed (x, y, z, sign in; s*phi, flag, key out),
    // moved twice (stable compaction, sort by cell: 20 bytes in and out each) and keyed by
    // cell once more (12 in, 4 out); per cell phi read and two buckets (need, offset) written.
    const double reseed_bytes = np * (16.0 + 12.0 + 2.0 * 40.0 + 16.0) + cells * (4.0 + 16.0);
    // Reseeding alternates between the interface and its shifted copy (the motion a
    // reseed sees in a run), so every call drops, trims and tops up buckets; the CPU and
    // device sets take the same sequence of calls (device reseed mirrors the CPU's).
    bool shifted = false;  // the interface of the last reseed
    auto next_shifted = [&] { return shifted = !shifted; };
    auto add = [&](const char* kernel, const std::string& size, double seconds, double bytes) {
      out.push_back({"levelset", kernel, size, seconds, bytes, opts.repeats});
    };
    if (!ctx) {
      Array3f work;
      add("reinitialize", size_name(res), median_seconds(opts.repeats, [&] {
            work = phi0;
            reinitialize(g, work, kBandCells);
          }), reinit_bytes);
      add("pls_advect", psize, median_seconds(opts.repeats, [&] { pls.advect(vel, kDt); }), advect_bytes);
      add("pls_correct", psize, median_seconds(opts.repeats, [&] {
            work = phi_shift;
            pls.correct(work);
          }), correct_bytes);
      add("pls_reseed", psize, median_seconds(opts.repeats, [&] { pls.reseed(next_shifted() ? phi_shift : sdf); }),
          reseed_bytes);
      continue;
    }
    Stream s(*ctx);
    DeviceField dphi0(*ctx, res), dwork(*ctx, res), dshift(*ctx, res);
    dphi0.upload(phi0);
    dshift.upload(phi_shift);
    DeviceMac dvel(*ctx, g);
    dvel.upload(vel);
    DeviceReinitializer re(*ctx, g);
    DeviceParticleLevelSet dpls(*ctx, pls);
    add("reinitialize", size_name(res), median_seconds(opts.repeats, [&] {
          s.copy(dphi0.buf, dwork.buf);
          re.reinitialize(s, dwork, kBandCells);
          s.submit();
        }), reinit_bytes);
    add("pls_advect", psize, median_seconds(opts.repeats, [&] {
          dpls.advect(s, dvel, kDt);
          s.submit();
        }), advect_bytes);
    add("pls_correct", psize, median_seconds(opts.repeats, [&] {
          s.copy(dshift.buf, dwork.buf);
          dpls.correct(s, dwork);  // submits
        }), correct_bytes);
    DeviceField dsdf(*ctx, res);
    dsdf.upload(sdf);
    add("pls_reseed", psize, median_seconds(opts.repeats, [&] {
          dpls.reseed(s, next_shifted() ? dshift : dsdf);  // submits
        }), reseed_bytes);
  }
  return out;
}

}  // namespace bubbles::gpu
