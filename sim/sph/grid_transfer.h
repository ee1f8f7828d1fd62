#pragma once
/// Grid <-> bubble transfers of the two-way coupling (Hong et al. 2008, §3.3).
///
///  - Grid -> particle: the velocity u_i and vorticity omega_i = curl u at each bubble
///    position p_i, the inputs of drag, eq. (5), and lift, eq. (6).
///  - Particle -> grid: the reactions of those forces "distributed across a number of
///    adjacent nodes" (§3.3): each particle's impulse is spread onto the MAC faces with the
///    same trilinear weights that interpolate u (the transpose of interpolation), summed
///    over the SPH substeps, and turned into face accelerations once per grid step
///    ("stored separately and only added to the right-hand side of Equation (1) once per
///    grid simulation time step").
///
/// Index spaces: positions are world metres; velocity and impulse fields live on the MAC
/// faces of a GridDesc (u-face (i,j,k) at origin + (i, j+.5, k+.5) dx, see mac_grid.h);
/// the vorticity field is cell-centred.
#include <array>
#include <cstdint>
#include <span>
#include <vector>
#include "sim/core/array3.h"
#include "sim/core/vec.h"
#include "sim/grid/mac_grid.h"
#include "sim/sph/bubble_particles.h"
#include "sim/sph/corner_stencil.h"

namespace bubbles {

// ---------------------------------------------------------------------------------------
// Kernels (pure, per point)

/// The 8 faces and trilinear weights with which sample_face() interpolates velocity
/// component a at a world point (clamped to the face array exactly as TrilinearStencil).
/// Face indices are in the index space of comp[a] (size GridDesc::face_res(a)).
struct FaceStencil {
  int i[2], j[2], k[2];  ///< lower/upper face index per axis (equal when the array is 1 thick)
  float t[3];            ///< weight of the upper index along x, y, z, in [0, 1]

  /// Weight (double, the 8 sum to 1 to double rounding) of corner c = bx + 2 by + 4 bz.
  double weight(int c) const {
    const double wx = (c & 1) ? double(t[0]) : 1.0 - double(t[0]);
    const double wy = (c & 2) ? double(t[1]) : 1.0 - double(t[1]);
    const double wz = (c & 4) ? double(t[2]) : 1.0 - double(t[2]);
    return wx * wy * wz;
  }
  /// Face index (i,j,k) of corner c = bx + 2 by + 4 bz.
  Vec3i corner(int c) const { return {i[c & 1], j[(c >> 1) & 1], k[(c >> 2) & 1]}; }
};

/// Stencil of velocity component a at continuous cell-space point c (GridDesc::to_cell_space
/// of the world point; cell centres at integers). Same clamping and index choice as
/// TrilinearStencil, so sum_c weight(c) * comp[a](corner(c)) == sample_face() to rounding.
inline FaceStencil face_stencil_cell_space(const GridDesc& g, int a, Vec3f c) {
  c[a] += 0.5f;  // faces of axis a sit half a cell lower along a
  const Vec3i n = g.face_res(a);
  FaceStencil s;
  int* idx[3] = {s.i, s.j, s.k};
  for (int b = 0; b < 3; ++b) {
    // Same as TrilinearStencil's fmin(fmax(c, 0), n - 1), NaN -> 0 included, without the
    // libm calls.
    const float hi = float(n[b] - 1);
    float f = c[b] > 0.0f ? c[b] : 0.0f;
    f = f < hi ? f : hi;
    const int lo = std::min(int(f), std::max(n[b] - 2, 0));
    idx[b][0] = lo;
    idx[b][1] = std::min(lo + 1, n[b] - 1);
    s.t[b] = f - float(lo);
  }
  return s;
}

/// Stencil of velocity component a at world point p (m), see face_stencil_cell_space().
inline FaceStencil face_stencil(const GridDesc& g, int a, Vec3f p) {
  return face_stencil_cell_space(g, a, g.to_cell_space(p));
}

/// Vorticity omega = curl u (1/s) at the centre of cell (i,j,k): central differences of
/// the cell-centred velocities (each the average of its two faces), one-sided at the
/// domain border, zero along an axis that is one cell thick. Exact for linear fields.
/// Cell-centred curl as in Fedkiw, Stam & Jensen 2001, §3.3 (vorticity confinement).
/// A slab grid (res.z == 1) is 2-D flow: omega_x = omega_y = 0, only omega_z.
Vec3f cell_vorticity(const GridDesc& g, const MacVelocity& u, int i, int j, int k);

// ---------------------------------------------------------------------------------------
// Grid -> particle (launchers, parallel over particles / cells)

/// u_at[n] = sample_velocity(g, u, p_n) (m/s) for every bubble n (trilinear per component
/// from the MAC faces; positions outside the domain clamp). Resizes u_at to p.size().
void interpolate_velocity(const GridDesc& g, const MacVelocity& u, const BubbleParticles& p,
                          std::vector<Vec3f>& u_at);

/// Same as interpolate_velocity, with the bubbles visited in the given order (a
/// permutation of [0, p.size()), e.g. NeighborGrid::sorted_indices(), so that
/// neighbouring bubbles read neighbouring faces). Results are identical.
void interpolate_velocity(const GridDesc& g, const MacVelocity& u, const BubbleParticles& p,
                          std::vector<Vec3f>& u_at, std::span<const uint32_t> order);

/// Cell-centred vorticity omega = curl u (1/s) of the whole grid, see cell_vorticity().
/// Resizes each omega[a] to g.res.
void compute_vorticity(const GridDesc& g, const MacVelocity& u, std::array<Array3f, 3>& omega);

/// Same, but only in the cells [lo, hi] (inclusive, clamped to the grid); the other
/// cells keep whatever they held (zero after a resize). Every cell a trilinear sample at
/// a point p reads lies in [floor(c) , floor(c) + 1] of c = to_cell_space(p), so
/// lo = cell of (box min) - 1, hi = cell of (box max) + 1 covers every sample in a box.
void compute_vorticity(const GridDesc& g, const MacVelocity& u, std::array<Array3f, 3>& omega, Vec3i lo, Vec3i hi);

/// Trilinear samples of the three cell-centred vorticity components (1/s) at cell-space
/// point c (GridDesc::to_cell_space): bitwise {sample_cell_space(omega[0], c), ...} (same
/// clamps, NaN -> 0, same lerp order as TrilinearStencil) with one stencil for the three
/// fields and no libm calls.
inline Vec3f sample_vorticity_cell_space(const std::array<Array3f, 3>& omega, Vec3f c) {
  const CornerStencil st = corner_stencil(omega[0].size(), c);
  return {st.value(omega[0].data()), st.value(omega[1].data()), st.value(omega[2].data())};
}

/// w_at[n] = trilinear sample (sample_cell, clamped) of the cell-centred vorticity omega
/// (1/s) at bubble n, the omega_i of eq. (6). Resizes w_at to p.size().
void interpolate_vorticity(const GridDesc& g, const std::array<Array3f, 3>& omega, const BubbleParticles& p,
                           std::vector<Vec3f>& w_at);
/// Same, visiting the bubbles in the given order (see interpolate_velocity). Identical results.
void interpolate_vorticity(const GridDesc& g, const std::array<Array3f, 3>& omega, const BubbleParticles& p,
                           std::vector<Vec3f>& w_at, std::span<const uint32_t> order);

// ---------------------------------------------------------------------------------------
// Particle -> grid

/// Accumulates the bubbles' reaction impulses (N s) on the MAC faces over the SPH
/// substeps of one grid step, then hands them to the grid once (Hong et al. 2008, §3.3).
///
/// Driver use per grid step:  reset();  after every substep add_impulses(p, F, dt_sub);
/// then apply_to(sim.external_acceleration(), dt_grid, rho). A one-off impulse (e.g. a
/// popping bubble, §3.3) is added as force = impulse (N s) with dt = 1. With nothing
/// dropped, sum_f a_f rho dx^3 dt_grid == particle_impulse() (momentum is conserved).
///
/// Spreading: particle impulse J = F dt goes to the 8 faces of each component's
/// interpolation stencil with the trilinear weights w_c (the exact transpose of
/// interpolate_velocity when no face is blocked). Blocked faces
/// (SolidBoundary::face_blocked) get nothing: their weight is redistributed by
/// renormalising the weights over the unblocked faces of the stencil, w_c / sum_unblocked,
/// which conserves the impulse. When every face with nonzero weight is blocked (a particle
/// exactly on a closed wall, or clamped onto it from outside the domain) the impulse is
/// shared equally among the stencil's unblocked faces. Only when all 8 faces are blocked
/// (a particle inside an obstacle, or the z component in a slab with closed z walls) is
/// that component dropped; its sum is reported by dropped_impulse().
///
/// Determinism: particles are bucketed (stable counting sort) by the tile of kTile^3
/// cells holding their base cell (every face they touch lies in the 3x3x3 block around
/// it); tiles are processed in 8 colour passes (tile coordinates mod 2), tiles of one
/// colour in parallel (their faces are disjoint), particles of a tile serially in
/// ascending index. Every face therefore receives its terms in one fixed order: bitwise
/// identical results for any thread count, without atomics. Face impulses are
/// accumulated in double.
class ReactionAccumulator {
 public:
  ReactionAccumulator() = default;
  /// See configure().
  ReactionAccumulator(const GridDesc& g, const SolidBoundary* solid) { configure(g, solid); }

  /// Sets the grid and the solid boundary (nullptr: no face is blocked) and zeroes the
  /// accumulator. The blocked faces are cached (1 byte per face): call again when the
  /// solid changes.
  void configure(const GridDesc& g, const SolidBoundary* solid);
  /// Zeroes the face impulses and the totals (call at the start of every grid step). Only
  /// the faces the particles added since the last reset can have reached are visited.
  void reset();

  /// Adds impulses force[n] * dt (N * s) of bubbles at positions (x[n], y[n], z[n]) (world
  /// m, clamped to the grid). force[n] is the REACTION on the water (N), i.e. minus the
  /// drag + lift the bubble felt. All spans have the same length.
  void add_impulses(std::span<const float> x, std::span<const float> y, std::span<const float> z,
                    std::span<const Vec3f> force, float dt);
  /// Same, at the positions of the bubbles p (force.size() == p.size()).
  void add_impulses(const BubbleParticles& p, std::span<const Vec3f> force, float dt);

  /// Adds the accumulated impulses to a as face accelerations (m/s^2):
  /// a_f += J_f / (rho * dx^3 * dt_grid), rho (kg/m^3) the fluid density (e.g. water),
  /// dt_grid (s) the grid step the impulses belong to. a must be sized for the grid.
  void apply_to(MacVelocity& a, float dt_grid, float rho) const;
  /// Same with a density per face (kg/m^3, two-phase: face_rho sized like a). Faces with
  /// face_rho <= 0 (or NaN) receive nothing; returns the impulse (N s, per component) of
  /// such faces that was therefore not applied (zero when every density is positive).
  std::array<double, 3> apply_to(MacVelocity& a, float dt_grid, const MacVelocity& face_rho) const;

  /// Accumulated impulse (N s) on the faces of axis a, index space of MacVelocity::comp[a].
  const std::vector<double>& face_impulse(int a) const { return impulse_[size_t(a)]; }
  /// Sum of force * dt over every particle added since reset() (N s, per component).
  const std::array<double, 3>& particle_impulse() const { return particle_total_; }
  /// False while every face impulse is still exactly +0 since reset()/configure() (no
  /// add_impulses with a particle since); true after one (even if its impulses were 0).
  bool deposited() const { return deposited_; }
  /// Part of particle_impulse() that was dropped because all 8 faces of the stencil were
  /// blocked (N s, per component). Deposited = particle_impulse - dropped.
  const std::array<double, 3>& dropped_impulse() const { return dropped_total_; }
  /// The grid the accumulator was configured for.
  const GridDesc& grid() const { return grid_; }

 private:
  GridDesc grid_{};
  std::array<std::vector<uint8_t>, 3> blocked_;         // per face of axis a: 1 = blocked; empty: none
  std::array<bool, 3> interior_blocked_{};              // a blocked face of axis a off its two walls
  std::array<std::vector<double>, 3> impulse_;          // per face of axis a: N s
  std::array<double, 3> particle_total_{}, dropped_total_{};
  bool deposited_ = false;
  // Tiles (inclusive) holding the base cell of any particle added since reset(): every
  // nonzero face lies within one cell of them, so reset() and apply_to() visit only
  // those faces (touched_faces), not the whole grid.
  Vec3i touched_lo_{}, touched_hi_{};
  // Faces of axis a (inclusive index box) that may hold a nonzero impulse.
  void touched_faces(int a, Vec3i& lo, Vec3i& hi) const;
  // Calls f(first face index, count) for each x-row of the touched faces of axis a, in
  // parallel over rows.
  template <class F>
  void for_touched_rows(int a, F&& f) const;
  /// Edge of a scatter tile (cells); >= 2 keeps same-colour tiles' faces disjoint.
  static constexpr int kTile = 8;
  struct TileTotals {
    std::array<double, 3> particle{}, dropped{};
  };
  Vec3i tile_dims_{1, 1, 1};
  // Scratch reused between calls.
  std::vector<uint32_t> tile_of_;                      // per particle: tile index
  std::vector<uint32_t> tile_start_, cursor_, order_;  // counting sort by tile
  std::vector<uint32_t> colour_start_, colour_tiles_;  // occupied tiles grouped by colour
  std::vector<TileTotals> tile_totals_;                // per occupied tile, colour order
};

}  // namespace bubbles
