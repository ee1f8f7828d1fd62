#include "sim/scene/memory_estimate.h"

#include <algorithm>
#include <unistd.h>
#include "sim/scene/scene.h"

namespace bubbles {

bool viscosity_solve_on(const SolverSettings& solver) {
  return solver.viscosity > 0.0f || (solver.model == FluidModel::TwoPhase && solver.air_viscosity > 0.0f);
}

uint64_t multigrid_padded_cells(Vec3i res) {
  // Same level sizes as MultigridPreconditioner::resize (sim/grid/multigrid.cpp).
  uint64_t padded = 0;
  Vec3i r = res;
  while (true) {
    padded += uint64_t(r.x + 2) * uint64_t(r.y + 2) * uint64_t(r.z + 2);
    if (std::max({r.x, r.y, r.z}) <= kMultigridCoarsestMaxDim) break;
    r = Vec3i(r.x > 1 ? (r.x + 1) / 2 : 1, r.y > 1 ? (r.y + 1) / 2 : 1, r.z > 1 ? (r.z + 1) / 2 : 1);
  }
  return padded;
}

MemoryEstimate estimate_run_memory(Vec3i res, const SolverSettings& solver) {
  const uint64_t nx = uint64_t(res.x), ny = uint64_t(res.y), nz = uint64_t(res.z);
  const uint64_t cells = nx * ny * nz;
  MemoryEstimate m;
  m.grid = cells * uint64_t(kFloatsPerCell) * sizeof(float);
  m.multigrid = m.grid / 7;  // 1/8 + 1/64 + ... of the finest level
  if (solver.particle_level_set) {
    const uint64_t boundary = 2 * (nx * ny + ny * nz + nz * nx);
    const uint64_t band = std::min(cells, uint64_t(2 * kBandHalfWidth) * boundary);
    m.particles = 2 * uint64_t(solver.pls_particles_per_cell) * band * uint64_t(kBytesPerParticle);
  }
  const bool two_phase = solver.model == FluidModel::TwoPhase;
  const bool viscous = viscosity_solve_on(solver);
  const uint64_t faces = (nx + 1) * ny * nz + nx * (ny + 1) * nz + nx * ny * (nz + 1);
  const uint64_t edges = nx * (ny + 1) * (nz + 1) + (nx + 1) * ny * (nz + 1) + (nx + 1) * (ny + 1) * nz;
  if (two_phase) m.two_phase = uint64_t(kCoefficientsPerPaddedCell) * multigrid_padded_cells(res) * sizeof(float);
  if (two_phase || viscous) m.face_density = faces * sizeof(float);
  if (viscous) m.viscosity = (uint64_t(kViscosityFaceArrays) * faces + cells + edges) * sizeof(float);
  if (solver.surface_tension > 0.0f) m.curvature = cells * sizeof(float);
  return m;
}

uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  return uint64_t(pages) * uint64_t(page);
}

uint64_t default_memory_budget_bytes() {
  const uint64_t physical = physical_memory_bytes();
  if (physical == 0) return UINT64_MAX;  // unknown: do not reject
  return uint64_t(kMemoryFraction * double(physical));
}

}  // namespace bubbles
