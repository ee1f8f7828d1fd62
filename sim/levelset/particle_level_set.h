#pragma once
/// The hybrid particle level set of Enright, Fedkiw, Ferziger & Mitchell 2002 (JCP
/// 183:83-116, "A hybrid particle level set method for improved interface capturing"):
/// massless marker particles of both signs near the interface, advected with the flow,
/// that repair the level set where it has lost resolution.
///
/// Sign convention: a particle's sign s is that of the side it marks: s = -1 in water
/// (phi < 0), s = +1 in air. A particle is "escaped" when it sits on the wrong side of the
/// interface: s * phi(x_p) < -r_p.
#include <cstdint>
#include <utility>
#include <algorithm>
#include <vector>
#include "sim/core/parallel.h"
#include "sim/grid/mac_grid.h"

namespace bubbles {

/// A particle found on the wrong side of the interface (world m, radius m, sign +-1).
struct EscapedParticle {
  Vec3f position;
  float radius = 0;
  int sign = 0;
};

/// Tunables of the method, in cells, with Enright et al.'s published values.
struct PlsParams {
  float band_cells = 3.0f;      ///< b_max: particles are seeded where |phi| < 3 dx
  float r_min_cells = 0.1f;     ///< r_min = b_min = 0.1 dx
  float r_max_cells = 0.5f;     ///< r_max = 0.5 dx
  int attraction_iterations = 15;  ///< tries of the attraction step before a seed is dropped
  float escape_factor = 1.5f;   ///< escaped(): s * phi(x_p) < -escape_factor * r_p
  /// Whether escaped air (+) particles correct the level set. True for two-sided flows
  /// (the validation cases, two-phase). Off for free-surface water: the air velocity is
  /// only extrapolated, so an air particle carried into water is no evidence of air and
  /// would carve water away; it stays an escaped particle, which the bubbles turn into
  /// an SPH bubble (Hong et al. 2008, §3).
  bool air_particles_correct = true;
  /// Whether particles that advection carries out of the domain are removed (true) or
  /// clamped onto the wall (false).
  bool drop_particles_leaving_domain = true;
};

/// The Pcg32 seed of (re)seeding number `generation` of a set seeded with `seed`: the
/// SplitMix64 finaliser of seed ^ finaliser(generation). Each (cell, sign) bucket b then
/// draws from Pcg32(pls_rng_seed(seed, generation), b) (also the device reseed's key).
uint64_t pls_rng_seed(uint64_t seed, uint64_t generation);

/// Particles of both signs in SoA storage, seeded in the band around phi's zero level.
/// Every operation is deterministic for a given seed, independent of the thread count:
/// new particles draw from a Pcg32 keyed by (seed, generation, cell, sign), and
/// per-particle work writes only that particle.
class ParticleLevelSet {
 public:
  /// Everything a checkpoint needs: positions (world m), radii (m), signs (+-1), the
  /// seed and the count of (re)seedings so far.
  struct State {
    std::vector<float> x, y, z, radius;
    std::vector<int8_t> sign;
    uint64_t seed = 0;
    uint64_t generation = 0;
  };

  /// `particles_per_cell`: particles of each sign placed in every band cell that touches
  /// that sign's side (Enright et al. use 16 in 2D, 64 in 3D in all).
  ParticleLevelSet(const GridDesc& g, int particles_per_cell, uint64_t seed, PlsParams params = {});

  /// Drops all particles and seeds new ones from phi (m, cell-centred): in each cell with
  /// s*phi_c in (-half cell diagonal, band) particles_per_cell of sign s, placed uniformly,
  /// attracted to a random level phi_goal = s * U[r_min, band] by
  /// x <- x + lambda (phi_goal - phi(x)) N(x), lambda = 1, 1/2, ... per try (Enright et
  /// al. 2002, particle initialisation); radius = clamp(s*phi(x_p), r_min, r_max). Seeds
  /// that never land in [r_min, band] on their side are dropped.
  void seed(const Array3f& phi);

  /// Moves every particle through the grid velocity (m/s) for dt (s): Ralston's RK3,
  /// trilinear velocity (sample_velocity). Positions are clamped to the domain.
  void advect(const MacVelocity& vel, float dt);
  /// Same, through an analytic field velocity(Vec3f world m, float t s) -> Vec3f m/s from
  /// time t to t + dt (the validation cases).
  template <class F>
  void advect(F&& velocity, float t, float dt);

  /// Error correction (Enright et al. 2002, error correction of the level set): every
  /// escaped particle (s*phi(x_p) < -r_p) defines the sphere level set
  /// phi_p(x) = s (r_p - |x - x_p|) on the 8 cell centres around it; phi+ = max(phi, phi_p)
  /// over positive escaped particles, phi- = min(phi, phi_p) over negative ones, and
  /// phi = phi+ where |phi+| <= |phi-|, else phi-. Returns how many particles corrected.
  int correct(Array3f& phi) const;

  /// Radius adjustment (Enright et al.): r_p = clamp(s*phi(x_p), r_min, r_max).
  void adjust_radii(const Array3f& phi);

  /// Reseeding (Enright et al.): removes particles with |phi(x_p)| > band + half a cell
  /// diagonal, trims seeding cells holding more than particles_per_cell of a sign (the
  /// ones deepest inside their side go; escaped particles are kept), tops up seeding
  /// cells holding fewer, then orders particles by cell.
  void reseed(const Array3f& phi);

  /// Particles more than escape_factor radii on the wrong side: s*phi(x_p) < -1.5 r_p.
  /// Call after correct(); order is storage order.
  std::vector<EscapedParticle> escaped(const Array3f& phi) const;
  /// The escaped particles of sign `sign` (+1 air, -1 water), removed from the set.
  std::vector<EscapedParticle> take_escaped(const Array3f& phi, int sign);

  /// Number of particles.
  size_t size() const { return s_.x.size(); }
  /// World position (m) of particle n.
  Vec3f position(size_t n) const { return {s_.x[n], s_.y[n], s_.z[n]}; }
  const std::vector<float>& x() const { return s_.x; }
  const std::vector<float>& y() const { return s_.y; }
  const std::vector<float>& z() const { return s_.z; }
  const std::vector<float>& radius() const { return s_.radius; }
  const std::vector<int8_t>& sign() const { return s_.sign; }
  const GridDesc& grid() const { return grid_; }
  int particles_per_cell() const { return ppc_; }
  const PlsParams& params() const { return params_; }

  /// Checkpointing: the full state, and its restoration (same grid and settings).
  const State& state() const { return s_; }
  void restore(State s) { s_ = std::move(s); }

 private:
  /// Clamps world point p (m) into the domain box; inactive axes stay where they are.
  Vec3f clamp_to_domain(Vec3f p) const;
  /// Appends need[2*cell + (s > 0)] new particles per cell and sign (see seed()).
  void add_particles(const Array3f& phi, const std::vector<uint16_t>& need);
  /// True when cell (i,j,k) with centre value phi_c (m) is a seeding cell for sign s.
  bool seeding_cell(float phi_c, int s) const;
  /// (key << 32 | particle index) sorted, key = the holding cell's index, or its
  /// (cell, sign) bucket 2*cell + (s > 0) when by_sign.
  std::vector<uint64_t> sorted_keys(bool by_sign) const;
  /// Stable reorder of the particles by the index of the cell holding them.
  void sort_by_cell();
  /// 1 for each particle of sign `sign` (0 = both) escaped by more than escape_factor radii.
  std::vector<uint8_t> escaped_flags(const Array3f& phi, int sign) const;
  /// Keeps particles whose keep[n] != 0, in order.
  void compact(const std::vector<uint8_t>& keep);

  GridDesc grid_;
  int ppc_;
  PlsParams params_;
  bool active_[3];
  float half_diagonal_;  ///< m: half the diagonal of a cell over the active axes
  State s_;
};

template <class F>
void ParticleLevelSet::advect(F&& velocity, float t, float dt) {
  const Vec3f keep(active_[0] ? 1.0f : 0.0f, active_[1] ? 1.0f : 0.0f, active_[2] ? 1.0f : 0.0f);
  std::vector<uint8_t> inside(size(), 1);
  parallel_for(int64_t(size()), [&](int64_t m) {
    const size_t n = size_t(m);
    const Vec3f x0 = position(n);
    // Ralston's third-order Runge-Kutta (as in Bridson, "Fluid Simulation for CG").
    const Vec3f k1 = velocity(x0, t) * keep;
    const Vec3f k2 = velocity(x0 + k1 * (0.5f * dt), t + 0.5f * dt) * keep;
    const Vec3f k3 = velocity(x0 + k2 * (0.75f * dt), t + 0.75f * dt) * keep;
    const Vec3f x = x0 + (k1 * 2.0f + k2 * 3.0f + k3 * 4.0f) * (dt / 9.0f);
    const Vec3f x1 = clamp_to_domain(x);
    inside[n] = x1 == x ? 1 : 0;
    s_.x[n] = x1.x;
    s_.y[n] = x1.y;
    s_.z[n] = x1.z;
  });
  // A particle carried out of the domain is dropped: through an open wall it has left;
  // through a closed wall (an overshoot of the interpolated velocity, which is 0 only on
  // the wall) it would sit clamped on the wall and, once escaped, keep re-creating water
  // there.
  if (params_.drop_particles_leaving_domain && std::find(inside.begin(), inside.end(), 0) != inside.end())
    compact(inside);
}

}  // namespace bubbles
