// Parity of the device grid -> bubble transfers (DeviceBubbleSubstep::interpolate_velocity,
// compute_vorticity, interpolate_vorticity) with the CPU functions of grid_transfer.h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "sim/sph/grid_transfer.h"
#include "sim/vulkan/sph/sph_bubble_substep.h"
#include "tests/vulkan/sph/sph_bubble_test_scene.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

using testing::bubble_test_grid;
using testing::random_bubbles;
using testing::rel_max_diff;
using testing::swirling_velocity;

// Scratch field k (0..2) of component `first` of every bubble, as doubles.
std::vector<double> scratch_field(const DeviceBubbleSubstep& sub, uint32_t n, int first) {
  std::vector<float> s(size_t(n) * BUBBLES_SCRATCH_FLOATS);
  sub.scratch().download(s.data(), s.size() * sizeof(float));
  std::vector<double> out;
  for (uint32_t k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a) out.push_back(s[size_t(k) * BUBBLES_SCRATCH_FLOATS + size_t(first + a)]);
  return out;
}

std::vector<double> flatten(const std::vector<Vec3f>& v) {
  std::vector<double> out;
  for (const Vec3f& x : v)
    for (int a = 0; a < 3; ++a) out.push_back(x[a]);
  return out;
}

BubbleSystemSettings no_feedback() {
  BubbleSystemSettings s;
  s.water_feedback = false;
  return s;
}

// Interpolation uses only +, - and * of floats in the CPU's order (unfused), so the only
// difference can come from the division in to_cell_space: 1e-6 of the largest speed.
TEST(SphBubbleTransfer, VelocityAtBubblesMatchesCpuInterpolation) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const GridDesc g = bubble_test_grid();
  const MacVelocity u = swirling_velocity(g);
  const BubbleParticles p = random_bubbles(g, nullptr, 2000, 3);
  std::vector<Vec3f> u_cpu;
  interpolate_velocity(g, u, p, u_cpu);

  DeviceBubbleSubstep sub(*ctx, g, no_feedback());
  DeviceBubbles b;
  sub.upload_bubbles(b, p);
  DeviceMac du(*ctx, g);
  du.upload(u);
  Stream s(*ctx);
  sub.interpolate_velocity(s, du, b);
  s.submit();
  const double d = rel_max_diff(scratch_field(sub, b.count, BUBBLES_SCRATCH_U), flatten(u_cpu));
  std::printf("[ measured ] u at bubbles rel diff %.3g\n", d);
  EXPECT_LE(d, 1e-6);
}

// The CFL speed is a max of float lengths computed as the CPU's (unfused): exact.
TEST(SphBubbleTransfer, MaxSpeedForCflMatchesCpuExactly) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const GridDesc g = bubble_test_grid();
  const MacVelocity u = swirling_velocity(g);
  const BubbleParticles p = random_bubbles(g, nullptr, 2000, 9);
  std::vector<Vec3f> u_cpu;
  interpolate_velocity(g, u, p, u_cpu);
  float s_cpu = 0;
  for (size_t k = 0; k < p.size(); ++k) s_cpu = std::max({s_cpu, length(p.velocity(k)), length(u_cpu[k])});
  DeviceBubbleSubstep sub(*ctx, g, no_feedback());
  DeviceBubbles b;
  sub.upload_bubbles(b, p);
  DeviceMac du(*ctx, g);
  du.upload(u);
  Stream s(*ctx);
  sub.interpolate_velocity(s, du, b);
  EXPECT_EQ(sub.max_speed_now(s, b), s_cpu);
}

// Vorticity: differences and one division per derivative; 1e-6 of the largest |omega|.
TEST(SphBubbleTransfer, VorticityOnGridAndAtBubblesMatchesCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const GridDesc g = bubble_test_grid();
  const MacVelocity u = swirling_velocity(g);
  const BubbleParticles p = random_bubbles(g, nullptr, 2000, 5);
  std::array<Array3f, 3> w_cpu;
  compute_vorticity(g, u, w_cpu);
  std::vector<Vec3f> wb_cpu;
  interpolate_vorticity(g, w_cpu, p, wb_cpu);

  DeviceBubbleSubstep sub(*ctx, g, no_feedback());
  DeviceBubbles b;
  sub.upload_bubbles(b, p);
  DeviceMac du(*ctx, g);
  du.upload(u);
  DeviceVorticity w(*ctx, g);
  Buffer omega_xyz(*ctx, p.size() * 3 * sizeof(float));
  Stream s(*ctx);
  sub.compute_vorticity(s, du, w);
  sub.interpolate_vorticity(s, w, b, &omega_xyz);
  s.submit();
  std::array<Array3f, 3> w_dev;
  w.download(w_dev);
  std::vector<double> a, c;
  for (int k = 0; k < 3; ++k)
    for (size_t i = 0; i < w_cpu[size_t(k)].count(); ++i) {
      a.push_back(w_dev[size_t(k)][i]);
      c.push_back(w_cpu[size_t(k)][i]);
    }
  const double dg = rel_max_diff(a, c), db = rel_max_diff(scratch_field(sub, b.count, BUBBLES_SCRATCH_W), flatten(wb_cpu));
  std::printf("[ measured ] omega rel diff grid %.3g bubbles %.3g\n", dg, db);
  EXPECT_LE(dg, 1e-6);
  EXPECT_LE(db, 1e-6);
  const std::vector<float> xyz = omega_xyz.read<float>();
  EXPECT_LE(rel_max_diff(std::vector<double>(xyz.begin(), xyz.end()), flatten(wb_cpu)), 1e-6);
}

// The box variant writes exactly the box (other cells keep their zeros), as the CPU's.
TEST(SphBubbleTransfer, VorticityInBoxTouchesOnlyTheBox) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const GridDesc g = bubble_test_grid();
  const MacVelocity u = swirling_velocity(g);
  const Vec3i lo{3, 10, -2}, hi{12, 30, 7};
  std::array<Array3f, 3> w_cpu;
  compute_vorticity(g, u, w_cpu, lo, hi);
  DeviceBubbleSubstep sub(*ctx, g, no_feedback());
  DeviceMac du(*ctx, g);
  du.upload(u);
  DeviceVorticity w(*ctx, g);
  Stream s(*ctx);
  sub.compute_vorticity(s, du, w, lo, hi);
  s.submit();
  std::array<Array3f, 3> w_dev;
  w.download(w_dev);
  double m = 0;
  for (int k = 0; k < 3; ++k)
    for (size_t i = 0; i < w_cpu[size_t(k)].count(); ++i) m = std::max(m, double(std::fabs(w_cpu[size_t(k)][i])));
  size_t zero_mismatch = 0;
  double d = 0;
  for (int k = 0; k < 3; ++k)
    for (size_t i = 0; i < w_cpu[size_t(k)].count(); ++i) {
      if ((w_cpu[size_t(k)][i] == 0.0f) != (w_dev[size_t(k)][i] == 0.0f) && m * 1e-6 < std::fabs(w_cpu[size_t(k)][i]))
        ++zero_mismatch;
      d = std::max(d, double(std::fabs(w_cpu[size_t(k)][i] - w_dev[size_t(k)][i])));
    }
  EXPECT_EQ(zero_mismatch, 0u);
  EXPECT_LE(d, 1e-6 * m);
}

}  // namespace
}  // namespace bubbles::gpu
