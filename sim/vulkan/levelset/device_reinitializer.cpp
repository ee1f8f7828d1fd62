#include "sim/vulkan/levelset/device_reinitializer.h"

#include <algorithm>
#include <cmath>

#include "shaders/layout.h"
#include "sim/core/error.h"
#include "sim/levelset/level_set.h"

namespace bubbles::gpu {
namespace {

/// Sweep direction (+-1 per axis) of ordering s (reinitialize.cpp: for_each_sweep): bit b
/// of s flips the b-th active axis.
void sweep_dirs(const bool active[3], int s, int dir[3]) {
  int bit = 0;
  for (int a = 0; a < 3; ++a) {
    dir[a] = 1;
    if (active[a]) dir[a] = ((s >> bit++) & 1) ? -1 : 1;
  }
}

}  // namespace

DeviceReinitializer::DeviceReinitializer(Context& ctx, const GridDesc& g, SweepDispatch mode)
    : ctx_(ctx),
      g_(g),
      mode_(mode),
      interface_(ctx, "levelset_reinit_interface", 3, sizeof(GpuReinitParams)),
      sweep_(ctx, "levelset_reinit_sweep", 4, sizeof(GpuReinitParams)),
      sweep_group_(ctx, "levelset_reinit_sweep_group", 4, sizeof(GpuReinitParams)),
      finish_(ctx, "levelset_reinit_finish", 2, sizeof(GpuBinParams)),
      d_(ctx, std::max<size_t>(1, DeviceField::count_of(g.res)) * 4),
      frozen_(ctx, std::max<size_t>(1, DeviceField::count_of(g.res)) * 4),
      flags_(ctx, 8 * 4) {}

size_t DeviceReinitializer::dispatches_per_call() const {
  int dims = 0;
  for (int a = 0; a < 3; ++a) dims += axis_active(g_.res, a) ? 1 : 0;
  const size_t planes = mode_ == SweepDispatch::OneWorkgroup ? 1 : size_t(g_.res.x + g_.res.y + g_.res.z - 2);
  return 2 + 5 * (size_t(1) << dims) * planes;
}

void DeviceReinitializer::reinitialize(Stream& s, DeviceField& phi, int band_cells) {
  BUBBLES_CHECK(phi.res == g_.res);
  const Vec3i n = g_.res;
  const bool active[3] = {axis_active(n, 0), axis_active(n, 1), axis_active(n, 2)};
  const int dims = int(active[0]) + int(active[1]) + int(active[2]);
  GpuReinitParams p{};
  p.grid = to_gpu(g_);
  p.active_x = active[0];
  p.active_y = active[1];
  p.active_z = active[2];
  // The same float expressions as reinitialize() / sweep_sign().
  p.far = float(band_cells) * g_.dx;
  p.h = g_.dx;
  p.min_step = g_.dx / std::sqrt(float(std::max(dims, 1)));
  p.limit = std::min(p.far, 4.0f * g_.dx);
  p.dir_x = p.dir_y = p.dir_z = 1;

  // 1. Frozen interface layer; d = far elsewhere.
  s.fill(flags_, 0u);
  s.dispatch(interface_, {&phi.buf, &d_, &frozen_}, p, groups_for(uint64_t(n.x), BUBBLES_LOCAL_3D_X),
             groups_for(uint64_t(n.y), BUBBLES_LOCAL_3D_Y), groups_for(uint64_t(n.z), BUBBLES_LOCAL_3D_Z));

  // 2. Sweeps, plane by plane: 4 first-order rounds (round r > 0 of a sign is skipped on
  //    the device when round r-1 changed nothing), then one second-order round
  //    (round = -1).
  const int planes = n.x + n.y + n.z - 2;
  auto sweep_planes = [&]() {
    for (int sw = 0; sw < (1 << dims); ++sw) {
      int dir[3];
      sweep_dirs(active, sw, dir);
      p.dir_x = dir[0];
      p.dir_y = dir[1];
      p.dir_z = dir[2];
      if (mode_ == SweepDispatch::OneWorkgroup) {
        s.dispatch(sweep_group_, {&phi.buf, &frozen_, &d_, &flags_}, p, 1);
        continue;
      }
      for (int plane = 0; plane < planes; ++plane) {
        const int k0 = std::max(0, plane - (n.x - 1) - (n.y - 1)), k1 = std::min(n.z - 1, plane);
        const int j0 = std::max(0, plane - k1 - (n.x - 1)), j1 = std::min(n.y - 1, plane - k0);
        p.plane = plane;
        p.j0 = j0;
        p.k0 = k0;
        p.nj = j1 - j0 + 1;
        p.nk = k1 - k0 + 1;
        const uint32_t gx = groups_for(uint64_t(p.nj), BUBBLES_PLANE_LOCAL_X),
                       gy = groups_for(uint64_t(p.nk), BUBBLES_PLANE_LOCAL_Y);
        s.dispatch(sweep_, {&phi.buf, &frozen_, &d_, &flags_}, p, gx, gy);
      }
    }
  };
  for (int round = 0; round < 4; ++round) {
    p.round = round;
    sweep_planes();
  }
  p.round = -1;
  sweep_planes();

  // 3. Signs back.
  const GpuBinParams fp{phi.count_u32(), 0, 0, 0};
  s.dispatch(finish_, {&phi.buf, &d_}, fp, groups_for(phi.count(), BUBBLES_LOCAL_1D));
}

}  // namespace bubbles::gpu
