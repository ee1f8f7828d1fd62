#include "sim/sph/grid_transfer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include "sim/core/error.h"
#include "sim/core/parallel.h"
#include "sim/sph/corner_stencil.h"

namespace bubbles {

namespace {

// Cell-centred velocity component a of cell (i,j,k): mean of its two faces.
inline float centred(const MacVelocity& u, int a, int i, int j, int k) {
  const Vec3i o = axis_offset(a);
  return 0.5f * (u[a](i, j, k) + u[a](i + o.x, j + o.y, k + o.z));
}

// d(u_a)/d(x_b) at cell (i,j,k) (1/s): central difference of cell-centred values, one-sided
// at the border, 0 along an axis one cell thick.
inline float centred_derivative(const GridDesc& g, const MacVelocity& u, int a, int b, int i, int j, int k) {
  const int n = g.res[b];
  if (n < 2) return 0.0f;
  Vec3i lo{i, j, k}, hi{i, j, k};
  if (lo[b] > 0) lo[b] -= 1;
  if (hi[b] < n - 1) hi[b] += 1;
  const float span = float(hi[b] - lo[b]) * g.dx;
  return (centred(u, a, hi.x, hi.y, hi.z) - centred(u, a, lo.x, lo.y, lo.z)) / span;
}

// The base cell of a particle's stencils: along axis b, the lower index of component b's
// stencil. Every face of every component stencil then lies within base + {-1, 0, 1}^3
// (component b along b: {B, B+1}; component a != b along b: {L, L+1} or {L} with
// L = min(int(clamp(c_b)), n_b - 2), while B = min(int(clamp(fl(c_b + 0.5))), n_b - 1);
// since c_b <= fl(c_b + 0.5) <= c_b + 0.5 + ulp, L is B - 1 or B, also at the clamps),
// so particles whose bases lie in tiles of kTile >= 2 cells that are one tile apart
// touch disjoint faces.
inline Vec3i stencil_base(const FaceStencil (&st)[3]) { return {st[0].i[0], st[1].j[0], st[2].k[0]}; }

}  // namespace

Vec3f cell_vorticity(const GridDesc& g, const MacVelocity& u, int i, int j, int k) {
  // omega = (dw/dy - dv/dz, du/dz - dw/dx, dv/dx - du/dy)
  const float wz = centred_derivative(g, u, 1, 0, i, j, k) - centred_derivative(g, u, 0, 1, i, j, k);
  if (g.res.z == 1) return {0.0f, 0.0f, wz};  // slab: 2-D flow has only omega_z
  const float wx = centred_derivative(g, u, 2, 1, i, j, k) - centred_derivative(g, u, 1, 2, i, j, k);
  const float wy = centred_derivative(g, u, 0, 2, i, j, k) - centred_derivative(g, u, 2, 0, i, j, k);
  return {wx, wy, wz};
}

void interpolate_velocity(const GridDesc& g, const MacVelocity& u, const BubbleParticles& p,
                          std::vector<Vec3f>& u_at) {
  u_at.resize(p.size());
  parallel_for(int64_t(p.size()), [&](int64_t n) { u_at[size_t(n)] = sample_velocity(g, u, p.position(size_t(n))); });
}

void interpolate_velocity(const GridDesc& g, const MacVelocity& u, const BubbleParticles& p,
                          std::vector<Vec3f>& u_at, std::span<const uint32_t> order) {
  BUBBLES_CHECK_EQ(order.size(), p.size());
  u_at.resize(p.size());
  parallel_for(int64_t(p.size()), [&](int64_t q) {
    const uint32_t n = order[size_t(q)];
    u_at[n] = sample_velocity(g, u, p.position(n));
  });
}

void compute_vorticity(const GridDesc& g, const MacVelocity& u, std::array<Array3f, 3>& omega, Vec3i lo, Vec3i hi) {
  for (auto& c : omega)
    if (c.size() != g.res) c.resize(g.res, 0.0f);
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(lo[a], 0);
    hi[a] = std::min(hi[a], g.res[a] - 1);
    if (hi[a] < lo[a]) return;
  }
  const Vec3i box = hi - lo + Vec3i{1, 1, 1};
  parallel_for_3d(box, [&](int i, int j, int k) {
    const int ci = i + lo.x, cj = j + lo.y, ck = k + lo.z;
    const Vec3f w = cell_vorticity(g, u, ci, cj, ck);
    omega[0](ci, cj, ck) = w.x, omega[1](ci, cj, ck) = w.y, omega[2](ci, cj, ck) = w.z;
  });
}

void compute_vorticity(const GridDesc& g, const MacVelocity& u, std::array<Array3f, 3>& omega) {
  for (auto& c : omega) c.resize(g.res, 0.0f);
  parallel_for_3d(g.res, [&](int i, int j, int k) {
    const Vec3f w = cell_vorticity(g, u, i, j, k);
    omega[0](i, j, k) = w.x, omega[1](i, j, k) = w.y, omega[2](i, j, k) = w.z;
  });
}

void interpolate_vorticity(const GridDesc& g, const std::array<Array3f, 3>& omega, const BubbleParticles& p,
                           std::vector<Vec3f>& w_at) {
  w_at.resize(p.size());
  parallel_for(int64_t(p.size()), [&](int64_t n) {
    const Vec3f c = g.to_cell_space(p.position(size_t(n)));
    w_at[size_t(n)] = {sample_cell_space(omega[0], c), sample_cell_space(omega[1], c), sample_cell_space(omega[2], c)};
  });
}

void interpolate_vorticity(const GridDesc& g, const std::array<Array3f, 3>& omega, const BubbleParticles& p,
                           std::vector<Vec3f>& w_at, std::span<const uint32_t> order) {
  BUBBLES_CHECK_EQ(order.size(), p.size());
  w_at.resize(p.size());
  parallel_for(int64_t(p.size()), [&](int64_t q) {
    const uint32_t n = order[size_t(q)];
    w_at[n] = sample_vorticity_cell_space(omega, g.to_cell_space(p.position(n)));
  });
}

void ReactionAccumulator::configure(const GridDesc& g, const SolidBoundary* solid) {
  grid_ = g;
  for (int a = 0; a < 3; ++a) {
    std::vector<uint8_t>& m = blocked_[size_t(a)];
    m.clear();
    interior_blocked_[size_t(a)] = false;
    if (solid == nullptr) continue;
    const Vec3i fr = g.face_res(a);
    m.assign(size_t(fr.volume()), 0);
    parallel_for_3d(fr, [&](int i, int j, int k) {
      m[size_t(i) + size_t(fr.x) * (size_t(j) + size_t(fr.y) * size_t(k))] = solid->face_blocked(g, a, i, j, k) ? 1 : 0;
    });
    // Any blocked face off the two walls normal to a (obstacles)? If not, a stencil whose
    // axis-a indices avoid the walls has no blocked face (the scatter's fast path).
    interior_blocked_[size_t(a)] = parallel_max(int64_t(m.size()), [&](int64_t f) {
      const size_t fi = size_t(f);
      const int ia = int(a == 0 ? fi % size_t(fr.x) : (a == 1 ? (fi / size_t(fr.x)) % size_t(fr.y) : fi / (size_t(fr.x) * size_t(fr.y))));
      return (ia > 0 && ia < fr[a] - 1 && m[fi]) ? 1.0 : 0.0;
    }) > 0.0;
  }
  for (int a = 0; a < 3; ++a) impulse_[size_t(a)].assign(size_t(g.face_res(a).volume()), 0.0);
  for (int b = 0; b < 3; ++b) tile_dims_[b] = std::max(1, (g.res[b] + kTile - 1) / kTile);
  particle_total_ = {};
  dropped_total_ = {};
  deposited_ = false;
}

void ReactionAccumulator::touched_faces(int a, Vec3i& lo, Vec3i& hi) const {
  // A particle whose base cell lies in tiles [tlo, thi] touches faces base + {-1, 0, 1}
  // (stencil_base), so along every axis faces [kTile tlo - 1, kTile thi + kTile].
  const Vec3i fr = grid_.face_res(a);
  for (int b = 0; b < 3; ++b) {
    lo[b] = std::max(0, kTile * touched_lo_[b] - 1);
    hi[b] = std::min(fr[b] - 1, kTile * touched_hi_[b] + kTile);
  }
}

template <class F>
void ReactionAccumulator::for_touched_rows(int a, F&& f) const {
  if (!deposited_) return;
  Vec3i lo, hi;
  touched_faces(a, lo, hi);
  const Vec3i fr = grid_.face_res(a);
  const int64_t ny = hi.y - lo.y + 1, rows = ny * (hi.z - lo.z + 1);
  const size_t len = size_t(hi.x - lo.x + 1);
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, rows, 8), [&](const tbb::blocked_range<int64_t>& r) {
    for (int64_t row = r.begin(); row != r.end(); ++row) {
      const size_t j = size_t(lo.y + row % ny), k = size_t(lo.z + row / ny);
      f(size_t(lo.x) + size_t(fr.x) * (j + size_t(fr.y) * k), len);
    }
  });
}

void ReactionAccumulator::reset() {
  for (int a = 0; a < 3; ++a) {
    double* imp = impulse_[size_t(a)].data();
    for_touched_rows(a, [&](size_t first, size_t len) { std::fill(imp + first, imp + first + len, 0.0); });
  }
  particle_total_ = {};
  dropped_total_ = {};
  deposited_ = false;
}

void ReactionAccumulator::add_impulses(const BubbleParticles& p, std::span<const Vec3f> force, float dt) {
  add_impulses(p.x, p.y, p.z, force, dt);
}

void ReactionAccumulator::add_impulses(std::span<const float> x, std::span<const float> y, std::span<const float> z,
                                       std::span<const Vec3f> force, float dt) {
  const size_t count = x.size();
  BUBBLES_CHECK_EQ(y.size(), count);
  BUBBLES_CHECK_EQ(z.size(), count);
  BUBBLES_CHECK_EQ(force.size(), count);
  BUBBLES_CHECK_LT(count, size_t(1) << 32);
  if (count == 0) return;
  const GridDesc& g = grid_;
  const Vec3i tiles = tile_dims_;
  const size_t n_tiles = size_t(tiles.volume());

  // 1. Tile of every particle's base cell.
  tile_of_.resize(count);
  parallel_for(int64_t(count), [&](int64_t n) {
    const Vec3f c = g.to_cell_space({x[size_t(n)], y[size_t(n)], z[size_t(n)]});
    const FaceStencil st[3] = {face_stencil_cell_space(g, 0, c), face_stencil_cell_space(g, 1, c),
                               face_stencil_cell_space(g, 2, c)};
    const Vec3i b = stencil_base(st);
    tile_of_[size_t(n)] = uint32_t(b.x / kTile + tiles.x * (b.y / kTile + tiles.y * (b.z / kTile)));
  });

  // 2. Stable counting sort of the particles by tile (ascending index inside a tile).
  tile_start_.assign(n_tiles + 1, 0);
  for (size_t n = 0; n < count; ++n) ++tile_start_[tile_of_[n] + 1];
  for (size_t t = 0; t < n_tiles; ++t) tile_start_[t + 1] += tile_start_[t];
  order_.resize(count);
  {
    cursor_.assign(tile_start_.begin(), tile_start_.end() - 1);
    for (size_t n = 0; n < count; ++n) order_[cursor_[tile_of_[n]]++] = uint32_t(n);
  }

  // 3. Occupied tiles grouped by colour (tile coordinates mod 2); their bounding box
  // joins the touched tiles (reset(), apply_to()).
  colour_start_.assign(9, 0);
  colour_tiles_.clear();
  Vec3i t_lo = tiles, t_hi{-1, -1, -1};
  for (int colour = 0; colour < 8; ++colour) {
    colour_start_[size_t(colour)] = uint32_t(colour_tiles_.size());
    for (int tz = colour >> 2; tz < tiles.z; tz += 2)
      for (int ty = (colour >> 1) & 1; ty < tiles.y; ty += 2)
        for (int tx = colour & 1; tx < tiles.x; tx += 2) {
          const uint32_t t = uint32_t(tx + tiles.x * (ty + tiles.y * tz));
          if (tile_start_[t + 1] == tile_start_[t]) continue;
          colour_tiles_.push_back(t);
          const Vec3i tc{tx, ty, tz};
          for (int b = 0; b < 3; ++b) t_lo[b] = std::min(t_lo[b], tc[b]), t_hi[b] = std::max(t_hi[b], tc[b]);
        }
  }
  colour_start_[8] = uint32_t(colour_tiles_.size());
  for (int b = 0; b < 3; ++b) {
    touched_lo_[b] = deposited_ ? std::min(touched_lo_[b], t_lo[b]) : t_lo[b];
    touched_hi_[b] = deposited_ ? std::max(touched_hi_[b], t_hi[b]) : t_hi[b];
  }
  deposited_ = true;
  tile_totals_.assign(colour_tiles_.size(), {});

  // 4. Scatter, one colour at a time. Tiles of one colour are kTile >= 2 cells apart, so
  // their particles (faces within base +- 1) touch disjoint faces; inside a tile the
  // particles go serially in ascending index.
  const bool masked = !blocked_[0].empty();
  auto scatter_particle = [&](size_t n, TileTotals& tot) {
    const Vec3f c = g.to_cell_space({x[n], y[n], z[n]});
    const Vec3f f = force[n];
    for (int a = 0; a < 3; ++a) {
      const double j_a = double(f[a]) * double(dt);  // impulse, N s
      if (j_a == 0.0) continue;
      tot.particle[size_t(a)] += j_a;
      const FaceStencil st = face_stencil_cell_space(g, a, c);
      const Vec3i fr = g.face_res(a);
      size_t idx[8];
      double w[8];
      const double wx[2] = {1.0 - double(st.t[0]), double(st.t[0])}, wy[2] = {1.0 - double(st.t[1]), double(st.t[1])},
                   wz[2] = {1.0 - double(st.t[2]), double(st.t[2])};
      for (int k = 0; k < 8; ++k) {
        idx[k] = size_t(st.i[k & 1]) + size_t(fr.x) * (size_t(st.j[(k >> 1) & 1]) + size_t(fr.y) * size_t(st.k[k >> 2]));
        w[k] = wx[k & 1] * wy[(k >> 1) & 1] * wz[k >> 2];  // == st.weight(k)
      }
      double* imp = impulse_[size_t(a)].data();
      const int lo_a = a == 0 ? st.i[0] : (a == 1 ? st.j[0] : st.k[0]);
      const int hi_a = a == 0 ? st.i[1] : (a == 1 ? st.j[1] : st.k[1]);
      const bool off_walls = !interior_blocked_[size_t(a)] && lo_a > 0 && hi_a < fr[a] - 1;
      if (masked && !off_walls) {
        const uint8_t* blocked = blocked_[size_t(a)].data();
        double open_sum = 0.0;
        int n_open = 0;
        for (int k = 0; k < 8; ++k) {
          if (blocked[idx[k]]) continue;
          open_sum += w[k];
          ++n_open;
        }
        if (n_open < 8) {
          // Some faces blocked: renormalise the weights over the unblocked ones (conserves
          // the impulse). If those all weigh 0 (a particle on a wall, or clamped onto it
          // from outside), equal shares; if all 8 are blocked, dropped.
          if (n_open == 0) {
            tot.dropped[size_t(a)] += j_a;
            continue;
          }
          const bool equal = !(open_sum > 0.0);
          const double scale = equal ? j_a / double(n_open) : j_a / open_sum;
          for (int k = 0; k < 8; ++k)
            if (!blocked[idx[k]]) imp[idx[k]] += (equal ? 1.0 : w[k]) * scale;
          continue;
        }
      }
      // No face blocked: the interpolation weights (sum 1 to double rounding).
      for (int k = 0; k < 8; ++k) imp[idx[k]] += w[k] * j_a;
    }
  };
  for (size_t colour = 0; colour < 8; ++colour) {
    const uint32_t begin = colour_start_[colour], end = colour_start_[colour + 1];
    if (begin == end) continue;
    tbb::parallel_for(tbb::blocked_range<uint32_t>(begin, end, 1), [&](const tbb::blocked_range<uint32_t>& r) {
      for (uint32_t ct = r.begin(); ct != r.end(); ++ct) {
        const uint32_t t = colour_tiles_[ct];
        for (uint32_t s = tile_start_[t]; s < tile_start_[t + 1]; ++s) scatter_particle(order_[s], tile_totals_[ct]);
      }
    });
  }

  // 5. Totals, summed in a fixed (colour, tile) order.
  for (const TileTotals& t : tile_totals_)
    for (size_t a = 0; a < 3; ++a) {
      particle_total_[a] += t.particle[a];
      dropped_total_[a] += t.dropped[a];
    }
}

void ReactionAccumulator::apply_to(MacVelocity& acc, float dt_grid, float rho) const {
  const double inv = 1.0 / (double(rho) * double(grid_.cell_volume()) * double(dt_grid));
  for (int a = 0; a < 3; ++a) {
    BUBBLES_CHECK_EQ(acc[a].count(), impulse_[size_t(a)].size());
    const double* imp = impulse_[size_t(a)].data();
    float* out = acc[a].data();
    for_touched_rows(a, [&](size_t first, size_t len) {
      for (size_t n = first; n < first + len; ++n)
        if (imp[n] != 0.0) out[n] += float(imp[n] * inv);
    });
  }
}

std::array<double, 3> ReactionAccumulator::apply_to(MacVelocity& acc, float dt_grid, const MacVelocity& face_rho) const {
  const double inv_v_dt = 1.0 / (double(grid_.cell_volume()) * double(dt_grid));
  std::array<double, 3> unapplied{};
  for (int a = 0; a < 3; ++a) {
    BUBBLES_CHECK_EQ(acc[a].count(), impulse_[size_t(a)].size());
    BUBBLES_CHECK_EQ(face_rho[a].count(), impulse_[size_t(a)].size());
    const std::vector<double>& imp = impulse_[size_t(a)];
    const float* rho = face_rho[a].data();
    float* out = acc[a].data();
    for_touched_rows(a, [&](size_t first, size_t len) {
      for (size_t n = first; n < first + len; ++n) {
        const double r = double(rho[n]);
        if (imp[n] != 0.0 && r > 0.0) out[n] += float(imp[n] * inv_v_dt / r);
      }
    });
    // The whole array in its fixed chunks (faces off the touched box hold +0), so the sum
    // is rounded as parallel_sum rounds it.
    unapplied[size_t(a)] = parallel_sum(int64_t(imp.size()), [&](int64_t n) {
      return double(rho[size_t(n)]) > 0.0 ? 0.0 : imp[size_t(n)];
    });
  }
  return unapplied;
}

}  // namespace bubbles
