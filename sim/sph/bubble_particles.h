#pragma once
/// SPH bubble particles (Hong et al. 2008, §3.2) in structure-of-arrays storage: one
/// float array per component, all of length size(), indexed by particle n in [0, size()).
/// The layout maps one to one onto GPU storage buffers.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>
#include "sim/core/vec.h"

namespace bubbles {

/// Mass (kg) of a spherical bubble of radius r (m) filled with air of density rho_air
/// (kg/m^3): m = rho_air * 4/3 pi r^3. Hong et al. 2008, §3.2: "the mass m_i is
/// proportional to r_i^3".
inline float mass_for_radius(float r, float rho_air) {
  return float(double(rho_air) * (4.0 / 3.0) * 3.14159265358979323846 * double(r) * r * r);
}

/// The bubble particle set. The arrays are public (plain SoA, as a GPU buffer set); the
/// invariant is that all of them have the same length. Use add / remove_if / clear to
/// change the count.
struct BubbleParticles {
  std::vector<float> x, y, z;      ///< position (world m)
  std::vector<float> vx, vy, vz;   ///< velocity (m/s)
  std::vector<float> radius;       ///< bubble radius r_i (m)
  std::vector<float> mass;         ///< mass m_i (kg), proportional to r_i^3
  std::vector<float> density;      ///< SPH density rho_i = sum_j m_j W(x_ij, r_i) (kg/m^3)
  std::vector<float> pressure;     ///< pressure P_i = k rho_i (Pa, Hong et al. 2008, eq. 4)
  std::vector<float> fx, fy, fz;   ///< accumulated force (N)

  /// Number of particles.
  size_t size() const { return x.size(); }
  /// True when there are no particles.
  bool empty() const { return x.empty(); }
  /// Reserves room for n particles in every array.
  void reserve(size_t n);
  /// Removes every particle (capacity is kept).
  void clear();
  /// Appends a particle at pos (world m) with velocity vel (m/s), radius (m) and mass
  /// (kg); density, pressure and force start at zero. Returns its index.
  size_t add(Vec3f pos, Vec3f vel, float radius, float mass);
  /// Stable compaction: removes every particle n with remove[n] != 0 and keeps the
  /// survivors in their original relative order. remove.size() must equal size().
  /// Returns the number of particles removed.
  size_t remove_if(std::span<const uint8_t> remove);
  /// Permutes the particles: new particle n is old particle order[n]. order must be a
  /// permutation of [0, size()), e.g. NeighborGrid::sorted_indices() to store particles
  /// cell by cell (neighbour sweeps then read memory almost sequentially).
  void reorder(std::span<const uint32_t> order);

  /// Position of particle n (world m).
  Vec3f position(size_t n) const { return {x[n], y[n], z[n]}; }
  /// Velocity of particle n (m/s).
  Vec3f velocity(size_t n) const { return {vx[n], vy[n], vz[n]}; }
  /// Force on particle n (N).
  Vec3f force(size_t n) const { return {fx[n], fy[n], fz[n]}; }
  /// Sets the position of particle n (world m).
  void set_position(size_t n, Vec3f p) { x[n] = p.x; y[n] = p.y; z[n] = p.z; }
  /// Sets the velocity of particle n (m/s).
  void set_velocity(size_t n, Vec3f v) { vx[n] = v.x; vy[n] = v.y; vz[n] = v.z; }
  /// Sets the force on particle n (N).
  void set_force(size_t n, Vec3f f) { fx[n] = f.x; fy[n] = f.y; fz[n] = f.z; }
};

}  // namespace bubbles
