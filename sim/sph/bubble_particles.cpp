#include "sim/sph/bubble_particles.h"

#include <array>
#include "sim/core/error.h"
#include "sim/core/parallel.h"

namespace bubbles {
namespace {
// Every array of the set, so that reserve / clear / compaction touch all of them.
std::array<std::vector<float>*, 13> arrays(BubbleParticles& p) {
  return {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.radius, &p.mass,
          &p.density, &p.pressure, &p.fx, &p.fy, &p.fz};
}
}  // namespace

void BubbleParticles::reserve(size_t n) {
  for (auto* a : arrays(*this)) a->reserve(n);
}

void BubbleParticles::clear() {
  for (auto* a : arrays(*this)) a->clear();
}

size_t BubbleParticles::add(Vec3f pos, Vec3f vel, float r, float m) {
  const size_t n = size();
  x.push_back(pos.x); y.push_back(pos.y); z.push_back(pos.z);
  vx.push_back(vel.x); vy.push_back(vel.y); vz.push_back(vel.z);
  radius.push_back(r);
  mass.push_back(m);
  density.push_back(0.0f);
  pressure.push_back(0.0f);
  fx.push_back(0.0f); fy.push_back(0.0f); fz.push_back(0.0f);
  return n;
}

size_t BubbleParticles::remove_if(std::span<const uint8_t> remove) {
  BUBBLES_CHECK_EQ(remove.size(), size());
  // Survivors move down to the number of survivors before them (a serial scan; on a GPU
  // the same compaction is an exclusive scan of !remove, then a scatter). One pass per
  // array keeps each pass streaming through memory.
  size_t kept = 0;
  for (auto* a : arrays(*this)) {
    std::vector<float>& v = *a;
    kept = 0;
    for (size_t n = 0; n < remove.size(); ++n)
      if (!remove[n]) v[kept++] = v[n];
  }
  const size_t removed = remove.size() - kept;
  for (auto* a : arrays(*this)) a->resize(kept);
  return removed;
}

void BubbleParticles::reorder(std::span<const uint32_t> order) {
  BUBBLES_CHECK_EQ(order.size(), size());
  std::vector<uint8_t> seen(order.size(), 0);
  for (uint32_t o : order) {
    BUBBLES_CHECK_LT(size_t(o), order.size());
    BUBBLES_CHECK_EQ(int(seen[o]), 0);  // a repeated index: not a permutation
    seen[o] = 1;
  }
  std::vector<float> tmp(order.size());
  for (auto* a : arrays(*this)) {
    std::vector<float>& v = *a;
    parallel_for(int64_t(order.size()), [&](int64_t n) { tmp[size_t(n)] = v[order[size_t(n)]]; });
    v.swap(tmp);
  }
}

}  // namespace bubbles
