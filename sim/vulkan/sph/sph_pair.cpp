#include "sim/vulkan/sph/sph_pair.h"

#include "shaders/layout.h"
#include "sim/core/error.h"

namespace bubbles::gpu {
namespace {

GpuSphGrid grid_push(const DeviceNeighborGrid& g) {
  return {g.origin.x, g.origin.y, g.origin.z, 1.0f / g.cell_size, g.dims.x, g.dims.y, g.dims.z, g.particles};
}

uint32_t cap_of(const SphForceParams& prm) { return prm.max_neighbors > 0 ? uint32_t(prm.max_neighbors) : 0xffffffffu; }

void density(Stream& s, DeviceBubbles& b, const DeviceNeighborGrid& grid, const SphForceParams& prm, float radius,
             uint32_t cap) {
  BUBBLES_CHECK_EQ(grid.particles, b.count);
  // Constants rounded exactly as the CPU's (315.0f / (64.0f * kPiF) in float).
  const GpuSphDensity d{grid_push(grid), prm.support_scale, prm.pressure_k, radius, 315.0f / (64.0f * kPiF), cap, 0,
                        0,               0};
  using F = BubbleField;
  // (x, y, z, m) gathered into slot order (16-byte records), then the density sweep.
  Buffer& xyzm = grid.query_scratch(0);
  dispatch_1d(s, grid.query_kernel(SphQuery::DensityPack),
                  {&grid.sorted, &grid.sorted_x, &grid.sorted_y, &grid.sorted_z, &b[F::Mass], &xyzm}, d, b.count);
  dispatch_1d(s, grid.query_kernel(SphQuery::Density),
                  {&grid.cell_start, &grid.sorted, &xyzm, &b[F::Radius], &b[F::Density], &b[F::Pressure]}, d,
                  b.count);
}

}  // namespace

void sph_density(Stream& s, DeviceBubbles& b, const DeviceNeighborGrid& grid, const SphForceParams& prm) {
  density(s, b, grid, prm, 0.0f, 0xffffffffu);
}

void sph_density_capped(Stream& s, DeviceBubbles& b, const DeviceNeighborGrid& grid, const SphForceParams& prm,
                        float radius) {
  BUBBLES_CHECK_GT(radius, 0.0f);
  density(s, b, grid, prm, radius, cap_of(prm));
}

void sph_pair_forces(Stream& s, DeviceBubbles& b, const DeviceNeighborGrid& grid, const Buffer* omega_xyz,
                     const SphForceParams& prm, ForceWrite mode, float radius, Buffer* others, Buffer& capped_count) {
  BUBBLES_CHECK_EQ(grid.particles, b.count);
  BUBBLES_CHECK_GT(radius, 0.0f);
  if (prm.vorticity_on) BUBBLES_CHECK(omega_xyz != nullptr && omega_xyz->bytes() >= size_t(b.count) * 12);
  if (others) BUBBLES_CHECK(others->bytes() >= size_t(b.count) * 4);
  uint32_t flags = 0;
  if (prm.pressure_on) flags |= BUBBLES_SPH_PRESSURE;
  if (prm.cohesion_on) flags |= BUBBLES_SPH_COHESION;
  if (prm.vorticity_on) flags |= BUBBLES_SPH_VORTICITY;
  if (mode == ForceWrite::kAdd) flags |= BUBBLES_SPH_ADD;
  if (others) flags |= BUBBLES_SPH_OTHERS;
  // Constants rounded as the CPU's 45.0f / kPiF and 3.0f / (4.0f * kPiF).
  const GpuSphPair p{grid_push(grid),     prm.support_scale, radius,        prm.cohesion_k,
                     prm.vorticity_eps,   prm.vorticity_omega_min,          45.0f / kPiF,
                     3.0f / (4.0f * kPiF), cap_of(prm),      flags,         0,
                     0,                   0};
  s.fill(capped_count, 0u, 4);
  using F = BubbleField;
  const Buffer* om = prm.vorticity_on ? omega_xyz : &grid.dummy();
  const Buffer* ot = others ? others : &grid.dummy();
  // Neighbour inputs gathered into slot order (16-byte records), then the pair sweep.
  Buffer &pos_r = grid.query_scratch(0), &mrp = grid.query_scratch(1), &om_s = grid.query_scratch(2);
  dispatch_1d(s, grid.query_kernel(SphQuery::PairPack),
                  {&grid.sorted, &grid.sorted_x, &grid.sorted_y, &grid.sorted_z, &b[F::Radius], &b[F::Mass],
                   &b[F::Density], &b[F::Pressure], om, &pos_r, &mrp, &om_s},
                  p, b.count);
  dispatch_1d(s, grid.query_kernel(SphQuery::PairForces),
                  {&grid.cell_start, &grid.sorted, &pos_r, &mrp, &om_s, &b[F::FX], &b[F::FY], &b[F::FZ], ot,
                   &capped_count},
                  p, b.count);
}

void sph_forces_sorted(Stream& s, DeviceBubbles& b, const DeviceNeighborGrid& grid, const Buffer* omega_xyz,
                       const SphForceParams& prm, ForceWrite mode, float radius, Buffer* others,
                       Buffer& capped_count) {
  sph_density_capped(s, b, grid, prm, radius);
  sph_pair_forces(s, b, grid, omega_xyz, prm, mode, radius, others, capped_count);
}

}  // namespace bubbles::gpu
