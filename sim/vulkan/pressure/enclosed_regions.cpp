#include "sim/vulkan/pressure/enclosed_regions.h"

#include <vector>

#include "shaders/layout.h"

namespace bubbles::gpu {

int pin_enclosed_regions_on_host(Stream& s, const PaddedLayout& l, Buffer& kind_buf, Buffer& r_buf, DeviceLevel& fine,
                                 Buffer& label_buf) {
  s.submit();
  std::vector<uint32_t> kind = kind_buf.read<uint32_t>();
  std::vector<double> r = r_buf.read<double>();
  const int64_t nbr[6] = {-1, 1, -l.sy, l.sy, -l.sz, l.sz};
  std::vector<uint8_t> reached(size_t(l.count), 0);
  std::vector<int64_t> queue;
  std::vector<int32_t> label(size_t(l.count), -1);
  for (int64_t row = 0; row < l.rows(); ++row) {
    const int64_t base = l.row_start(row);
    for (int i = 0; i < l.res.x; ++i) {
      const int64_t c = base + i;
      if (kind[size_t(c)] != BUBBLES_PRESSURE_WATER) continue;
      for (int64_t o : nbr) {
        const uint32_t kn = kind[size_t(c + o)];
        if (kn == BUBBLES_PRESSURE_AIR || kn == BUBBLES_PRESSURE_OPEN) {
          reached[size_t(c)] = 1;
          queue.push_back(c);
          break;
        }
      }
    }
  }
  auto flood = [&](size_t head) {
    for (; head < queue.size(); ++head) {
      const int64_t c = queue[head];
      for (int64_t o : nbr) {
        const int64_t n = c + o;
        if (kind[size_t(n)] == BUBBLES_PRESSURE_WATER && !reached[size_t(n)]) {
          reached[size_t(n)] = 1;
          queue.push_back(n);
        }
      }
    }
  };
  flood(0);
  int regions = 0;
  const float zero = 0.0f;
  const uint32_t dirichlet = BUBBLES_POISSON_DIRICHLET, pinned = BUBBLES_PRESSURE_PINNED;
  bool changed = false;
  for (int64_t row = 0; row < l.rows(); ++row) {
    const int64_t base = l.row_start(row);
    for (int i = 0; i < l.res.x; ++i) {
      const int64_t seed = base + i;
      if (kind[size_t(seed)] != BUBBLES_PRESSURE_WATER || reached[size_t(seed)]) continue;
      const size_t first = queue.size();
      reached[size_t(seed)] = 1;
      queue.push_back(seed);
      flood(first);
      double sum = 0;
      for (size_t q = first; q < queue.size(); ++q) sum += r[size_t(queue[q])];
      const double mean = sum / double(queue.size() - first);
      for (size_t q = first; q < queue.size(); ++q) r[size_t(queue[q])] -= mean;
      kind[size_t(seed)] = pinned;
      r[size_t(seed)] = 0.0;
      for (size_t q = first + 1; q < queue.size(); ++q) label[size_t(queue[q])] = regions;
      const size_t off = size_t(seed) * 4;
      kind_buf.upload(&pinned, 4, off);
      fine.type.upload(&dirichlet, 4, off);
      fine.diag.upload(&zero, 4, off);
      ++regions;
      changed = true;
    }
  }
  if (changed) {
    r_buf.upload(r.data(), r.size() * sizeof(double));
    label_buf.upload(label.data(), label.size() * sizeof(int32_t));
  }
  return regions;
}


}  // namespace bubbles::gpu
