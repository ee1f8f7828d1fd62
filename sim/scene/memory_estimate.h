#pragma once
/// Peak-memory estimate of a run, computed from the scene alone so the loader can reject
/// a resolution the machine cannot hold BEFORE anything is allocated.
///
/// Formula (N = nx*ny*nz cells, ppc = pls_particles_per_cell):
///   grid      = 25 floats * 4 B * N                (phi, velocity + temporaries, pressure,
///                                                   masks, external force, solver vectors)
///   multigrid = grid / 7                           (coarser levels: 1/8 + 1/64 + ... = 1/7)
///   band      = min(N, 6 * 2 * (nx*ny + ny*nz + nz*nx))
///                                                  (a band of +-3 cells around an interface
///                                                   as large as the domain's whole boundary)
///   particles = 2 * ppc * band * 32 B              (both signs; position, radius, sign and
///                                                   sort/reseed scratch; 0 when PLS is off)
/// What the two-phase model and the viscosity solve add, with
///   F = (nx+1)*ny*nz + nx*(ny+1)*nz + nx*ny*(nz+1)        faces (one MacVelocity)
///   E = nx*(ny+1)*(nz+1) + (nx+1)*ny*(nz+1) + (nx+1)*(ny+1)*nz   edges
///   P = sum over multigrid levels l of (nx_l+2)*(ny_l+2)*(nz_l+2)   padded cells; level 0
///       is the grid, each next level halves (rounding up) every axis with more than one
///       cell while some axis has more than 4 (MultigridPreconditioner::resize)
///   two_phase    = 3 floats * 4 B * P                 (variable-coefficient projection: one
///                                                      coefficient per axis, every level)
///   face_density = 4 B * F                            (face densities, eq. TP1 of
///                                                      sim/grid/two_phase.h)
///   viscosity    = 4 B * (4 * F + N + E)              (CG scratch: 4 face arrays; cell and
///                                                      edge viscosities)
///   curvature    = 4 B * N                            (surface tension: kappa per cell,
///                                                      sim/grid/curvature.h)
/// two_phase counts with model = two-phase; face_density with two-phase or the viscosity
/// solve; viscosity with the viscosity solve (viscosity_solve_on()); curvature with
/// surface_tension > 0.
///   total = grid + multigrid + particles + two_phase + face_density + viscosity + curvature
/// The loader allows total <= kMemoryFraction * physical memory.
#include <cstdint>
#include "sim/core/vec.h"

namespace bubbles {

struct SolverSettings;

/// Floats stored per cell by the grid solver (all fields and solver vectors).
inline constexpr int kFloatsPerCell = 25;
/// Bytes per PLS particle, scratch included.
inline constexpr int kBytesPerParticle = 32;
/// Half-width (cells) of the particle band around the interface.
inline constexpr int kBandHalfWidth = 3;
/// Share of physical memory a run may plan to use; the rest is left to the OS and caches.
inline constexpr double kMemoryFraction = 0.8;
/// Per-face projection coefficients per padded cell and multigrid level (two-phase model).
inline constexpr int kCoefficientsPerPaddedCell = 3;
/// Face-sized (MacVelocity) float scratch arrays of the viscosity solve.
inline constexpr int kViscosityFaceArrays = 4;
/// Multigrid coarsens while some axis has more cells than this (MultigridSettings default).
inline constexpr int kMultigridCoarsestMaxDim = 4;

/// The estimate, by part (bytes).
struct MemoryEstimate {
  uint64_t grid = 0;
  uint64_t multigrid = 0;
  uint64_t particles = 0;
  uint64_t two_phase = 0;     ///< per-face projection coefficients on every multigrid level
  uint64_t face_density = 0;  ///< one MacVelocity of face densities (kg/m^3)
  uint64_t viscosity = 0;     ///< viscosity CG scratch, cell and edge viscosities
  uint64_t curvature = 0;     ///< surface tension: level-set curvature per cell (1/m)
  uint64_t total() const { return grid + multigrid + particles + two_phase + face_density + viscosity + curvature; }
};

/// True when the settings turn the implicit viscosity solve on: viscosity > 0, or the
/// two-phase model with air_viscosity > 0 (the free-surface model ignores air_viscosity).
bool viscosity_solve_on(const SolverSettings& solver);

/// Padded cells (one ghost layer per side) summed over the multigrid levels of a grid of
/// `res` cells: P of the formula above.
uint64_t multigrid_padded_cells(Vec3i res);

/// Estimated peak bytes of a run on a grid of `res` cells with these solver settings.
MemoryEstimate estimate_run_memory(Vec3i res, const SolverSettings& solver);

/// Physical memory of this machine (bytes): sysconf(_SC_PHYS_PAGES) * page size.
uint64_t physical_memory_bytes();

/// Bytes a run may plan to use on this machine: kMemoryFraction * physical memory
/// (UINT64_MAX when the physical memory cannot be read).
uint64_t default_memory_budget_bytes();

}  // namespace bubbles
