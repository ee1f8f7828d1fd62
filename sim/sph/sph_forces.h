#pragma once
/// SPH density and particle-particle forces of the bubbles (Hong et al. 2008, "Bubbles
/// Alive", §3.2 eqs. (3)-(4), §4.1 eq. (7), §4.2 eq. (8)): adaptive-radius density
/// (Adams et al. 2007), pressure, cohesive attraction and SPH vorticity confinement.
///
/// Index space: particle n in [0, p.size()) of a BubbleParticles set. Units SI: positions
/// m, radii m, masses kg, densities kg/m^3, pressures Pa, forces N.
///
/// Vector convention (as kernels.h): r_vec = x_i - x_j, from neighbour j to particle i;
/// every kernel gradient is d/dx_i. Hong et al. write x_ij = x_j - x_i, but their
/// "grad W(x_ij, r)" is the usual SPH d/dx_i (sign derivation at pressure_pair_scalar).
///
/// Forces are in newtons (eq. 4 is: m^3 m^3 Pa / m^4 = N). Eq. (3) writes a_i = sum f_ij /
/// rho_i, which is not dimensionally consistent with eq. (4); the consistent acceleration
/// is a_i = F_i / m_i (Adams et al. 2007), which the integrator must use.
///
/// Launchers are GATHERS: each particle sums its own neighbours, in the neighbour grid's
/// deterministic visit order, and writes only its own outputs. No atomics; results are
/// bitwise identical for any thread count.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>
#include "sim/core/vec.h"
#include "sim/sph/bubble_particles.h"
#include "sim/sph/kernels.h"
#include "sim/sph/neighbor_grid.h"

namespace bubbles {

/// Coefficients and switches of the SPH terms. Every term can be switched off on its own.
struct SphForceParams {
  /// Adaptive SPH support h_i = support_scale * r_i (dimensionless; Adams et al. 2007).
  float support_scale = 2.0f;

  /// Pressure force, eq. (4), on/off.
  bool pressure_on = true;
  /// k of the equation of state P = k rho (eq. 4), in m^2/s^2 (Pa per kg/m^3).
  float pressure_k = 1.0f;

  /// Cohesive attraction, eq. (8), on/off.
  bool cohesion_on = false;
  /// k_attraction of eq. (8), in N m^6/kg: f = k W_const (1/m^3) rho (kg/m^3) is in N.
  float cohesion_k = 0.0f;

  /// SPH vorticity confinement, eq. (7), on/off.
  bool vorticity_on = false;
  /// epsilon of eq. (7), in N m^3/kg: f = eps rho_i (kg/m^3) per pair is in N.
  float vorticity_eps = 0.0f;
  /// Pairs whose interpolated vorticity |omega| (1/s) is not above this are skipped: the
  /// normalised direction omega/|omega| of eq. (7) is meaningless there.
  float vorticity_omega_min = 1e-6f;

  /// Cap on the neighbours (other particles) of one particle in compute_sph_forces_sorted:
  /// in the deterministic visit order (NeighborGrid::for_each_neighbor), the first
  /// max_neighbors others within the interaction radius form its neighbour list, used by
  /// both the density and the pair forces; the rest are ignored (the self term of the
  /// density always counts). POLICY for pathological crowding (e.g. every bubble started
  /// in one cell, O(n^2) pairs): the cost per particle stays bounded and the density
  /// saturates. The default (128) is ~5x the 24 neighbours of the benchmark's dense plume
  /// (1.5 bubbles per cell, radii 0.3-0.8 dx; 32 at 2 per cell), so it does not trigger in
  /// normal scenes; the particles it truncated are counted
  /// (BubbleStepStats::neighbor_capped). <= 0: no cap.
  int max_neighbors = 128;
};

/// Whether a force launcher replaces fx, fy, fz or adds to them.
enum class ForceWrite { kOverwrite, kAdd };

// ---- pure per-pair kernels (STYLE 4; GLSL twins in the compute backend) ---------------

/// Magnitude |grad W_spiky| (1/m^4) at distance r (m), support h (m): 45/(pi h^4) (1 - r/h)^2
/// for 0 < r < h, else 0 (Müller et al. 2003, eq. 21; same formula as spiky_grad).
inline float spiky_grad_norm(float r, float h) {
  const float t = 1.0f - r / h;
  if (!(t > 0.0f) || !(r > 0.0f)) return 0.0f;
  return 45.0f / kPiF / (h * h * h * h) * t * t;
}

/// Signed size a (N) of the pressure pair force f_ij = a u, u = (x_j - x_i)/r the unit
/// vector from i towards j, r (m) the distance, eq. (4):
///   a = -V_i V_j (P_i + P_j) (|grad W(r, h_i)| + |grad W(r, h_j)|) / 2   (<= 0 for P >= 0).
/// Symmetric in (i, j) bitwise (commutative float sums and products only).
/// Sign: Hong et al.'s grad W(x_ij, r) is d/dx_i of W(|x_i - x_j|) (standard SPH); W falls
/// with distance, so grad W = +|grad W| u points from i towards j, and
/// f = -V_i V_j (P_i + P_j) grad W pushes i away from j: a repulsion, as a pressure must.
/// (Reading their x_ij = x_j - x_i as the gradient's own argument would flip the sign.)
inline float pressure_pair_scalar(float r, float h_i, float h_j, float V_i, float V_j, float P_i, float P_j) {
  return -0.5f * ((V_i * V_j) * (P_i + P_j)) * (spiky_grad_norm(r, h_i) + spiky_grad_norm(r, h_j));
}

/// Pressure force on particle i from neighbour j, eq. (4), in N:
///   f_ij = -V_i V_j (P_i + P_j) (grad W(x_ij, h_i) + grad W(x_ij, h_j)) / 2,
/// spiky gradient d/dx_i (see pressure_pair_scalar for the sign), r_vec = x_i - x_j (m),
/// supports h (m), volumes V = m/rho (m^3), pressures P (Pa).
/// Antisymmetric bitwise: swapping i and j negates u exactly and leaves the scalar
/// unchanged. Zero at r_vec = 0.
inline Vec3f pressure_pair_force(Vec3f r_vec, float h_i, float h_j, float V_i, float V_j, float P_i, float P_j) {
  const float r2 = dot(r_vec, r_vec);
  if (!(r2 > 0.0f)) return Vec3f{};
  const float r = std::sqrt(r2);
  return r_vec * (-1.0f / r) * pressure_pair_scalar(r, h_i, h_j, V_i, V_j, P_i, P_j);
}

/// Signed size a (N) of the cohesion pair force f_ij = a u (u the unit vector from i
/// towards j), eq. (8) with our symmetric density factor (see cohesion_pair_force):
///   a = k W_const(r, r_i + r_j) (rho_i + rho_j) / 2   (>= 0 for k >= 0: attraction),
/// r2 = r^2 (m^2), radii r (m), densities rho (kg/m^3), k (N m^6/kg). Symmetric bitwise.
inline float cohesion_pair_scalar(float r2, float r_i, float r_j, float rho_i, float rho_j, float k) {
  return k * cohesion_w_r2(r2, r_i + r_j) * (0.5f * (rho_i + rho_j));
}

/// Cohesive attraction on particle i towards neighbour j, eq. (8), in N:
///   f_ij = k W_const(|r_vec|, r_i + r_j) (rho_i + rho_j)/2 (x_j - x_i)/|x_j - x_i|,
/// constant kernel (cohesion_w_r2), r_vec = x_i - x_j (m), radii r (m), densities rho
/// (kg/m^3), k in N m^6/kg.
/// DEVIATION from the paper, which writes f_ij = k W(x_ij, r_i + r_j) rho_i: (a) that
/// has no direction, so we take the unit vector towards j (an attraction); (b) its rho_i
/// factor makes f_ij != -f_ji when rho_i != rho_j, so the pair would push the system's
/// centre of mass; the symmetric mean (rho_i + rho_j)/2 keeps the pair force
/// antisymmetric (momentum conserved) and equals rho_i for equal particles.
/// Zero for coincident particles (no direction) and outside r_i + r_j.
inline Vec3f cohesion_pair_force(Vec3f r_vec, float r_i, float r_j, float rho_i, float rho_j, float k) {
  const float r2 = dot(r_vec, r_vec);
  if (!(r2 > 0.0f)) return Vec3f{};
  return r_vec * (-1.0f / std::sqrt(r2)) * cohesion_pair_scalar(r2, r_i, r_j, rho_i, rho_j, k);
}

/// SPH vorticity confinement on particle i from the pair (i, j), eq. (7), in N, given the
/// unit vector u from i towards j (the direction N of eta):
///   f_ij = eps (N x omega_hat) rho_i,   N = eta/|eta|,   eta = p+ - x_i,
///   p+ = (m_i x_i + m_j x_j)/(m_i + m_j)  (the pair's mass centre).
/// eta = m_j/(m_i + m_j) (x_j - x_i) is parallel to x_j - x_i, so N = u is formed
/// directly (no rounding of p+). omega at p+ is interpolated as the mean of the
/// particles' vorticities (1/s) weighted like p+: (m_i omega_i + m_j omega_j)/(m_i + m_j),
/// then normalised (the paper's omega/|omega|). Magnitude eps rho_i |N x omega_hat|,
/// i.e. eps rho_i when omega is perpendicular to the pair axis.
/// Returns zero when |omega| <= omega_min (the caller skips coincident particles).
/// NOT antisymmetric in general: the pair shares omega_hat and has opposite N, so
/// f_ij + f_ji = eps (N x omega_hat)(rho_i - rho_j); it is a confinement force that spins
/// the pair about omega (in the sense of omega), not a momentum-conserving interaction.
inline Vec3f vorticity_pair_force_u(Vec3f u, float m_i, float m_j, Vec3f omega_i, Vec3f omega_j, float rho_i,
                                    float eps, float omega_min) {
  const float msum = m_i + m_j;
  const Vec3f omega = msum > 0.0f ? (omega_i * m_i + omega_j * m_j) / msum : (omega_i + omega_j) * 0.5f;
  const float len = length(omega);
  if (!(len > omega_min)) return Vec3f{};
  return cross(u, omega) * (eps * rho_i / len);
}

/// Eq. (7) as above from r_vec = x_i - x_j (m): N = -r_vec/|r_vec|.
inline Vec3f vorticity_pair_force(Vec3f r_vec, float m_i, float m_j, Vec3f omega_i, Vec3f omega_j, float rho_i,
                                  float eps, float omega_min) {
  const float r2 = dot(r_vec, r_vec);
  if (!(r2 > 0.0f)) return Vec3f{};
  return vorticity_pair_force_u(r_vec * (-1.0f / std::sqrt(r2)), m_i, m_j, omega_i, omega_j, rho_i, eps, omega_min);
}

// ---- launchers ------------------------------------------------------------------------

/// The neighbour query radius (m) that covers every interaction of the enabled terms:
/// support_scale * r_max (pressure, density, vorticity pairs |x_ij| < max(h_i, h_j)) and
/// 2 r_max (cohesion support r_i + r_j), r_max the largest radius in p. Build the
/// NeighborGrid with a cell size >= this so queries touch only 3x3x3 cells (queries are
/// exact for any cell size; a smaller one is only slower). 0 for an empty set.
float sph_interaction_radius(const BubbleParticles& p, const SphForceParams& prm);
/// The same radius from a known largest radius r_max (m): what sph_interaction_radius
/// returns for a set whose largest radius is r_max.
float sph_interaction_radius_for(float r_max, const SphForceParams& prm);

/// Adaptive-radius density and pressure (§3.2, Adams et al. 2007):
///   rho_i = sum_j m_j W_poly6(|x_i - x_j|, h_i), self term j = i included, h_i =
///   support_scale r_i;   P_i = pressure_k rho_i (eq. 4; stored even if pressure is off).
/// Writes p.density and p.pressure. grid must have been built from p's current positions.
void compute_sph_density(BubbleParticles& p, const NeighborGrid& grid, const SphForceParams& prm);

/// Sums the enabled pair forces on every particle i over its neighbours j != i within
/// sph_interaction_radius: pressure (eq. 4), cohesion (eq. 8) and vorticity confinement
/// (eq. 7, for pairs with |x_ij| < max(h_i, h_j)); coincident particles exert none.
/// Needs p.density and p.pressure from compute_sph_density. omega (1/s) is each
/// particle's vorticity (e.g. interpolated from the grid), omega.size() == p.size(); it
/// may be empty when vorticity is off.
/// Writes p.fx, fy, fz: replaces them (kOverwrite) or adds to them (kAdd).
void compute_sph_pair_forces(BubbleParticles& p, const NeighborGrid& grid, std::span<const Vec3f> omega,
                             const SphForceParams& prm, ForceWrite mode = ForceWrite::kOverwrite);

/// compute_sph_density followed by compute_sph_pair_forces (same arguments). Uncapped:
/// ignores max_neighbors (the reference for compute_sph_forces_sorted).
void compute_sph_forces(BubbleParticles& p, const NeighborGrid& grid, std::span<const Vec3f> omega,
                        const SphForceParams& prm, ForceWrite mode = ForceWrite::kOverwrite);

/// SIMD paths of compute_sph_forces_sorted's sweeps: the baseline (SSE2 on x86-64, else
/// scalar) and AVX2 (eight neighbours at a time, GCC builds on x86-64), which equals the
/// baseline bitwise (same float operations in the same order, no FMA).
enum class SphSimd { kBaseline = 0, kAvx2 = 1 };
/// The widest path this build and CPU run.
SphSimd sph_simd_available();
/// The path in use: the available one, or a narrower one forced by set_sph_simd.
SphSimd sph_simd_in_use();
/// Forces a path (clamped to the available one); nullopt restores the default. For tests
/// and benchmarks; process-wide.
void set_sph_simd(std::optional<SphSimd> s);

/// Scratch of compute_sph_forces_sorted, reused between calls (per sorted slot s).
struct SphSortedWork {
  std::vector<float> r, m, rho, pressure, volume;  ///< radius, mass, density, P, V = m/rho
  std::vector<float> h, inv_h, spiky;              ///< support s r, 1/h, 45/(pi h^4)
  std::vector<Vec3f> omega;                        ///< vorticity (1/s)
  std::vector<uint8_t> capped;                     ///< 1: slot s's neighbour list hit max_neighbors
  std::vector<uint32_t> others;                    ///< other particles in slot s's list (self excluded)
  std::vector<float> xyzm;                         ///< (x, y, z, m) of slot s at 4 s .. 4 s + 3
  /// Slot s's neighbour slots are lists[s / kBlock][list_begin[s], list_end[s]).
  std::vector<uint32_t> list_begin, list_end;
  /// Per block of kBlock slots: the neighbour slots of its particles, in slot order
  /// (storage only grows; entries past the block's last list_end are stale).
  std::vector<std::vector<uint32_t>> lists;
  static constexpr uint32_t kBlock = 512;  ///< slots per list block (one task each)
  /// What a neighbour contributes to a pair term, one cache line per slot (four 16-byte
  /// groups, loaded as 4-wide vectors and transposed for 4 neighbours at a time; pad0/1 0).
  struct alignas(64) PairSlot {
    float x, y, z, r, h, inv_h, spiky, volume, pressure, rho, m, wx, wy, wz, pad0, pad1;
  };
  std::vector<PairSlot> pair;  ///< per slot, filled after the density
};

/// The same density, pressure and pair forces as compute_sph_forces (same terms summed in
/// the same order when no particle reaches prm.max_neighbors), evaluated in the grid's
/// sorted-slot order with every per-particle input first gathered into slot order (work),
/// so the sweeps read memory almost sequentially. One candidate scan per particle builds
/// its neighbour list (every particle within radius, self included, in the visit order
/// of NeighborGrid::for_each_neighbor; at most prm.max_neighbors others: the first ones
/// in that order) and sums the density over the list entries within h_i; the pair forces
/// then run over the lists. The lists are built per block of slots, so their layout does
/// not depend on the schedule.
/// Rounding: every density term m_j W is the reference's, but the terms are summed four
/// at a time (SSE2: two double accumulators of two lanes), so densities equal those of
/// compute_sph_density to the float rounding of a double sum (at most 1 ulp; in practice
/// bitwise). In the pair terms the divisions of the reference kernels are hoisted or
/// shared (1/h and 45/(pi h^4) per particle, omega_hat from the unnormalised
/// mass-weighted sum), 1/r, 1/|W| and 1/(r_i + r_j)^3 come from SSE rsqrt/rcp estimates
/// refined by one Newton step, four neighbours at a time: forces agree with
/// compute_sph_pair_forces to a few ulp per pair term, not bitwise. Pairs closer than
/// 1.1e-19 m (squared distance below the smallest normal float) count as coincident.
/// Results are deterministic (fixed evaluation and summation order for any thread count).
/// radius (m) is the pair query radius, >= sph_interaction_radius(p, prm) (a larger one
/// adds only exact zeros); pass a cached value to skip the O(n) scan, or <= 0 to compute
/// it. When others is not empty (size p.size()), others[n] = number of OTHER particles
/// within radius of particle n (coincident ones included, counted up to the cap): 0 marks
/// a lone bubble (§4.3). Returns the number of particles whose list the cap truncated.
size_t compute_sph_forces_sorted(BubbleParticles& p, const NeighborGrid& grid, std::span<const Vec3f> omega,
                                 const SphForceParams& prm, ForceWrite mode, SphSortedWork& work, float radius = 0.0f,
                                 std::span<uint32_t> others = {});

// ---- calibration ------------------------------------------------------------------------

/// The cohesion_k (N m^6/kg) at which two isolated equal particles of radius r (m) and
/// mass m (kg) at distance d (m, 0 < d < min(2r, support_scale r)) feel no net force:
/// the pressure repulsion of eq. (4) equals the attraction of eq. (8). With rho =
/// m (W6(0,h) + W6(d,h)), V = m/rho, h = support_scale r:
///   2 k_P m^2 / rho |grad W_spiky(d, h)| = k_c * 3/(4 pi (2r)^3) * rho.
/// Hong et al. chose the constant kernel "to make it easy to establish a force that
/// balances the pressure forces" (§4.2). Evaluated in double.
double cohesion_k_for_balance(double r, double m, double d, const SphForceParams& prm);

}  // namespace bubbles
