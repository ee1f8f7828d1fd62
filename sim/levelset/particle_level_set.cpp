#include "sim/levelset/particle_level_set.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <tbb/parallel_sort.h>

#include "sim/core/error.h"
#include "sim/core/rng.h"
#include "sim/grid/advection.h"
#include "sim/levelset/level_set.h"

namespace bubbles {
namespace {

/// SplitMix64 finaliser: decorrelates (seed, generation) into one RNG seed.
uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Bucket of (cell, sign) used for counting: 2*cell + (sign > 0).
inline uint64_t bucket(uint64_t cell, int sign) { return 2 * cell + (sign > 0 ? 1 : 0); }

}  // namespace

uint64_t pls_rng_seed(uint64_t seed, uint64_t generation) { return mix64(seed ^ mix64(generation)); }

ParticleLevelSet::ParticleLevelSet(const GridDesc& g, int particles_per_cell, uint64_t seed, PlsParams params)
    : grid_(g), ppc_(particles_per_cell), params_(params) {
  BUBBLES_CHECK_GE(particles_per_cell, 1);
  BUBBLES_CHECK_LE(particles_per_cell, 65535);
  int dims = 0;
  for (int a = 0; a < 3; ++a) {
    active_[a] = axis_active(g.res, a);
    dims += active_[a] ? 1 : 0;
  }
  half_diagonal_ = 0.5f * g.dx * std::sqrt(float(std::max(dims, 1)));
  s_.seed = seed;
}

Vec3f ParticleLevelSet::clamp_to_domain(Vec3f p) const {
  for (int a = 0; a < 3; ++a) {
    if (!active_[a]) continue;
    const float lo = grid_.origin[a], hi = grid_.origin[a] + float(grid_.res[a]) * grid_.dx;
    const float margin = 1e-4f * grid_.dx;
    p[a] = clampv(p[a], lo + margin, hi - margin);
  }
  return p;
}

bool ParticleLevelSet::seeding_cell(float phi_c, int s) const {
  const float sp = float(s) * phi_c;
  return sp > -half_diagonal_ && sp < params_.band_cells * grid_.dx;
}

void ParticleLevelSet::advect(const MacVelocity& vel, float dt) {
  advect([&](const Vec3f& p, float) { return sample_velocity_fast(grid_, vel, p); }, 0.0f, dt);
}

void ParticleLevelSet::seed(const Array3f& phi) {
  BUBBLES_CHECK(phi.size() == grid_.res);
  s_.x.clear();
  s_.y.clear();
  s_.z.clear();
  s_.radius.clear();
  s_.sign.clear();
  ++s_.generation;
  std::vector<uint16_t> need(2 * phi.count(), 0);
  parallel_for(int64_t(phi.count()), [&](int64_t m) {
    const size_t c = size_t(m);
    for (int s : {-1, 1})
      if (seeding_cell(phi[c], s)) need[bucket(c, s)] = uint16_t(ppc_);
  });
  add_particles(phi, need);
}

void ParticleLevelSet::add_particles(const Array3f& phi, const std::vector<uint16_t>& need) {
  // The (cell, sign) buckets to fill, in bucket order, with their offsets.
  struct Block {
    size_t bucket, offset;
  };
  std::vector<Block> blocks;
  size_t total = 0;
  for (size_t b = 0; b < need.size(); ++b)
    if (need[b] != 0) {
      blocks.push_back({b, total});
      total += need[b];
    }
  if (total == 0) return;
  std::vector<float> nx(total), ny(total), nz(total), nr(total);
  std::vector<int8_t> ns(total);
  std::vector<uint8_t> ok(total, 0);

  const Vec3i n = phi.size();
  const float h = grid_.dx;
  const float b_min = params_.r_min_cells * h, b_max = params_.band_cells * h;
  const float r_min = params_.r_min_cells * h, r_max = params_.r_max_cells * h;
  const uint64_t rng_seed = pls_rng_seed(s_.seed, s_.generation);
  parallel_for(int64_t(blocks.size()), [&](int64_t m) {
    const Block& blk = blocks[size_t(m)];
    const size_t c = blk.bucket / 2;
    const int s = (blk.bucket & 1) ? 1 : -1;
    const int i = int(c % size_t(n.x)), j = int((c / size_t(n.x)) % size_t(n.y)),
              k = int(c / (size_t(n.x) * size_t(n.y)));
    const Vec3f lo = grid_.origin + Vec3f(float(i), float(j), float(k)) * h;
    // One stream per (cell, sign), keyed by the seed and the generation.
    Pcg32 rng(rng_seed, uint64_t(blk.bucket));
    for (size_t q = blk.offset; q < blk.offset + need[blk.bucket]; ++q) {
      // Uniform position in the cell (inactive axes at the cell centre).
      Vec3f x;
      for (int a = 0; a < 3; ++a) {
        const float u = rng.uniform();
        x[a] = lo[a] + (active_[a] ? u : 0.5f) * h;
      }
      const float goal = float(s) * rng.uniform(b_min, b_max);
      // Attraction to phi_goal along the normal (Enright et al. 2002, particle
      // initialisation): x <- x + lambda (phi_goal - phi(x)) N(x), lambda = 1, 1/2, ...
      float lambda = 1.0f;
      float p = sample_cell_fast(grid_, phi, x);
      bool placed = false;
      for (int it = 0; it < params_.attraction_iterations; ++it) {
        const Vec3f normal = normalize(sample_level_set_gradient(grid_, phi, x));
        if (normal == Vec3f(0.0f)) break;
        x = clamp_to_domain(x + normal * (lambda * (goal - p)));
        p = sample_cell_fast(grid_, phi, x);
        const float sp = float(s) * p;
        if (sp >= b_min && sp <= b_max) {
          placed = true;
          break;
        }
        lambda *= 0.5f;
      }
      if (!placed) continue;
      nx[q] = x.x;
      ny[q] = x.y;
      nz[q] = x.z;
      nr[q] = clampv(float(s) * p, r_min, r_max);
      ns[q] = int8_t(s);
      ok[q] = 1;
    }
  });
  for (size_t q = 0; q < total; ++q) {
    if (!ok[q]) continue;
    s_.x.push_back(nx[q]);
    s_.y.push_back(ny[q]);
    s_.z.push_back(nz[q]);
    s_.radius.push_back(nr[q]);
    s_.sign.push_back(ns[q]);
  }
}

int ParticleLevelSet::correct(Array3f& phi) const {
  BUBBLES_CHECK(phi.size() == grid_.res);
  const size_t count = size();
  // Escaped: on the wrong side by more than the radius.
  std::vector<uint8_t> esc(count, 0);
  parallel_for(int64_t(count), [&](int64_t m) {
    const size_t q = size_t(m);
    if (s_.sign[q] > 0 && !params_.air_particles_correct) return;
    esc[q] = float(s_.sign[q]) * sample_cell_fast(grid_, phi, position(q)) < -s_.radius[q] ? 1 : 0;
  });
  std::vector<size_t> list;
  for (size_t q = 0; q < count; ++q)
    if (esc[q]) list.push_back(q);
  if (list.empty()) return 0;

  // phi+ / phi- on the 8 cell centres around each escaped particle. max/min are exact
  // and order independent, so this serial pass gives the same result in any order.
  const Vec3i n = phi.size();
  Array3f plus = phi, minus = phi;
  for (size_t q : list) {
    const Vec3f xp = position(q);
    const Vec3f c = grid_.to_cell_space(xp);
    int base[3], top[3];
    for (int a = 0; a < 3; ++a) {
      const float f = clampv(c[a], 0.0f, float(n[a] - 1));
      base[a] = std::min(int(f), std::max(n[a] - 2, 0));
      top[a] = std::min(base[a] + 1, n[a] - 1);
    }
    const int s = s_.sign[q];
    const float r = s_.radius[q];
    for (int k = base[2]; k <= top[2]; ++k)
      for (int j = base[1]; j <= top[1]; ++j)
        for (int i = base[0]; i <= top[0]; ++i) {
          Vec3f d = grid_.cell_center(i, j, k) - xp;
          for (int a = 0; a < 3; ++a)
            if (!active_[a]) d[a] = 0.0f;
          // phi_p(x) = s_p (r_p - |x - x_p|)  (Enright et al. 2002)
          const float phi_p = float(s) * (r - length(d));
          if (s > 0)
            plus(i, j, k) = std::max(plus(i, j, k), phi_p);
          else
            minus(i, j, k) = std::min(minus(i, j, k), phi_p);
        }
  }
  // Merge: the smaller magnitude wins.
  parallel_for(int64_t(phi.count()), [&](int64_t m) {
    const size_t c = size_t(m);
    phi[c] = std::fabs(plus[c]) <= std::fabs(minus[c]) ? plus[c] : minus[c];
  });
  return int(list.size());
}

void ParticleLevelSet::adjust_radii(const Array3f& phi) {
  const float r_min = params_.r_min_cells * grid_.dx, r_max = params_.r_max_cells * grid_.dx;
  parallel_for(int64_t(size()), [&](int64_t m) {
    const size_t q = size_t(m);
    s_.radius[q] = clampv(float(s_.sign[q]) * sample_cell_fast(grid_, phi, position(q)), r_min, r_max);
  });
}

void ParticleLevelSet::compact(const std::vector<uint8_t>& keep) {
  size_t w = 0;
  for (size_t q = 0; q < size(); ++q) {
    if (!keep[q]) continue;
    s_.x[w] = s_.x[q];
    s_.y[w] = s_.y[q];
    s_.z[w] = s_.z[q];
    s_.radius[w] = s_.radius[q];
    s_.sign[w] = s_.sign[q];
    ++w;
  }
  s_.x.resize(w);
  s_.y.resize(w);
  s_.z.resize(w);
  s_.radius.resize(w);
  s_.sign.resize(w);
}

std::vector<uint64_t> ParticleLevelSet::sorted_keys(bool by_sign) const {
  BUBBLES_CHECK_LT(size(), size_t(1) << 32);
  std::vector<uint64_t> keys(size());
  const Vec3i n = grid_.res;
  parallel_for(int64_t(size()), [&](int64_t m) {
    const size_t q = size_t(m);
    const Vec3f p = position(q);
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = clampv(int(std::floor((p[a] - grid_.origin[a]) / grid_.dx)), 0, n[a] - 1);
    const uint64_t cell = uint64_t(c[0]) + uint64_t(n.x) * (uint64_t(c[1]) + uint64_t(n.y) * uint64_t(c[2]));
    const uint64_t key = by_sign ? bucket(cell, s_.sign[q]) : cell;
    keys[q] = (key << 32) | uint64_t(q);
  });
  // Keys are unique (they hold the index), so the order is total and the sort is
  // deterministic whatever the scheduling.
  tbb::parallel_sort(keys.begin(), keys.end());
  return keys;
}

void ParticleLevelSet::sort_by_cell() {
  const std::vector<uint64_t> keys = sorted_keys(false);
  auto permute = [&](auto& v) {
    auto tmp = v;
    parallel_for(int64_t(keys.size()), [&](int64_t m) { v[size_t(m)] = tmp[size_t(keys[size_t(m)] & 0xffffffffu)]; });
  };
  permute(s_.x);
  permute(s_.y);
  permute(s_.z);
  permute(s_.radius);
  permute(s_.sign);
}

void ParticleLevelSet::reseed(const Array3f& phi) {
  BUBBLES_CHECK(phi.size() == grid_.res);
  ++s_.generation;
  const size_t count = size();
  const float far = params_.band_cells * grid_.dx + half_diagonal_;

  // 1. Signed distance of each particle on its own side; far particles go.
  std::vector<float> sphi(count);
  std::vector<uint8_t> keep(count, 1);
  parallel_for(int64_t(count), [&](int64_t m) {
    const size_t q = size_t(m);
    sphi[q] = float(s_.sign[q]) * sample_cell_fast(grid_, phi, position(q));
    if (std::fabs(sphi[q]) > far) keep[q] = 0;
  });

  // 2. Per (cell, sign) bucket: a seeding bucket with more than ppc kept particles loses
  //    the deepest (largest s*phi) non-escaped ones; one with fewer is topped up.
  const std::vector<uint64_t> keys = sorted_keys(true);
  std::vector<uint16_t> need(2 * phi.count(), 0);
  parallel_for(int64_t(phi.count()), [&](int64_t m) {
    const size_t c = size_t(m);
    for (int s : {-1, 1})
      if (seeding_cell(phi[c], s)) need[bucket(c, s)] = uint16_t(ppc_);
  });
  std::vector<size_t> group;
  for (size_t first = 0; first < keys.size();) {
    const uint64_t b = keys[first] >> 32;
    size_t last = first;
    group.clear();
    for (; last < keys.size() && (keys[last] >> 32) == b; ++last) {
      const size_t q = size_t(keys[last] & 0xffffffffu);
      if (keep[q]) group.push_back(q);
    }
    first = last;
    if (need[b] == 0) continue;  // not a seeding bucket
    const size_t have = group.size();
    if (have <= size_t(ppc_)) {
      need[b] = uint16_t(size_t(ppc_) - have);
      continue;
    }
    need[b] = 0;
    // Deepest first; ties by index so the order is total.
    std::sort(group.begin(), group.end(),
              [&](size_t x, size_t y) { return sphi[x] != sphi[y] ? sphi[x] > sphi[y] : x < y; });
    size_t excess = have - size_t(ppc_);
    for (size_t q : group) {
      if (excess == 0 || sphi[q] <= 0.0f) break;  // escaped or on the interface: keep
      keep[q] = 0;
      --excess;
    }
  }
  compact(keep);

  // 3. Top up, then order by cell for locality.
  add_particles(phi, need);
  sort_by_cell();
}

std::vector<uint8_t> ParticleLevelSet::escaped_flags(const Array3f& phi, int sign) const {
  std::vector<uint8_t> flag(size(), 0);
  parallel_for(int64_t(size()), [&](int64_t m) {
    const size_t q = size_t(m);
    if (sign != 0 && s_.sign[q] != sign) return;
    const float sp = float(s_.sign[q]) * sample_cell_fast(grid_, phi, position(q));
    flag[q] = sp < -params_.escape_factor * s_.radius[q] ? 1 : 0;
  });
  return flag;
}

std::vector<EscapedParticle> ParticleLevelSet::escaped(const Array3f& phi) const {
  const std::vector<uint8_t> flag = escaped_flags(phi, 0);
  std::vector<EscapedParticle> out;
  for (size_t q = 0; q < size(); ++q)
    if (flag[q]) out.push_back({position(q), s_.radius[q], int(s_.sign[q])});
  return out;
}

std::vector<EscapedParticle> ParticleLevelSet::take_escaped(const Array3f& phi, int sign) {
  const std::vector<uint8_t> flag = escaped_flags(phi, sign);
  std::vector<EscapedParticle> out;
  std::vector<uint8_t> keep(size(), 1);
  for (size_t q = 0; q < size(); ++q) {
    if (!flag[q]) continue;
    out.push_back({position(q), s_.radius[q], int(s_.sign[q])});
    keep[q] = 0;
  }
  if (!out.empty()) compact(keep);
  return out;
}

}  // namespace bubbles
