// Parity of the grid kernel family (sim/vulkan/grid/grid_kernels.h) with the CPU
// functions it mirrors, on a 32x24x20 water scene: a rotating and sloshing velocity with
// noise, a water box plus a falling drop, closed, no-slip and open walls and an obstacle.
//
// Tolerances. The shaders repeat the CPU's float operations in the same order with
// `precise` (no fused multiply-adds), so on an IEEE device (lavapipe) most results agree
// bit for bit. Vulkan allows division and sqrt a few ulp of error, and the float results
// of interpolations may then differ by a few ulp of the field's magnitude; a differing
// ulp can also move a MacCormack sample across its clamp or its surface test, which
// still changes it only by the round trip's correction. So float fields are compared to
// kFieldTol = 1e-6 * max|field| (8 ulp of the largest value), masks and counts exactly,
// and double sums (a fixed tree instead of the CPU's sequential chunks) to 1e-12
// relative (the rounding of ~1e4 double additions).
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "sim/core/rng.h"
#include "sim/grid/advection.h"
#include "sim/grid/extrapolation.h"
#include "sim/grid/two_phase.h"
#include "sim/levelset/level_set.h"
#include "sim/scene/shapes.h"
#include "sim/solver/face_forces.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/grid/grid_kernels.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

constexpr double kFieldTol = 1e-6;
constexpr double kSumTol = 1e-12;

/// The test scene: grid, velocity, level set, solids, external forces, valid faces.
struct Scene {
  GridDesc g;
  MacVelocity vel;
  Array3f phi;
  SolidBoundary solids;
  MacVelocity ext;
  float dt = 0;
};

Scene make_scene() {
  Scene s;
  s.g.res = Vec3i(32, 24, 20);
  s.g.dx = 0.05f;
  s.g.origin = Vec3f(-0.3f, 0.1f, 0.2f);
  const GridDesc& g = s.g;
  const Vec3f ext = g.extent();
  const Vec3f c = g.origin + ext * 0.5f;
  // Rotation about y plus a sloshing mode plus noise (m/s).
  Pcg32 rng(42);
  s.vel.resize(g);
  for (int a = 0; a < 3; ++a) {
    Array3f& u = s.vel[a];
    for (int k = 0; k < u.nz(); ++k)
      for (int j = 0; j < u.ny(); ++j)
        for (int i = 0; i < u.nx(); ++i) {
          const Vec3f p = g.face_center(a, i, j, k) - c;
          const Vec3f rot(-p.z * 2.0f, 0.3f * std::sin(4.0f * p.x), p.x * 2.0f);
          const float slosh = 0.4f * std::cos(3.0f * p.x / ext.x * 3.14159f) * (a == 1 ? 1.0f : 0.3f);
          u(i, j, k) = rot[a] + slosh + rng.uniform(-0.1f, 0.1f);
        }
  }
  // Water below 45 % of the height plus a drop above it (signed distance, m).
  s.phi.resize(g.res);
  const Vec3f drop = c + Vec3f(0.1f, 0.3f, -0.05f);
  for (int k = 0; k < g.res.z; ++k)
    for (int j = 0; j < g.res.y; ++j)
      for (int i = 0; i < g.res.x; ++i) {
        const Vec3f p = g.cell_center(i, j, k);
        const float box = p.y - (g.origin.y + 0.45f * ext.y);
        const float sphere = length(p - drop) - 0.15f;
        s.phi(i, j, k) = std::min(box, sphere);
      }
  // Walls: no-slip -x, open +x and +y, closed elsewhere; a 4x3x5-cell obstacle.
  s.solids.walls = {WallType::NoSlip, WallType::Open, WallType::Closed, WallType::Open, WallType::Closed, WallType::Closed};
  s.solids.solid.resize(g.res, 0);
  for (int k = 6; k < 11; ++k)
    for (int j = 2; j < 5; ++j)
      for (int i = 12; i < 16; ++i) s.solids.solid(i, j, k) = 1;
  s.ext.resize(g);
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < s.ext[a].count(); ++n) s.ext[a][n] = rng.uniform(-2.0f, 2.0f);
  float umax = 0;
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < s.vel[a].count(); ++n) umax = std::max(umax, std::fabs(s.vel[a][n]));
  s.dt = 1.5f * g.dx / umax;  // departure points up to 1.5 cells away
  return s;
}

/// Faces next to a liquid, non-solid cell (what the projection marks valid).
std::array<Array3u8, 3> liquid_faces(const GridDesc& g, const Array3f& phi, const SolidBoundary& solids) {
  std::array<Array3u8, 3> v;
  for (int a = 0; a < 3; ++a) {
    v[size_t(a)].resize(g.face_res(a), 0);
    const Vec3i o = axis_offset(a);
    for (int k = 0; k < v[size_t(a)].nz(); ++k)
      for (int j = 0; j < v[size_t(a)].ny(); ++j)
        for (int i = 0; i < v[size_t(a)].nx(); ++i) {
          auto liquid = [&](int x, int y, int z) {
            return x >= 0 && y >= 0 && z >= 0 && x < g.res.x && y < g.res.y && z < g.res.z && phi(x, y, z) < 0 &&
                   !solids.cell_solid(x, y, z);
          };
          v[size_t(a)](i, j, k) = (liquid(i, j, k) || liquid(i - o.x, j - o.y, k - o.z)) ? 1 : 0;
        }
  }
  return v;
}

double max_abs(const Array3f& a) {
  double m = 0;
  for (size_t n = 0; n < a.count(); ++n) m = std::max(m, double(std::fabs(a[n])));
  return m;
}

/// Asserts max |want - got| <= kFieldTol * max|want| and reports the differing count.
void expect_field_near(const Array3f& want, const Array3f& got, const char* what) {
  ASSERT_EQ(want.size(), got.size()) << what;
  double worst = 0;
  size_t differing = 0;
  for (size_t n = 0; n < want.count(); ++n) {
    const double d = std::fabs(double(want[n]) - double(got[n]));
    if (!(d == 0)) ++differing;
    if (!(d <= worst)) worst = d;  // NaN propagates into worst
  }
  const double tol = kFieldTol * max_abs(want);
  EXPECT_LE(worst, tol) << what << ": " << differing << " of " << want.count() << " samples differ";
  std::printf("[ parity ] %-28s max|diff| %.3g (tol %.3g), %zu of %zu differ\n", what, worst, tol, differing,
              want.count());
}

void expect_mac_near(const MacVelocity& want, const DeviceMac& dev, const char* what) {
  MacVelocity got;
  dev.download(got);
  for (int a = 0; a < 3; ++a) {
    const std::string w = std::string(what) + " u" + char('x' + a);
    expect_field_near(want[a], got[a], w.c_str());
  }
}

double read_double(const Buffer& b, size_t slot = 0) { return b.read<double>()[slot]; }

class GridKernelsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ctx_ = testing::shared_context(&why_);
    if (!ctx_) GTEST_SKIP() << "no Vulkan device: " << why_;
    sc_ = make_scene();
    k_ = std::make_unique<GridKernels>(*ctx_, sc_.g);
  }
  DeviceMac upload(const MacVelocity& v) {
    DeviceMac d(*ctx_, sc_.g);
    d.upload(v);
    return d;
  }
  DeviceField upload(const Array3f& f) {
    DeviceField d(*ctx_, f.size());
    d.upload(f);
    return d;
  }
  std::string why_;
  Context* ctx_ = nullptr;
  Scene sc_;
  std::unique_ptr<GridKernels> k_;
};

TEST_F(GridKernelsTest, AdvectVelocityMatchesCpuForBothSchemesWithAndWithoutSurfaceFallback) {
  const GridDesc& g = sc_.g;
  const DeviceMac vel = upload(sc_.vel);
  const DeviceField phi = upload(sc_.phi);
  std::vector<MacVelocity> results;
  struct Case {
    AdvectionScheme scheme;
    bool surface;
    const char* name;
  };
  for (const Case& c : {Case{AdvectionScheme::SemiLagrangian, false, "advect_velocity SL"},
                        Case{AdvectionScheme::MacCormack, false, "advect_velocity MC"},
                        Case{AdvectionScheme::MacCormack, true, "advect_velocity MC+phi"}}) {
    MacVelocity out(g), scratch(g);
    advect_velocity(g, sc_.vel, sc_.dt, c.scheme, sc_.vel, out, scratch, c.surface ? &sc_.phi : nullptr);
    DeviceMac dout(*ctx_, g), dscratch(*ctx_, g);
    Stream s(*ctx_);
    k_->advect_velocity(s, vel, sc_.dt, c.scheme, vel, dout, dscratch, c.surface ? &phi : nullptr);
    s.submit();
    expect_mac_near(out, dout, c.name);
    results.push_back(out);
  }
  // The cases exercise different paths: MacCormack corrects many faces, and the surface
  // fallback returns some of them to the semi-Lagrangian value.
  auto differing = [](const MacVelocity& a, const MacVelocity& b) {
    size_t n = 0;
    for (int q = 0; q < 3; ++q)
      for (size_t e = 0; e < a[q].count(); ++e) n += a[q][e] != b[q][e];
    return n;
  };
  EXPECT_GT(differing(results[0], results[1]), 1000u) << "MacCormack equals semi-Lagrangian";
  EXPECT_GT(differing(results[1], results[2]), 1000u) << "the surface fallback changed nothing";
  EXPECT_GT(differing(results[0], results[2]), 1000u) << "the fallback took every face";
}

TEST_F(GridKernelsTest, AdvectCellFieldMatchesCpuForBothSchemesWithOpenBoundaryAir) {
  const GridDesc& g = sc_.g;
  const DeviceMac vel = upload(sc_.vel);
  const DeviceField phi = upload(sc_.phi);
  const OpenBoundaryValue air{sc_.solids.walls, 5 * g.dx};
  for (AdvectionScheme scheme : {AdvectionScheme::SemiLagrangian, AdvectionScheme::MacCormack}) {
    for (const OpenBoundaryValue* outside : {static_cast<const OpenBoundaryValue*>(nullptr), &air}) {
      Array3f out, scratch;
      advect_cell_field(g, sc_.vel, sc_.dt, scheme, sc_.phi, out, scratch, outside);
      DeviceField dout(*ctx_, g.res), dscratch(*ctx_, g.res);
      Stream s(*ctx_);
      k_->advect_cell_field(s, vel, sc_.dt, scheme, phi, dout, dscratch, outside);
      s.submit();
      const std::string name = std::string("advect_cell_field ") +
                               (scheme == AdvectionScheme::MacCormack ? "MC" : "SL") + (outside ? "+air" : "");
      expect_field_near(out, dout.read(), name.c_str());
    }
  }
}

TEST_F(GridKernelsTest, EnforceSolidVelocityMatchesCpuExactly) {
  MacVelocity want = sc_.vel;
  enforce_solid_velocity(sc_.g, sc_.solids, want);
  DeviceMac u = upload(sc_.vel);
  const DeviceSolids solids(*ctx_, sc_.g, sc_.solids);
  Stream s(*ctx_);
  k_->enforce_solid_velocity(s, solids, u);
  s.submit();
  MacVelocity got;
  u.download(got);
  // Only zeroes are written: exact.
  for (int a = 0; a < 3; ++a) EXPECT_EQ(want[a].vector(), got[a].vector()) << "component " << a;
}

TEST_F(GridKernelsTest, ExtrapolateVelocityMatchesCpuAndLeavesTheSameMasks) {
  const GridDesc& g = sc_.g;
  // Odd and even ring counts (the device ping-pongs its masks) and zero rings.
  for (int layers : {0, 1, 4, 5}) {
    std::array<Array3u8, 3> valid = liquid_faces(g, sc_.phi, sc_.solids);
    std::array<DeviceMask, 3> dvalid;
    for (int a = 0; a < 3; ++a) dvalid[size_t(a)] = upload_mask(*ctx_, valid[size_t(a)], g.face_res(a));
    MacVelocity want = sc_.vel;
    extrapolate_velocity(want, valid, layers);
    DeviceMac u = upload(sc_.vel);
    Stream s(*ctx_);
    k_->extrapolate_velocity(s, u, dvalid, layers);
    s.submit();
    const std::string name = "extrapolate_velocity L" + std::to_string(layers);
    expect_mac_near(want, u, name.c_str());
    for (int a = 0; a < 3; ++a) {
      Array3u8 got;
      download_mask(dvalid[size_t(a)], got);
      EXPECT_EQ(valid[size_t(a)].vector(), got.vector()) << name << " mask " << a;
    }
  }
}

TEST_F(GridKernelsTest, ExtrapolateIntoSolidsMatchesCpu) {
  // Obstacle cells start with a stale value that the extension must replace.
  Array3f phi = sc_.phi;
  for (size_t n = 0; n < phi.count(); ++n)
    if (sc_.solids.solid[n]) phi[n] = 7.0f;
  DeviceField d = upload(phi);
  const DeviceSolids solids(*ctx_, sc_.g, sc_.solids);
  extrapolate_into_solids(sc_.solids, phi, 2);  // 2 rings: the obstacle's centre stays stale
  Stream s(*ctx_);
  k_->extrapolate_into_solids(s, solids, d, 2);
  s.submit();
  expect_field_near(phi, d.read(), "extrapolate_into_solids");
}

/// The CPU force phase (Simulation::phase_forces, sim/solver/face_forces.h) written out
/// face by face: u, ext updated in place, the impulse per axis and the clamped faces.
struct CpuForces {
  double impulse[3] = {0, 0, 0};
  int64_t capped = 0;
};
CpuForces cpu_forces(MacVelocity& u, MacVelocity& ext, Vec3f gravity, float dt, double mass, float max_accel) {
  CpuForces r;
  for (int a = 0; a < 3; ++a) {
    double sum = 0;  // the CPU sums in 4096-element chunks; the order differs within 1e-12
    for (size_t n = 0; n < u[a].count(); ++n) {
      const float raw = ext[a][n];
      if (raw > max_accel || raw < -max_accel) ++r.capped;
      const float e = cap_reaction(raw, max_accel);
      u[a][n] += dt * (gravity[a] + e);
      ext[a][n] = 0.0f;
      sum += mass * double(dt) * double(e);
    }
    r.impulse[a] = sum;
  }
  return r;
}

/// Runs apply_forces on the device and compares u and ext bitwise, the clamped-face count
/// exactly and the impulse to kSumTol relative, against cpu_forces.
void expect_forces_match(Context& ctx, GridKernels& k, const Scene& sc, float max_accel, int64_t want_capped_min) {
  const GridDesc& g = sc.g;
  const Vec3f gravity(0.5f, -9.81f, 0.25f);
  const double mass = double(g.cell_volume()) * 1000.0;
  MacVelocity u = sc.vel, ext = sc.ext;
  const CpuForces want = cpu_forces(u, ext, gravity, sc.dt, mass, max_accel);
  EXPECT_GE(want.capped, want_capped_min);
  DeviceMac du(ctx, g), dext(ctx, g);
  du.upload(sc.vel);
  dext.upload(sc.ext);
  Buffer imp(ctx, 3 * sizeof(double)), capped(ctx, sizeof(uint32_t));
  Stream s(ctx);
  k.apply_forces(s, du, dext, gravity, sc.dt, mass, max_accel, imp, capped);
  s.submit();
  MacVelocity got_u, got_ext;
  du.download(got_u);
  dext.download(got_ext);
  const std::vector<double> got = imp.read<double>();
  EXPECT_EQ(int64_t(capped.read<uint32_t>()[0]), want.capped) << "clamped faces, max_accel " << max_accel;
  for (int a = 0; a < 3; ++a) {
    // Two compares, one multiply and one add per face, unfused on both sides: bitwise.
    EXPECT_EQ(u[a].vector(), got_u[a].vector()) << "u component " << a << ", max_accel " << max_accel;
    EXPECT_EQ(ext[a].vector(), got_ext[a].vector()) << "ext component " << a;
    double scale = 0;
    for (size_t n = 0; n < sc.ext[a].count(); ++n) scale += std::fabs(mass * double(sc.dt) * double(sc.ext[a][n]));
    EXPECT_NEAR(got[size_t(a)], want.impulse[a], kSumTol * scale) << "impulse " << a;
  }
}

TEST_F(GridKernelsTest, ApplyForcesMatchesCpuAndSumsTheImpulseInDouble) {
  // ext is uniform in [-2, 2] m/s^2: a cap of 1e6 (the scene's upper bound) clamps nothing.
  expect_forces_match(*ctx_, *k_, sc_, 1e6f, 0);
}

TEST_F(GridKernelsTest, ApplyForcesClampsAndCountsTheReactionsAboveTheCapLikeTheCpu) {
  // A cap of 1 m/s^2 clamps about half of the faces of ext ~ U[-2, 2]; at least a quarter
  // of the ~46k faces must be clamped for the test to exercise the clamp.
  const GridDesc& g = sc_.g;
  int64_t faces = 0;
  for (int a = 0; a < 3; ++a) faces += int64_t(DeviceField::count_of(g.face_res(a)));
  expect_forces_match(*ctx_, *k_, sc_, 1.0f, faces / 4);
}

TEST_F(GridKernelsTest, MaxSpeedMatchesCpuOverNearWaterAndAllCells) {
  const GridDesc& g = sc_.g;
  const DeviceMac u = upload(sc_.vel);
  const DeviceField phi = upload(sc_.phi);
  Buffer out(*ctx_, sizeof(double));
  for (float near : {g.dx, std::numeric_limits<float>::infinity()}) {
    // Simulation::max_speed.
    double want = 0;
    for (int k = 0; k < g.res.z; ++k)
      for (int j = 0; j < g.res.y; ++j)
        for (int i = 0; i < g.res.x; ++i)
          if (sc_.phi(i, j, k) < near) want = std::max(want, double(length(cell_velocity(sc_.vel, i, j, k))));
    Stream s(*ctx_);
    k_->max_speed(s, u, phi, near, out);
    s.submit();
    // sqrt may be a few ulp off on a non-IEEE device; max itself is exact.
    EXPECT_NEAR(read_double(out), want, 4e-7 * want) << "near " << near;
  }
}

TEST_F(GridKernelsTest, CountNonfiniteCountsNaNsAndInfinitiesExactly) {
  Array3f f = sc_.phi;
  Stream s(*ctx_);
  Buffer out(*ctx_, sizeof(uint32_t));
  DeviceField d = upload(f);
  k_->count_nonfinite(s, d, out);
  s.submit();
  EXPECT_EQ(out.read<uint32_t>()[0], 0u);
  const size_t bad[] = {0, 17, 4095, 4096, 9000, f.count() - 1};
  for (size_t q = 0; q < std::size(bad); ++q)
    f[bad[q]] = q % 2 ? std::numeric_limits<float>::quiet_NaN() : -std::numeric_limits<float>::infinity();
  f[100] = std::numeric_limits<float>::max();  // finite
  d.upload(f);
  k_->count_nonfinite(s, d, out);
  s.submit();
  EXPECT_EQ(out.read<uint32_t>()[0], uint32_t(std::size(bad)));
  // Velocity: the three components together (one NaN in u_y, two infinities in u_z).
  MacVelocity v = sc_.vel;
  v[1][5] = std::numeric_limits<float>::quiet_NaN();
  v[2][0] = v[2][v[2].count() - 1] = std::numeric_limits<float>::infinity();
  DeviceMac dv = upload(v);
  k_->count_nonfinite(s, dv, out);
  s.submit();
  EXPECT_EQ(out.read<uint32_t>()[0], 3u);
}

TEST_F(GridKernelsTest, LevelSetVolumeMatchesCpuWithAndWithoutSolidMask) {
  const GridDesc& g = sc_.g;
  const DeviceField phi = upload(sc_.phi);
  const DeviceSolids solids(*ctx_, g, sc_.solids);
  Buffer out(*ctx_, sizeof(double));
  for (bool masked : {false, true}) {
    const double want = level_set_volume(g, sc_.phi, masked ? &sc_.solids.solid : nullptr);
    Stream s(*ctx_);
    k_->level_set_volume(s, phi, masked ? &solids.solid : nullptr, out);
    s.submit();
    // The device's sin (Heaviside in the interface band) may differ by a few ulp of 1 per
    // cell: 1e-6 relative of the total is ~30 band cells' worth of 1e-5 each.
    EXPECT_NEAR(read_double(out), want, 1e-6 * want) << (masked ? "masked" : "unmasked");
    std::printf("[ parity ] level_set_volume %-8s cpu %.12g device %.12g\n", masked ? "masked" : "", want,
                read_double(out));
  }
}

TEST_F(GridKernelsTest, InterfaceAreaAndShiftMatchCpuVolumeCorrectionTerms) {
  // Simulation::correct_volume's pieces: area = sum smeared_delta(phi) dx^3 over
  // non-solid cells (double on the CPU; the device's cosine is float: ~1e-7 per band
  // cell, 1e-6 of the total), then phi += shift (one float add: exact).
  const GridDesc& g = sc_.g;
  DeviceField phi = upload(sc_.phi);
  const DeviceSolids solids(*ctx_, g, sc_.solids);
  const double eps = kHeavisideHalfWidthCells * g.dx;
  double want = 0;
  for (size_t n = 0; n < sc_.phi.count(); ++n)
    if (!sc_.solids.solid[n]) want += smeared_delta(sc_.phi[n], eps) * double(g.cell_volume());
  ASSERT_GT(want, 0.0);
  Buffer out(*ctx_, 2 * sizeof(double));
  Stream s(*ctx_);
  k_->interface_area(s, phi, &solids.solid, out, 1);
  k_->add_scalar(s, phi, 0.37f * g.dx);
  s.submit();
  EXPECT_NEAR(read_double(out, 1), want, 1e-6 * want);
  Array3f shifted = sc_.phi;
  for (size_t n = 0; n < shifted.count(); ++n) shifted[n] += 0.37f * g.dx;
  const Array3f got = phi.read();
  for (size_t n = 0; n < got.count(); ++n) ASSERT_EQ(got[n], shifted[n]) << n;
  std::printf("[ parity ] interface_area cpu %.12g device %.12g\n", want, read_double(out, 1));
}

TEST_F(GridKernelsTest, ApplySourceMatchesShapeSdfForEveryShapeKind) {
  // Simulation::apply_sources: phi = min(phi, sdf) at cell centres, u_a = v_a on faces
  // whose centre is inside. The SDFs repeat Shape::sdf's operations, so phi agrees to
  // the rounding of sqrt (exact on lavapipe; 1e-6 dx allowed) and the stamped faces are
  // the same except where |sdf| is below that rounding.
  const GridDesc& g = sc_.g;
  const Vec3f ext = g.extent();
  const Vec3f c = g.origin + ext * 0.5f;
  const Shape shapes[] = {Shape::box(c - ext * 0.2f, c + Vec3f(0.1f, 0.05f, 0.15f)), Shape::sphere(c, 0.3f * ext.y),
                          Shape::capsule(c - Vec3f(0.4f, 0.1f, 0.0f), c + Vec3f(0.3f, 0.2f, 0.1f), 0.12f)};
  const Vec3f v(0.4f, -1.25f, 0.3f);
  for (const Shape& sh : shapes) {
    Array3f phi = sc_.phi;
    MacVelocity u = sc_.vel;
    for (int k = 0; k < g.res.z; ++k)
      for (int j = 0; j < g.res.y; ++j)
        for (int i = 0; i < g.res.x; ++i) phi(i, j, k) = std::min(phi(i, j, k), sh.sdf(g.cell_center(i, j, k)));
    size_t inside = 0, near = 0;
    for (int a = 0; a < 3; ++a) {
      const Vec3i fr = g.face_res(a);
      for (int k = 0; k < fr.z; ++k)
        for (int j = 0; j < fr.y; ++j)
          for (int i = 0; i < fr.x; ++i) {
            const float d = sh.sdf(g.face_center(a, i, j, k));
            if (d < 0.0f) u[a](i, j, k) = v[a], ++inside;
          }
    }
    DeviceField dphi = upload(sc_.phi);
    DeviceMac du = upload(sc_.vel);
    Stream s(*ctx_);
    k_->apply_source(s, sh, v, dphi, du);
    s.submit();
    expect_field_near(phi, dphi.read(), "apply_source phi");
    for (int a = 0; a < 3; ++a) {
      const Array3f got = du[a].read();
      const Vec3i fr = g.face_res(a);
      for (int k = 0; k < fr.z; ++k)
        for (int j = 0; j < fr.y; ++j)
          for (int i = 0; i < fr.x; ++i) {
            if (got(i, j, k) == u[a](i, j, k)) continue;
            ASSERT_LT(std::fabs(sh.sdf(g.face_center(a, i, j, k))), 1e-6f * g.dx) << "face " << a << " " << i << "," << j << "," << k;
            ++near;
          }
    }
    EXPECT_GT(inside, 100u) << "the region must cover faces";
    std::printf("[ parity ] apply_source kind %d: %zu faces inside, %zu differ at |sdf| < 1e-6 dx\n", int(sh.kind),
                inside, near);
  }
}

TEST_F(GridKernelsTest, TwoPhaseVelocityAdvectionMatchesTheCpuSequence) {
  // Simulation::advect_two_phase_velocity, step by step with the public CPU functions:
  // per phase (water, air) extend kTwoPhaseSideLayers rings, enforce the solids, advect
  // with the phase's own level set (phi, -phi) and keep that phase's faces.
  const GridDesc& g = sc_.g;
  for (AdvectionScheme scheme : {AdvectionScheme::SemiLagrangian, AdvectionScheme::MacCormack}) {
    std::array<Array3u8, 3> liquid, side;
    mark_liquid_faces(g, sc_.phi, liquid);
    MacVelocity want(g), side_vel, side_out(g), scratch(g);
    Array3f neg = sc_.phi;
    for (size_t n = 0; n < neg.count(); ++n) neg[n] = -neg[n];
    for (int l = 1; l >= 0; --l) {
      side_vel = sc_.vel;
      for (int a = 0; a < 3; ++a) {
        side[size_t(a)].resize(g.face_res(a), 0);
        for (size_t n = 0; n < side[size_t(a)].count(); ++n) side[size_t(a)][n] = liquid[size_t(a)][n] == l ? 1 : 0;
      }
      extrapolate_velocity(side_vel, side, GridKernels::kTwoPhaseSideLayers);
      enforce_solid_velocity(g, sc_.solids, side_vel);
      advect_velocity(g, sc_.vel, sc_.dt, scheme, side_vel, side_out, scratch, l ? &sc_.phi : &neg);
      for (int a = 0; a < 3; ++a)
        for (size_t n = 0; n < want[a].count(); ++n)
          if (liquid[size_t(a)][n] == l) want[a][n] = side_out[a][n];
    }
    const DeviceMac vel = upload(sc_.vel);
    const DeviceField phi = upload(sc_.phi);
    const DeviceSolids solids(*ctx_, g, sc_.solids);
    DeviceMac out(*ctx_, g);
    Stream s(*ctx_);
    k_->advect_two_phase_velocity(s, vel, sc_.dt, scheme, phi, solids, out);
    s.submit();
    expect_mac_near(want, out, scheme == AdvectionScheme::MacCormack ? "two-phase advect MC" : "two-phase advect SL");
  }
}

TEST_F(GridKernelsTest, ThreeChainedStepsStayWithinTolerance) {
  // The grid phases of Simulation::step (free surface, no projection: not this family's),
  // chained three times on both backends from the same state; after each step the
  // device state must still match within the per-call tolerance (errors do not grow).
  const GridDesc& g = sc_.g;
  const Vec3f gravity(0.0f, -9.81f, 0.0f);
  const double mass = double(g.cell_volume()) * 1000.0;
  const OpenBoundaryValue air{sc_.solids.walls, 5 * g.dx};
  const float dt = 0.5f * sc_.dt;
  MacVelocity vel = sc_.vel, tmp(g), scratch(g), ext;
  Array3f phi = sc_.phi, phi_tmp, phi_scratch;
  DeviceMac dvel = upload(vel), dtmp(*ctx_, g), dscratch(*ctx_, g), dext(*ctx_, g);
  DeviceField dphi = upload(phi), dphi_tmp(*ctx_, g.res), dphi_scratch(*ctx_, g.res);
  const DeviceSolids solids(*ctx_, g, sc_.solids);
  Buffer imp(*ctx_, 3 * sizeof(double)), speed(*ctx_, sizeof(double)), volume(*ctx_, sizeof(double));
  Buffer capped(*ctx_, sizeof(uint32_t));
  for (int step = 0; step < 3; ++step) {
    // CPU.
    advect_velocity(g, vel, dt, AdvectionScheme::MacCormack, vel, tmp, scratch, &phi);
    std::swap(vel, tmp);
    enforce_solid_velocity(g, sc_.solids, vel);
    ext = sc_.ext;
    for (int a = 0; a < 3; ++a)
      for (size_t n = 0; n < vel[a].count(); ++n) {
        vel[a][n] += dt * (gravity[a] + ext[a][n]);
        ext[a][n] = 0;
      }
    const std::array<Array3u8, 3> valid0 = liquid_faces(g, phi, sc_.solids);
    std::array<Array3u8, 3> valid = valid0;
    extrapolate_velocity(vel, valid, 4);
    enforce_solid_velocity(g, sc_.solids, vel);
    advect_cell_field(g, vel, dt, AdvectionScheme::MacCormack, phi, phi_tmp, phi_scratch, &air);
    std::swap(phi, phi_tmp);
    extrapolate_into_solids(sc_.solids, phi, 5);
    // Device (same valid faces: they come from the projection, another family).
    dext.upload(sc_.ext);
    std::array<DeviceMask, 3> dvalid;
    for (int a = 0; a < 3; ++a) dvalid[size_t(a)] = upload_mask(*ctx_, valid0[size_t(a)], g.face_res(a));
    Stream s(*ctx_);
    k_->advect_velocity(s, dvel, dt, AdvectionScheme::MacCormack, dvel, dtmp, dscratch, &dphi);
    std::swap(dvel, dtmp);
    k_->enforce_solid_velocity(s, solids, dvel);
    k_->apply_forces(s, dvel, dext, gravity, dt, mass, 1e6f, imp, capped);
    k_->extrapolate_velocity(s, dvel, dvalid, 4);
    k_->enforce_solid_velocity(s, solids, dvel);
    k_->advect_cell_field(s, dvel, dt, AdvectionScheme::MacCormack, dphi, dphi_tmp, dphi_scratch, &air);
    std::swap(dphi, dphi_tmp);
    k_->extrapolate_into_solids(s, solids, dphi, 5);
    k_->max_speed(s, dvel, dphi, g.dx, speed);
    k_->level_set_volume(s, dphi, &solids.solid, volume);
    s.submit();
    const std::string tag = "step " + std::to_string(step + 1);
    expect_mac_near(vel, dvel, (tag + " velocity").c_str());
    for (int a = 0; a < 3; ++a) {
      Array3u8 got;
      download_mask(dvalid[size_t(a)], got);
      EXPECT_EQ(valid[size_t(a)].vector(), got.vector()) << tag << " mask " << a;
    }
    expect_field_near(phi, dphi.read(), (tag + " phi").c_str());
    const double want_volume = level_set_volume(g, phi, &sc_.solids.solid);
    EXPECT_NEAR(read_double(volume), want_volume, 1e-6 * want_volume) << tag;
    double want_speed = 0;
    for (int k = 0; k < g.res.z; ++k)
      for (int j = 0; j < g.res.y; ++j)
        for (int i = 0; i < g.res.x; ++i)
          if (phi(i, j, k) < g.dx) want_speed = std::max(want_speed, double(length(cell_velocity(vel, i, j, k))));
    EXPECT_NEAR(read_double(speed), want_speed, 1e-6 * want_speed) << tag;
  }
}

}  // namespace
}  // namespace bubbles::gpu
