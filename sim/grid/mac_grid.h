#pragma once
/// MAC (staggered) grid geometry and velocity storage.
///
/// Index spaces used throughout sim/:
///  - world: metres.
///  - cell (i,j,k): centre at origin + (i+0.5, j+0.5, k+0.5)*dx; level set, pressure, masks.
///  - face of axis a: u-face (i,j,k) sits at origin + (i, j+0.5, k+0.5)*dx and separates
///    cells (i-1,j,k) and (i,j,k). Component arrays have one extra layer along their axis.
#include <array>
#include <cstdint>
#include "sim/core/array3.h"
#include "sim/core/vec.h"

namespace bubbles {

/// Cubic-cell grid: `res` cells, spacing `dx` (m), `origin` = world min corner (m).
struct GridDesc {
  Vec3i res{};
  float dx = 1.0f;
  Vec3f origin{};

  /// World position (m) of the centre of cell (i,j,k).
  Vec3f cell_center(int i, int j, int k) const {
    return origin + Vec3f(float(i) + 0.5f, float(j) + 0.5f, float(k) + 0.5f) * dx;
  }
  /// World position (m) of face (i,j,k) of axis a.
  Vec3f face_center(int a, int i, int j, int k) const {
    Vec3f p = cell_center(i, j, k);
    p[a] -= 0.5f * dx;
    return p;
  }
  /// Continuous cell-index coordinates of a world point (cell centres at integers).
  Vec3f to_cell_space(const Vec3f& p) const { return (p - origin) / dx - Vec3f(0.5f); }
  /// Size of the component array of axis a: res + 1 along a.
  Vec3i face_res(int a) const { return res + axis_offset(a); }
  /// World extent (m) of the domain.
  Vec3f extent() const { return Vec3f(float(res.x), float(res.y), float(res.z)) * dx; }
  float cell_volume() const { return dx * dx * dx; }
};

/// Staggered velocity (m/s): comp[a] holds the a-component on faces of axis a.
struct MacVelocity {
  std::array<Array3f, 3> comp;

  MacVelocity() = default;
  explicit MacVelocity(const GridDesc& g) { resize(g); }
  void resize(const GridDesc& g) {
    for (int a = 0; a < 3; ++a) comp[a].resize(g.face_res(a), 0.0f);
  }
  void fill(float v) { for (auto& c : comp) c.fill(v); }
  Array3f& operator[](int a) { return comp[a]; }
  const Array3f& operator[](int a) const { return comp[a]; }
};

/// Walls, in the order -x, +x, -y, +y, -z, +z.
enum class WallType : uint8_t {
  Closed,  ///< solid wall: no flow through it (free slip: no shear stress)
  Open,    ///< open to air: pressure 0 outside, fluid may leave
  NoSlip   ///< solid wall: no flow through it and zero tangential velocity (viscosity)
};
/// True for walls fluid cannot cross (Closed and NoSlip).
inline constexpr bool wall_is_solid(WallType w) { return w != WallType::Open; }
/// Index of the wall on side `side` (0 = min, 1 = max) of axis a.
inline constexpr int wall_index(int a, int side) { return 2 * a + side; }

/// Static solid boundary: domain walls plus voxelised obstacles.
struct SolidBoundary {
  std::array<WallType, 6> walls{WallType::Closed, WallType::Closed, WallType::Closed,
                                WallType::Closed, WallType::Closed, WallType::Closed};
  Array3u8 solid;  ///< cell-centred: 1 where a cell is inside an obstacle

  bool cell_solid(int i, int j, int k) const { return solid.count() != 0 && solid(i, j, k) != 0; }
  /// True when face (i,j,k) of axis a is blocked (a closed wall or next to an obstacle
  /// cell); its velocity is then the solid's, 0 for static solids.
  bool face_blocked(const GridDesc& g, int a, int i, int j, int k) const {
    const int n = a == 0 ? i : (a == 1 ? j : k);
    if (n == 0) return wall_is_solid(walls[wall_index(a, 0)]);
    if (n == g.res[a]) return wall_is_solid(walls[wall_index(a, 1)]);
    const Vec3i o = axis_offset(a);
    return cell_solid(i, j, k) || cell_solid(i - o.x, j - o.y, k - o.z);
  }
};

/// The 8 values and weights of a trilinear sample at continuous cell-space point c of
/// an array (clamped to the array). Shared by every interpolating kernel.
struct TrilinearStencil {
  float v[8];          ///< values at (i|i1, j|j1, k|k1), x fastest
  float tx, ty, tz;    ///< weights of the upper neighbours along x, y, z

  TrilinearStencil(const Array3f& f, Vec3f c) {
    const Vec3i n = f.size();
    // fmin/fmax (not comparisons) so that a NaN coordinate clamps to the grid instead of
    // indexing out of bounds; the NaN itself is caught by the driver's finiteness check.
    const float fx = std::fmin(std::fmax(c.x, 0.0f), float(n.x - 1)), fy = std::fmin(std::fmax(c.y, 0.0f), float(n.y - 1)),
                fz = std::fmin(std::fmax(c.z, 0.0f), float(n.z - 1));
    const int i = std::min(int(fx), std::max(n.x - 2, 0)), j = std::min(int(fy), std::max(n.y - 2, 0)),
              k = std::min(int(fz), std::max(n.z - 2, 0));
    const int i1 = std::min(i + 1, n.x - 1), j1 = std::min(j + 1, n.y - 1), k1 = std::min(k + 1, n.z - 1);
    tx = fx - float(i), ty = fy - float(j), tz = fz - float(k);
    v[0] = f(i, j, k), v[1] = f(i1, j, k), v[2] = f(i, j1, k), v[3] = f(i1, j1, k);
    v[4] = f(i, j, k1), v[5] = f(i1, j, k1), v[6] = f(i, j1, k1), v[7] = f(i1, j1, k1);
  }
  /// The interpolated value: along x, then y, then z.
  float value() const {
    auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
    return lerp(lerp(lerp(v[0], v[1], tx), lerp(v[2], v[3], tx), ty),
                lerp(lerp(v[4], v[5], tx), lerp(v[6], v[7], tx), ty), tz);
  }
};

/// Trilinear sample of a cell-centred field at continuous cell-space point c (clamped).
inline float sample_cell_space(const Array3f& f, Vec3f c) { return TrilinearStencil(f, c).value(); }

/// Trilinear sample of a cell-centred field at world point p (m), clamped to the grid.
inline float sample_cell(const GridDesc& g, const Array3f& f, const Vec3f& p) {
  return sample_cell_space(f, g.to_cell_space(p));
}

/// Trilinear sample of velocity component a at world point p (m), clamped to the grid.
inline float sample_face(const GridDesc& g, const Array3f& comp, int a, const Vec3f& p) {
  Vec3f c = g.to_cell_space(p);
  c[a] += 0.5f;  // faces of axis a sit half a cell lower along a
  return sample_cell_space(comp, c);
}

/// Velocity (m/s) at world point p, each component interpolated from its faces.
inline Vec3f sample_velocity(const GridDesc& g, const MacVelocity& u, const Vec3f& p) {
  return {sample_face(g, u[0], 0, p), sample_face(g, u[1], 1, p), sample_face(g, u[2], 2, p)};
}

/// Velocity (m/s) at the centre of cell (i,j,k): average of its two faces per axis.
inline Vec3f cell_velocity(const MacVelocity& u, int i, int j, int k) {
  return {0.5f * (u[0](i, j, k) + u[0](i + 1, j, k)), 0.5f * (u[1](i, j, k) + u[1](i, j + 1, k)),
          0.5f * (u[2](i, j, k) + u[2](i, j, k + 1))};
}

}  // namespace bubbles
