#include "sim/solver/face_forces.h"

#include <atomic>
#include "sim/core/parallel.h"

namespace bubbles {

FaceForcesResult apply_face_forces(MacVelocity& u, MacVelocity& ext, const Vec3f& gravity, float dt,
                                   double face_mass, float max_accel) {
  FaceForcesResult r;
  std::atomic<int64_t> capped{0};
  for (int a = 0; a < 3; ++a) {
    const float ga = gravity[a];
    Array3f& ua = u[a];
    Array3f& ea = ext[a];
    // One pass: each element is updated by exactly one chunk of the deterministic sum.
    r.impulse[size_t(a)] = parallel_sum(int64_t(ua.count()), [&](int64_t n) {
      const float raw = ea[size_t(n)];
      if (raw > max_accel || raw < -max_accel) capped.fetch_add(1, std::memory_order_relaxed);
      const float e = cap_reaction(raw, max_accel);
      ua[size_t(n)] += dt * (ga + e);
      ea[size_t(n)] = 0.0f;
      return face_mass * double(dt) * double(e);
    });
  }
  r.capped = capped.load();
  return r;
}

}  // namespace bubbles
